//! Everything the project writes out for other programs, pure and shared by the CLI and the page:
//! the time responses as CSV ([`simulate_csv`], also the page's "Download CSV"), the figures table
//! ([`metrics_report`], `sprung metrics` and the page's `data-value`s), poles and zeros
//! ([`poles_report`]), the frequency response and the robustness sweep as CSV, and a chart as SVG.

use std::io::{self, Write};

use serde::Serialize;

use crate::core::analysis::Analysis;
use crate::core::figures::Figures;
use crate::core::freq::{self, FreqGrid, FreqResponse, FREQ_OUTPUTS};
use crate::core::poles::{self, Pole, Stability};
use crate::core::random_road::{self, RoadFigures};
use crate::core::scenario::PidConfig;
use crate::core::scenario::Scenario;
use crate::core::sweep::{self, Sweep, SweepGrid};
use crate::core::{closed_loop, locus, lqr, tradeoff, tune};
use crate::core::{Output, Suspension};
use crate::error::Result;
use crate::present::format::round_trip;

/// One of the page's charts as SVG, drawn by the same code as the canvas (`--chart`: travel,
/// body_accel, body_disp, or poles — the pole-zero map of the travel zeros).
pub fn chart_svg(a: &Analysis, chart: &str) -> std::result::Result<String, String> {
    use crate::present::charts::{self, PzView, Style};
    let style = Style::default();
    let drawn = match chart {
        "poles" => charts::to_svg(800, 640, |area| {
            charts::draw_pole_zero(area, a, Output::Travel, &style, PzView::SymLog).map(|_| ())
        }),
        key => match Output::from_key(key).filter(|o| Output::PAPER.contains(o)) {
            Some(o) => charts::to_svg(960, 540, |area| {
                charts::draw_time(area, a, o, &style, None).map(|_| ())
            }),
            None => {
                return Err(format!(
                    "--chart must be travel, body_accel, body_disp or poles, got '{key}'"
                ))
            }
        },
    };
    drawn.map_err(|e| format!("svg: {e}"))
}

/// The CSV header of [`simulate_csv`]: `t,road`, then `<s>_<o>` for every suspension s of
/// [`Suspension::ALL`] and output o of [`Output::ALL`].
pub fn simulate_header() -> String {
    let mut cols = vec!["t".to_string(), "road".to_string()];
    for s in Suspension::ALL {
        for o in Output::ALL {
            cols.push(format!("{}_{}", s.key(), o.key()));
        }
    }
    cols.join(",")
}

/// Writes the time responses of `a` as CSV (header [`simulate_header`], one row per sample, numbers in
/// round-trip precision) to `w`.
pub fn write_simulate_csv<W: Write + ?Sized>(a: &Analysis, w: &mut W) -> io::Result<()> {
    writeln!(w, "{}", simulate_header())?;
    let mut line = String::with_capacity(512);
    for k in 0..a.t.len() {
        line.clear();
        simulate_row(a, k, &mut line);
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// Row `k` of [`write_simulate_csv`], with its newline, appended to `line`.
fn simulate_row(a: &Analysis, k: usize, line: &mut String) {
    line.push_str(&round_trip(a.t[k]));
    line.push(',');
    line.push_str(&round_trip(a.road.get(k).copied().unwrap_or(f64::NAN)));
    for s in Suspension::ALL {
        let tr = &a.get(s).trace;
        for o in Output::ALL {
            line.push(',');
            line.push_str(&round_trip(tr.get(o).get(k).copied().unwrap_or(f64::NAN)));
        }
    }
    line.push('\n');
}

/// The time responses of `a` as CSV: what `sprung simulate` prints and the page's "Download CSV" saves.
pub fn simulate_csv(a: &Analysis) -> String {
    // The same rows as `write_simulate_csv`, into a String: no `io` machinery in the page's wasm.
    let mut out = simulate_header();
    out.push('\n');
    for k in 0..a.t.len() {
        simulate_row(a, k, &mut out);
    }
    out
}

/// The figures of one output of one suspension, as the page's figures table holds them (its cells'
/// `data-value`): `None` (JSON `null`) where the figure does not exist.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricsEntry {
    pub rise_time: Option<f64>,
    /// The signed peak (the largest |value| after the disturbance starts, with its sign).
    pub peak: f64,
    pub settling_time: Option<f64>,
    pub peak_time: Option<f64>,
}

/// One suspension's row block of `sprung metrics`: the three paper outputs and the comfort figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricsSuspension {
    pub travel: MetricsEntry,
    pub body_accel: MetricsEntry,
    pub body_disp: MetricsEntry,
    pub comfort: crate::core::comfort::Comfort,
    /// Seconds at the force limit, beyond the stroke and off the road; only in the hardware mode
    /// ([`crate::core::scenario::Scenario::hardware_on`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hardware: Option<crate::core::sampled::HardwareFigures>,
}

/// `sprung metrics`: the page's figures table for every suspension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricsReport {
    pub passive: MetricsSuspension,
    pub pid: MetricsSuspension,
    pub lqr: MetricsSuspension,
}

