//! The `sprung` command line, as a pure library function: [`run`] takes the arguments and two writers and
//! returns the exit status, so that tests drive it without a process and the binary stays a thin wrapper.
//!
//! Arguments and dispatch only: every output is made by [`crate::present::export`] or
//! [`crate::present::report`]. Commands: `lqr` (the gain as JSON), `simulate` (the time responses as
//! CSV, [`export::simulate_csv`]), `metrics` (the page's figures table as JSON,
//! [`export::metrics_report`]), `poles` (poles and zeros as JSON), `report` (our figures beside the
//! paper's, text or JSON), `freq` and `sweep` (CSV), `svg` (a chart), `help`.
//!
//! Exit status: 0 on success (also when the reader of the output goes away, a broken pipe); 2 on bad
//! input of any kind (arguments, an unreadable or invalid config, a numerical failure) with exactly one
//! line on stderr naming the offending key; 1 if the output cannot be written for another reason.

use std::io::{self, Write};

use serde::Serialize;

use crate::core::analysis::Analysis;
use crate::core::lqr;
use crate::core::scenario::{Preset, Scenario, Weighting};
use crate::core::{locus, tradeoff, tune};
use crate::error::{Error, FieldError};
use crate::present::export::{self, chart_svg, metrics_report, poles_report, write_simulate_csv};
use crate::present::hardware_export;
use crate::present::report::Report;
use crate::present::script_export::{self, ScriptFormat};
use crate::present::{benchmarks, controls};

/// The usage text of `sprung --help`.
pub const USAGE: &str = "\
sprung — passive, PID and LQR quarter cars over a road bump (Karahan's study), computed exactly

USAGE:
    sprung <COMMAND> [--config FILE] [--format text|json]