/// The figures table of `a` (what `sprung metrics` prints and the page's `#metrics` cells carry;
/// [`Figures::of`] takes them from an analysis).
pub fn metrics_report(a: &Figures) -> MetricsReport {
    // The outputs by their place in `Output::PAPER`: travel, body acceleration, body displacement.
    let entry = |s: Suspension, i: usize| {
        let m = &a.get(s).metrics[i];
        MetricsEntry {
            rise_time: m.rise_time,
            peak: m.peak,
            settling_time: m.settling_time,
            peak_time: m.peak_time,
        }
    };
    let block = |s: Suspension| MetricsSuspension {
        travel: entry(s, 0),
        body_accel: entry(s, 1),
        body_disp: entry(s, 2),
        comfort: a.get(s).comfort,
        hardware: a.get(s).hardware.clone(),
    };
    MetricsReport {
        passive: block(Suspension::Passive),
        pid: block(Suspension::Pid),
        lqr: block(Suspension::Lqr),
    }
}

/// Poles and zeros of one suspension, as `sprung poles` prints them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolesEntry {
    /// Closed-loop poles as [re, im], sorted by real part.
    pub poles: Vec<[f64; 2]>,
    /// Zeros of zr → output as [re, im]; an empty list for a transfer function that is identically 0.
    pub zeros: ZerosByOutput<Vec<[f64; 2]>>,
    /// Per zero, whether it lies on a pole (a cancellation).
    pub cancels_pole: ZerosByOutput<Vec<bool>>,
    /// Outputs whose transfer function from zr is identically zero.
    pub zero_transfer: Vec<Output>,
    /// Damping ratio of each pole, in `poles` order.
    pub damping_ratios: Vec<f64>,
    /// Natural frequency of each pole, rad/s, in `poles` order.
    pub natural_frequencies: Vec<f64>,
    pub stability: Stability,
    pub least_damped: Option<Pole>,
}

/// One value per paper output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZerosByOutput<T> {
    pub travel: T,
    pub body_accel: T,
    pub body_disp: T,
}

/// `sprung poles` for every suspension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolesReport {
    pub passive: PolesEntry,
    pub pid: PolesEntry,
    pub lqr: PolesEntry,
}

/// Poles and zeros of the three suspensions of `s` (no simulation).
pub fn poles_report(s: &Scenario) -> Result<PolesReport> {
    s.validate()?;
    let design = lqr::design(&s.vehicle, &s.lqr)?;
    // The hardware mode's loops (sampled, lagging, estimating) are the analysis's own.
    let analysis = match s.hardware_loops() {
        true => Some(Analysis::run(s)?),
        false => None,
    };
    let entry = |which: Suspension| -> Result<PolesEntry> {
        let pz = match &analysis {
            Some(a) => a.get(which).pole_zero.clone(),
            None => poles::analyse(&closed_loop::build(s, which, &design.k))?,
        };
        let zeros =
            |o: Output| -> Vec<[f64; 2]> { pz.zeros_of(o).iter().map(|z| [z.re, z.im]).collect() };
        let cancels =
            |o: Output| -> Vec<bool> { pz.zeros_of(o).iter().map(|z| z.cancels_pole).collect() };
        Ok(PolesEntry {
            poles: pz.poles.iter().map(|p| [p.re, p.im]).collect(),
            zeros: ZerosByOutput {
                travel: zeros(Output::Travel),
                body_accel: zeros(Output::BodyAccel),
                body_disp: zeros(Output::BodyDisp),
            },
            cancels_pole: ZerosByOutput {
                travel: cancels(Output::Travel),
                body_accel: cancels(Output::BodyAccel),
                body_disp: cancels(Output::BodyDisp),
            },
            zero_transfer: pz
                .zeros
                .iter()
                .filter(|(_, z)| z.is_none())
                .map(|(o, _)| *o)
                .collect(),
            damping_ratios: pz.poles.iter().map(|p| p.damping_ratio).collect(),
            natural_frequencies: pz.poles.iter().map(|p| p.natural_frequency).collect(),
            stability: pz.stability,
            least_damped: pz.least_damped,
        })
    };
    Ok(PolesReport {
        passive: entry(Suspension::Passive)?,
        pid: entry(Suspension::Pid)?,
        lqr: entry(Suspension::Lqr)?,
    })
}

/// A response as CSV: `f_hz`, then `<suspension>_<output>_gain` for the outputs of [`FREQ_OUTPUTS`].
pub fn freq_response_csv(r: &FreqResponse) -> String {
    let mut out = String::from("f_hz");
    for s in Suspension::ALL {
        for o in FREQ_OUTPUTS {
            out.push_str(&format!(",{}_{}_gain", s.key(), o.key()));
        }
    }
    out.push('\n');
    for (i, f) in r.f_hz.iter().enumerate() {
        out.push_str(&f.to_string());
        for s in Suspension::ALL {
            for o in FREQ_OUTPUTS {
                out.push(',');
                out.push_str(&r.gain(s, o)[i].to_string());
            }
        }
        out.push('\n');
    }
    out
}