COMMANDS:
    lqr        the LQR design as JSON: k (4 gains over x1..x4), p, closed_loop_poles and
               open_loop_poles as [re, im], relative_residual; in the hardware mode also
               discrete (the DARE's k, p and z-plane poles, lqr.design = discrete),
               kalman_gain (4 x 2, columns body_accel then travel), estimator_poles and
               regulator_poles (lqr.measurement = sensors)
    simulate   time responses as CSV: t,road, then <s>_travel,<s>_body_accel,<s>_body_disp,
               <s>_tyre_defl,<s>_force for s = passive, pid, lqr (SI units: m, m/s², N)
    metrics    the page's figures table as JSON, full precision: {\"<s>\": {\"<o>\": {\"rise_time\",
               \"peak\", \"settling_time\", \"peak_time\"}, ...}, \"comfort\": {...}} for s = passive, pid,
               lqr and o = travel, body_accel, body_disp (null: no such figure, e.g. not settled)
    poles      poles and zeros as JSON: {\"<s>\": {\"poles\": [[re, im], ...], \"zeros\": {\"travel\": [...],
               \"body_accel\": [...], \"body_disp\": [...]}, ...}} with damping ratios and stability
    report     rise time, peak and settling time of the three suspensions beside the paper's
               Tables 3-11, the best suspension per figure, whole-window figures and stability,
               and the differences from the paper (--format text, the default, or json)
    freq       frequency response of the three suspensions as CSV: f_hz, then
               <s>_<o>_gain for o = body_accel, travel, tyre_defl
    sweep      robustness sweep as CSV: mass_error, then <s>_max_real_part and
               <s>_peak_body_disp
    svg        one of the page's charts as SVG, drawn by the same code as the page's canvas:
               --chart travel (default), body_accel, body_disp or poles
    rms        stationary random-road figures as JSON (ISO 8608 road of road.class at
               road.speed_kmh, filtered white noise, one Lyapunov equation): {\"<s>\": {\"aw\",
               \"travel\", \"tyre_load\", \"force\", \"lqr_cost\"}} or {\"<s>\": {\"error\": ...}} for a
               suspension that is not stable
    tradeoff   the LQR's comfort/road-holding trade-off as CSV: one design per point of an N x N
               grid over two weights (--x KEY --y KEY, log-spaced over their sliders' ranges,
               --n N, default 24): x_value,y_value,aw,travel,tyre_load,force,lqr_cost (empty
               figures: the design failed)
    locus      pole loci as CSV: value,suspension,index,re,im for the suspensions that --param KEY
               affects, over [--from A --to B] (default: its slider's range) at --n N values
               (default 80)
    tune-pid   PID tuned for the LQR's own cost on the random road (Nelder-Mead in log-gain
               space over the enabled loops' Kp, Ki, Kd, each term also tried off; every pole at
               real part <= -0.1 1/s) as JSON: {\"pid\": {...the pid config schema...},
               \"j_passive\", \"j_pid_current\" (null: not stable), \"j_pid_tuned\", \"j_lqr\",
               \"j_bound\" (the best any controller can do), \"efficiency\": {...j_bound / J...}}
    export     a self-contained cross-check script (--format python: numpy, scipy, python-control
               0.10; --format matlab: Control System Toolbox) that builds eq. 4's plant, designs the
               LQR with ct.lqr / lqr, closes the PID and passive loops, simulates the same road
               samples and prints the step figures as JSON with the keys of sprung metrics
    benchmarks the textbook presets (ctms_bus, mathworks_quarter_car) on the config: our open-loop
               poles and invariant points beside the published ones, and the CTMS design spec
               (10 cm step: overshoot < 5 %, settling time < 5 s) per suspension, JSON
    help       this text

OPTIONS:
    --config FILE    a JSON scenario (every key optional: a missing key takes the paper's value;
                     unknown keys are errors). Without it, the paper's nominal case.
    --preset KEY     a preset applied on the config (or the defaults): nominal,
                     sprung_mass_plus_20, white_noise, pid_tuned, realistic_hardware, ctms_bus,
                     mathworks_quarter_car
    --format FMT     report: text (default) or json; export: python or matlab
    --chart NAME     svg only: travel, body_accel, body_disp or poles
    --x KEY, --y KEY tradeoff only: the grid's weights (config key paths, e.g. lqr.q.0,
                     lqr.limits.body_accel); defaults: the body-acceleration and tyre-deflection
                     limits (output weighting) or q1, q2 (state weighting)
    --n N            tradeoff (grid side, default 24) and locus (values, default 80)
    --param KEY      locus only: the parameter (e.g. lqr.r, pid.body.kp, vehicle.sprung_mass)
    --from A --to B  locus only: its range
    -h, --help       this text

REPORT SCENARIOS:
    The report runs the paper's three scenarios: nominal, sprung_mass_plus_20 and white_noise.
    The config (or the defaults) is the base of all three; each scenario then sets only the keys in
    which it differs from the nominal case: sprung_mass_plus_20 sets sprung_mass_error = 0.2, and
    white_noise sets noise = {power 1e-5, sample_time 0.1, seed 1} and settling_band = 0.05.
    The nominal scenario is the base as given.

EXIT STATUS:
    0 success (also when the output's reader closes early); 2 bad arguments, an unreadable or invalid
    config, or a numerical failure (one line on stderr naming the key); 1 the output cannot be written.
";

/// The command-line failure: an exit status and the one line for stderr.
#[derive(Debug)]
enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// Writing the output failed: exit 0 for a broken pipe, else 1.
    Output(io::Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Input(FieldError::from(e).message)
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::Output(e)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Text,
    Json,
}

#[derive(Debug)]
struct Args {
    command: Option<String>,
    config: Option<String>,
    /// `--format` as given; `report` takes text|json, `export` python|matlab.
    format: Option<String>,
    chart: Option<String>,
    /// `--preset KEY`: the preset applied on the config (or the defaults).
    preset: Option<String>,
    /// Options of `tradeoff` and `locus` (--x, --y, --n, --param, --from, --to), in order given.
    options: Vec<(String, String)>,
    help: bool,
}

/// The options each command takes besides --config (and --format, --chart above).
const COMMAND_OPTIONS: [(&str, &[&str]); 2] = [
    ("tradeoff", &["--x", "--y", "--n"]),
    ("locus", &["--param", "--from", "--to", "--n"]),
];

impl Args {
    fn option(&self, name: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The option `name` as a number, if given.
    fn number(&self, name: &str) -> std::result::Result<Option<f64>, Failure> {
        match self.option(name) {
            None => Ok(None),
            Some(v) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(Failure::Input(format!(
                    "{name} must be a finite number, got '{v}'"
                ))),
            },
        }
    }

    /// The option `name` as a grid size (a whole number), if given.
    fn count(&self, name: &str) -> std::result::Result<Option<usize>, Failure> {
        match self.option(name) {
            None => Ok(None),
            Some(v) => v
                .parse::<usize>()
                .map(Some)
                .map_err(|_| Failure::Input(format!("{name} must be a whole number, got '{v}'"))),
        }
    }
}

fn parse_args(args: Vec<String>) -> std::result::Result<Args, Failure> {
    let mut parsed = Args {
        command: None,
        config: None,
        format: None,
        chart: None,
        preset: None,
        options: Vec::new(),
        help: false,
    };
    let mut it = args.into_iter();
    while let Some(arg) = it.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        match flag.as_str() {
            "-h" | "--help" => parsed.help = true,
            "--chart" => match inline.or_else(|| it.next()) {
                Some(v) => parsed.chart = Some(v),
                None => return Err(Failure::Input(format!("{flag} needs a value"))),
            },
            "--preset" => match inline.or_else(|| it.next()) {
                Some(_) if parsed.preset.is_some() => {
                    return Err(Failure::Input("--preset given more than once".into()))
                }
                Some(v) => parsed.preset = Some(v),
                None => return Err(Failure::Input(format!("{flag} needs a value"))),
            },
            "--x" | "--y" | "--n" | "--param" | "--from" | "--to" => {
                let Some(value) = inline.or_else(|| it.next()) else {
                    return Err(Failure::Input(format!("{flag} needs a value")));
                };
                if parsed.options.iter().any(|(k, _)| *k == flag) {
                    return Err(Failure::Input(format!("{flag} given more than once")));
                }
                parsed.options.push((flag, value));
            }
            "--config" | "--format" => {
                let value = match inline.or_else(|| it.next()) {
                    Some(v) => v,
                    None => return Err(Failure::Input(format!("{flag} needs a value"))),
                };
                if flag == "--config" {
                    if parsed.config.is_some() {
                        return Err(Failure::Input("--config given more than once".into()));
                    }
                    parsed.config = Some(value);
                } else {
                    if parsed.format.is_some() {
                        return Err(Failure::Input("--format given more than once".into()));
                    }
                    parsed.format = Some(value);
                }
            }
            f if f.starts_with('-') && f.len() > 1 => {
                return Err(Failure::Input(format!(
                    "unknown option '{f}' (try 'sprung --help')"
                )))
            }
            _ => {
                if parsed.command.is_some() {
                    return Err(Failure::Input(format!(
                        "unexpected argument '{arg}' (try 'sprung --help')"
                    )));
                }
                parsed.command = Some(arg);
            }
        }
    }
    Ok(parsed)
}

fn load_scenario(path: Option<&str>) -> std::result::Result<Scenario, Failure> {
    let Some(path) = path else {
        return Ok(Scenario::default());
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::Input(format!("--config: cannot read '{path}': {e}")))?;
    Ok(Scenario::from_json(&text)?)
}

/// Collapses a message to one line.
fn one_line(msg: &str) -> String {
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Runs the command line on `args` (without the program name), writing the result to `out` and any
/// error to `err` (one line); returns the exit status.
pub fn run<I: IntoIterator<Item = String>>(
    args: I,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let result = parse_args(args.into_iter().collect()).and_then(|a| dispatch(&a, out));
    let result = result.and_then(|()| out.flush().map_err(Failure::Output));
    match result {
        Ok(()) => 0,
        Err(Failure::Output(e)) if e.kind() == io::ErrorKind::BrokenPipe => 0,
        Err(Failure::Output(e)) => {
            let _ = writeln!(
                err,
                "sprung: cannot write the output: {}",
                one_line(&e.to_string())
            );
            1
        }
        Err(Failure::Input(msg)) => {
            let _ = writeln!(err, "sprung: {}", one_line(&msg));
            2
        }
    }
}

fn dispatch(a: &Args, out: &mut dyn Write) -> std::result::Result<(), Failure> {
    if a.help || a.command.as_deref() == Some("help") {
        out.write_all(USAGE.as_bytes())?;
        return Ok(());
    }
    let Some(command) = a.command.as_deref() else {
        return Err(Failure::Input(
            "missing command: one of lqr, simulate, metrics, poles, report, freq, sweep, svg, rms, tradeoff, locus, tune-pid, export, benchmarks (try 'sprung --help')".into(),
        ));
    };
    const COMMANDS: [&str; 14] = [
        "lqr",
        "simulate",
        "metrics",
        "poles",
        "report",
        "freq",
        "sweep",
        "svg",
        "rms",
        "tradeoff",
        "locus",
        "tune-pid",
        "export",
        "benchmarks",
    ];
    if !COMMANDS.contains(&command) {
        return Err(Failure::Input(format!(
            "unknown command '{command}' (try 'sprung --help')"
        )));
    }
    if a.chart.is_some() && command != "svg" {
        return Err(Failure::Input(format!(
            "--chart applies only to svg, not to {command}"
        )));
    }
    if a.format.is_some() && command != "report" && command != "export" {
        return Err(Failure::Input(format!(
            "--format applies only to report and export, not to {command}"
        )));
    }
    let report_format = match (command, a.format.as_deref()) {
        ("report", None | Some("text")) => Format::Text,
        ("report", Some("json")) => Format::Json,
        ("report", Some(other)) => {
            return Err(Failure::Input(format!(
                "--format must be text or json, got '{other}'"
            )))
        }
        _ => Format::Text,
    };
    let script_format = match (command, a.format.as_deref()) {
        ("export", Some(f)) => match ScriptFormat::from_key(f) {
            Some(f) => Some(f),
            None => {
                return Err(Failure::Input(format!(
                    "--format must be python or matlab, got '{f}'"
                )))
            }
        },
        ("export", None) => {
            return Err(Failure::Input(
                "export needs --format python or --format matlab".into(),
            ))
        }
        _ => None,
    };
    for (flag, _) in &a.options {
        let allowed = COMMAND_OPTIONS
            .iter()
            .any(|(c, opts)| *c == command && opts.contains(&flag.as_str()));
        if !allowed {
            let owners: Vec<&str> = COMMAND_OPTIONS
                .iter()
                .filter(|(_, opts)| opts.contains(&flag.as_str()))
                .map(|(c, _)| *c)
                .collect();
            return Err(Failure::Input(format!(
                "{flag} applies only to {}, not to {command}",
                owners.join(" and ")
            )));
        }
    }
    let mut scenario = load_scenario(a.config.as_deref())?;
    if let Some(key) = &a.preset {
        let preset = Preset::from_key(key).ok_or_else(|| {
            let keys: Vec<&str> = Preset::ALL.iter().map(|p| p.key()).collect();
            Failure::Input(format!(
                "--preset must be one of {}, got '{key}'",
                keys.join(", ")
            ))
        })?;
        scenario = preset.apply_to(&scenario);
        scenario.validate()?;
    }
    match command {
        "lqr" => {
            let design = lqr::design(&scenario.vehicle, &scenario.lqr)?;
            if scenario.hardware_loops() {
                write_json(out, &hardware_export::lqr_report(&scenario, design)?)?;
            } else {
                write_json(out, &design)?;
            }
        }
        "simulate" => {
            let analysis = Analysis::run(&scenario)?;
            let mut w = io::BufWriter::with_capacity(1 << 16, &mut *out);
            write_simulate_csv(&analysis, &mut w)?;
            w.flush()?;
        }
        "metrics" => write_json(out, &metrics_report(&Analysis::figures(&scenario)?))?,
        "poles" => write_json(out, &poles_report(&scenario)?)?,
        "report" => {
            let report = Report::run(&scenario)?;
            match report_format {
                Format::Text => out.write_all(report.to_text().as_bytes())?,
                Format::Json => {
                    out.write_all(report.to_json()?.as_bytes())?;
                    out.write_all(b"\n")?;
                }
            }
        }
        "freq" => out.write_all(export::freq_csv(&scenario)?.as_bytes())?,
        "sweep" => out.write_all(export::sweep_csv(&scenario)?.as_bytes())?,
        "svg" => {
            let svg = chart_svg(
                &Analysis::run(&scenario)?,
                a.chart.as_deref().unwrap_or("travel"),
            )
            .map_err(Failure::Input)?;
            out.write_all(svg.as_bytes())?;
        }
        "rms" => write_json(out, &export::rms_report(&scenario)?)?,
        "export" => {
            if let Some(f) = script_format {
                out.write_all(script_export::script(&scenario, f)?.as_bytes())?;
            }
        }
        "benchmarks" => {
            let mut all = Vec::new();
            for p in Preset::BENCHMARKS {
                let analysis = Analysis::run(&p.apply_to(&scenario))?;
                all.push(benchmarks::report(p, &analysis));
            }
            write_json(out, &all)?;
        }
        "tune-pid" => write_json(out, &export::tune_report(&tune::tune(&scenario)?))?,
        "tradeoff" => {
            let run = tradeoff_run(a, &scenario)?;
            out.write_all(export::tradeoff_csv(&run.run_all()).as_bytes())?;
        }
        "locus" => {
            let Some(key) = a.option("--param") else {
                return Err(Failure::Input(
                    "locus needs --param KEY (a config key path such as lqr.q.0)".into(),
                ));
            };
            let (from, to, log) = match (
                controls::slider_range(key),
                a.number("--from")?,
                a.number("--to")?,
            ) {
                (_, Some(f), Some(t)) => (
                    f,
                    t,
                    controls::slider_range(key).is_some_and(|r| r.2) && f > 0.0 && t > 0.0,
                ),
                (Some((f, t, log)), f2, t2) => (f2.unwrap_or(f), t2.unwrap_or(t), log),
                (None, _, _) => {
                    return Err(Failure::Input(format!(
                        "--param {key} has no slider, so it needs both --from and --to"
                    )))
                }
            };
            let n = a.count("--n")?.unwrap_or(80);
            let values = locus::values(key, from, to, n, log)?;
            out.write_all(export::locus_csv(&locus::locus(&scenario, key, &values)?).as_bytes())?;
        }
        other => return Err(Failure::Input(format!("unknown command '{other}'"))),
    }
    Ok(())
}

/// The trade-off run of `sprung tradeoff`: --x and --y default to the two limits on body acceleration
/// and tyre deflection in output weighting, and to q1, q2 in state weighting; each goes over its
/// slider's range; --n defaults to 24.
fn tradeoff_run(a: &Args, s: &Scenario) -> std::result::Result<tradeoff::Run, Failure> {
    let (dx, dy) = match s.lqr.weighting {
        Weighting::Output => ("lqr.limits.body_accel", "lqr.limits.tyre_defl"),
        Weighting::State => ("lqr.q.0", "lqr.q.1"),
    };
    let axis = |flag: &str, default: &str| -> std::result::Result<tradeoff::GridAxis, Failure> {
        let key = a.option(flag).unwrap_or(default);
        match controls::slider_range(key) {
            Some((lo, hi, true)) => Ok(tradeoff::GridAxis {
                key: key.to_string(),
                lo,
                hi,
            }),
            _ => Err(Failure::Input(format!(
                "{flag} {key}: the trade-off grid is log-spaced over a log slider's range; keys with one are lqr.q.0 … lqr.q.3, lqr.r, lqr.limits.*, pid.*.kp/ki/kd/n and the vehicle's stiffnesses"
            ))),
        }
    };
    let n = a.count("--n")?.unwrap_or(24);
    Ok(tradeoff::Run::new(
        s,
        axis("--x", dx)?,
        axis("--y", dy)?,
        n,
    )?)
}

fn write_json<T: Serialize>(out: &mut dyn Write, value: &T) -> std::result::Result<(), Failure> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Failure::Input(format!("cannot write the result as JSON: {e}")))?;
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    Ok(())
}