/// The frequency-response CSV of a scenario on the default grid (`sprung freq`).
pub fn freq_csv(s: &Scenario) -> Result<String> {
    freq::response(s, &FreqGrid::default()).map(|r| freq_response_csv(&r))
}

/// A sweep as CSV: `mass_error`, then `<suspension>_max_real_part` for the three, then
/// `<suspension>_peak_body_disp` for the three.
pub fn sweep_result_csv(sw: &Sweep) -> String {
    let mut out = String::from("mass_error");
    for s in Suspension::ALL {
        out.push_str(&format!(",{}_max_real_part", s.key()));
    }
    for s in Suspension::ALL {
        out.push_str(&format!(",{}_peak_body_disp", s.key()));
    }
    out.push('\n');
    for (i, e) in sw.mass_error.iter().enumerate() {
        out.push_str(&e.to_string());
        for col in sw.max_real_part.iter().chain(sw.peak_body_disp.iter()) {
            out.push(',');
            out.push_str(&col[i].to_string());
        }
        out.push('\n');
    }
    out
}

/// The sweep CSV of a scenario on the default grid (`sprung sweep`).
pub fn sweep_csv(s: &Scenario) -> Result<String> {
    sweep::sweep(s, &SweepGrid::default()).map(|sw| sweep_result_csv(&sw))
}

/// One suspension's entry of `sprung rms`: its random-road figures, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum RmsEntry {
    Figures(RoadFigures),
    Error { error: String },
}

/// `sprung rms`: the stationary random-road figures of every suspension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RmsReport {
    pub passive: RmsEntry,
    pub pid: RmsEntry,
    pub lqr: RmsEntry,
}

/// The random-road figures of `s` (validated; the LQR designed on its nominal vehicle). A suspension
/// that is not stable gets its error message in place of figures.
pub fn rms_report(s: &Scenario) -> Result<RmsReport> {
    s.validate()?;
    let design = lqr::design(&s.vehicle, &s.lqr)?;
    let figures = match s.hardware_loops() {
        // The hardware mode's loops, with the sensor noise: the analysis's own figures.
        true => {
            let a = Analysis::run(s)?;
            Suspension::ALL.map(|w| a.get(w).random_road.clone())
        }
        false => random_road::assess(s, &design),
    };
    let [p, q, l] = figures.map(|r| match r {
        Ok(f) => RmsEntry::Figures(f),
        Err(e) => RmsEntry::Error {
            error: e.to_string(),
        },
    });
    Ok(RmsReport {
        passive: p,
        pid: q,
        lqr: l,
    })
}

/// The trade-off grid as CSV: `x_value,y_value,aw,travel,tyre_load,force,lqr_cost`, one row per
/// design; a failed design has empty figures.
pub fn tradeoff_csv(run: &tradeoff::Run) -> String {
    let mut out = String::from("x_value,y_value,aw,travel,tyre_load,force,lqr_cost\n");
    for p in &run.points {
        out.push_str(&round_trip(p.x));
        out.push(',');
        out.push_str(&round_trip(p.y));
        match &p.figures {
            Ok(f) => {
                for v in [f.aw, f.travel, f.tyre_load, f.force, f.lqr_cost] {
                    out.push(',');
                    out.push_str(&round_trip(v));
                }
            }
            Err(_) => out.push_str(",,,,,"),
        }
        out.push('\n');
    }
    out
}

/// Pole loci as CSV: `value,suspension,index,re,im`.
pub fn locus_csv(loci: &[locus::Locus]) -> String {
    let mut out = String::from("value,suspension,index,re,im\n");
    for r in locus::rows(loci) {
        out.push_str(&format!(
            "{},{},{},{},{}\n",
            round_trip(r.value),
            r.suspension.key(),
            r.index,
            round_trip(r.re),
            round_trip(r.im)
        ));
    }
    out
}

/// Efficiencies j_bound / J (at most 1) of the controllers of a tuning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Efficiency {
    pub passive: f64,
    pub pid_current: Option<f64>,
    pub pid_tuned: f64,
    pub lqr: f64,
}

/// `sprung tune-pid`: the tuned gains, every controller's cost and efficiency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneReport {
    pub pid: PidConfig,
    pub j_passive: f64,
    pub j_pid_current: Option<f64>,
    pub j_pid_tuned: f64,
    pub j_lqr: f64,
    pub j_bound: f64,
    pub efficiency: Efficiency,
    pub evaluations: usize,
}

/// The report of a finished tuning.
pub fn tune_report(r: &tune::TuneResult) -> TuneReport {
    let eff = |j: f64| r.j_bound / j;
    TuneReport {
        pid: r.pid,
        j_passive: r.j_passive,
        j_pid_current: r.j_pid_current,
        j_pid_tuned: r.j_pid_tuned,
        j_lqr: r.j_lqr,
        j_bound: r.j_bound,
        efficiency: Efficiency {
            passive: eff(r.j_passive),
            pid_current: r.j_pid_current.map(eff),
            pid_tuned: eff(r.j_pid_tuned),
            lqr: eff(r.j_lqr),
        },
        evaluations: r.evaluations,
    }
}
