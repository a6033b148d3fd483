//! The `sprung` binary end to end, on temporary config files, against the independent reference data in
//! `tests/data/` (SciPy) and the paper's tables in `data/paper_tables.json`; plus `sprung::cli::run` on
//! in-memory writers (broken pipe, failing writer) and invariants of the report.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;
use sprung::{Analysis, Scenario};

mod common;
use common::{data, json, nums, pairs, Rng};

const BIN: &str = env!("CARGO_BIN_EXE_sprung");

/// A config file in the temp dir, removed on drop.
struct TempFile(std::path::PathBuf);

impl TempFile {
    fn new(contents: &[u8]) -> TempFile {
        static N: AtomicUsize = AtomicUsize::new(0);
        let path = std::env::temp_dir().join(format!(
            "sprung-cli-test-{}-{}.json",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        std::fs::write(&path, contents).unwrap();
        TempFile(path)
    }
    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn sprung(args: &[&str]) -> Run {
    let out = Command::new(BIN).args(args).output().unwrap();
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn sprung_with(config: &str, args: &[&str]) -> Run {
    let f = TempFile::new(config.as_bytes());
    let mut all = args.to_vec();
    all.extend(["--config", f.path()]);
    sprung(&all)
}

fn ok(r: &Run) {
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    assert!(r.stderr.is_empty(), "stderr: {}", r.stderr);
}

/// Every root of `want` has its own root of `ours` within `rel` × the largest modulus (at least 1).
fn assert_same_roots(ours: &[(f64, f64)], want: &[(f64, f64)], rel: f64, what: &str) {
    assert_eq!(ours.len(), want.len(), "{what}: {ours:?} vs {want:?}");
    let scale = want
        .iter()
        .chain(ours)
        .map(|(a, b)| a.hypot(*b))
        .fold(1.0, f64::max);
    let mut used = vec![false; ours.len()];
    for w in want {
        let (k, d) = ours
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, o)| (k, (o.0 - w.0).hypot(o.1 - w.1)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d <= rel * scale,
            "{what}: {w:?} nearest ours {:?} at {d:e}",
            ours[k]
        );
        used[k] = true;
    }
}

// ---------------------------------------------------------------------------------------------- lqr

#[test]
fn lqr_gain_equals_reference() {
    let want = json("tests/data/lqr_paper.json");
    // Defaults, and the same case written out explicitly in a config.
    for r in [
        sprung(&["lqr"]),
        sprung_with(r#"{"lqr": {"q": [1e10, 1e8, 1, 1], "r": 1}}"#, &["lqr"]),
    ] {
        ok(&r);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        let k = nums(&v["k"]);
        let k_ref = nums(&want["K"]);
        assert_eq!(k.len(), 4);
        for i in 0..4 {
            let rel = (k[i] - k_ref[i]).abs() / k_ref[i].abs();
            assert!(
                rel <= 1e-9,
                "K[{i}] = {} vs {} (rel {rel:e})",
                k[i],
                k_ref[i]
            );
        }
        assert_same_roots(
            &pairs(&v["closed_loop_poles"]),
            &pairs(&want["closed_loop_poles"]),
            1e-9,
            "LQR closed-loop poles",
        );
    }
}

#[test]
fn lqr_gain_scales_with_r() {
    // With Q scaled by c and R by c, the optimal K is unchanged (the cost is only multiplied by c).
    let a = sprung_with(r#"{"lqr": {"q": [1e10, 1e8, 1, 1], "r": 1}}"#, &["lqr"]);
    let b = sprung_with(r#"{"lqr": {"q": [4e10, 4e8, 4, 4], "r": 4}}"#, &["lqr"]);
    ok(&a);
    ok(&b);
    let ka = nums(&serde_json::from_str::<Value>(&a.stdout).unwrap()["k"]);
    let kb = nums(&serde_json::from_str::<Value>(&b.stdout).unwrap()["k"]);
    for i in 0..4 {
        assert!(
            (ka[i] - kb[i]).abs() <= 1e-9 * ka[i].abs(),
            "K[{i}]: {} vs {}",
            ka[i],
            kb[i]
        );
    }
}

// ----------------------------------------------------------------------------------------- simulate

const HEADER: &str = "t,road,\
passive_travel,passive_body_accel,passive_body_disp,passive_tyre_defl,passive_force,\
pid_travel,pid_body_accel,pid_body_disp,pid_tyre_defl,pid_force,\
lqr_travel,lqr_body_accel,lqr_body_disp,lqr_tyre_defl,lqr_force";

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn simulate_matches_reference_csv() {
    let r = sprung(&["simulate"]);
    ok(&r);
    assert_eq!(r.stdout.lines().next().unwrap(), HEADER);
    assert_eq!(sprung::present::export::simulate_header(), HEADER);
    let (header, rows) = parse_csv(&r.stdout);
    let (ref_header, ref_rows) = parse_csv(&data("tests/data/bump_paper.csv"));
    assert_eq!(rows.len(), ref_rows.len());
    assert_eq!(rows.len(), 5001, "0..5 s at 1 ms, both ends");
    for row in &rows {
        assert_eq!(row.len(), header.len());
    }
    // Every reference column (all but the force columns, which the reference does not have).
    for (rc, name) in ref_header.iter().enumerate() {
        let c = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        let peak = ref_rows.iter().map(|r| r[rc].abs()).fold(0.0, f64::max);
        let worst = rows
            .iter()
            .zip(&ref_rows)
            .map(|(o, w)| (o[c] - w[rc]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-6 * peak,
            "{name}: worst {worst:e} > 1e-6 × peak {peak:e}"
        );
    }
    // The columns the brief names, checked to be non-trivial.
    for name in ["lqr_travel", "pid_body_accel"] {
        let c = header.iter().position(|h| h == name).unwrap();
        assert!(rows.iter().any(|r| r[c].abs() > 1e-3), "{name} is all zero");
    }
    // Invariants: t = k·dt exactly (round-trip printing), no force in the passive suspension.
    let t = header.iter().position(|h| h == "t").unwrap();
    let fp = header.iter().position(|h| h == "passive_force").unwrap();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[t], k as f64 * 0.001);
        assert_eq!(row[fp], 0.0);
    }
}

#[test]
fn simulate_prints_round_trip_numbers_equal_to_the_library() {
    let a = Analysis::run(&Scenario::default()).unwrap();
    let csv = sprung::present::export::simulate_csv(&a);
    let r = sprung(&["simulate"]);
    ok(&r);
    assert_eq!(
        r.stdout, csv,
        "the binary and simulate_csv must agree byte for byte"
    );
    let (header, rows) = parse_csv(&csv);
    for s in sprung::Suspension::ALL {
        for o in sprung::Output::ALL {
            let c = header
                .iter()
                .position(|h| *h == format!("{}_{}", s.key(), o.key()))
                .unwrap();
            let sig = a.get(s).trace.get(o);
            for (k, row) in rows.iter().enumerate() {
                assert_eq!(
                    row[c].to_bits(),
                    sig[k].to_bits(),
                    "{}_{} at {k}",
                    s.key(),
                    o.key()
                );
            }
        }
    }
    for x in [
        0.0,
        -0.0,
        1e-300,
        5e-324,
        1.0 / 3.0,
        123456789.123,
        -2.5e17,
        f64::MAX,
    ] {
        assert_eq!(
            sprung::present::format::round_trip(x)
                .parse::<f64>()
                .unwrap()
                .to_bits(),
            x.to_bits()
        );
    }
}

#[test]
fn simulate_follows_the_config() {
    // A 5 cm step: at rest again, the passive body is 5 cm up with both springs unloaded (travel and
    // tyre deflection back to 0); the window has 1 + duration/dt samples.
    let r = sprung_with(
        r#"{"road": {"kind": "step", "height": 0.05, "start": 0.5}, "duration": 20, "dt": 0.002,
            "pid": {"body": {"enabled": false}, "travel": {"enabled": false}}}"#,
        &["simulate"],
    );
    ok(&r);
    let (header, rows) = parse_csv(&r.stdout);
    assert_eq!(rows.len(), 10_001);
    let last = rows.last().unwrap();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    assert!((last[col("passive_body_disp")] - 0.05).abs() < 1e-6);
    assert!(last[col("passive_travel")].abs() < 1e-6);
    assert!(last[col("passive_tyre_defl")].abs() < 1e-6);
    // With both PID loops off, the PID suspension is the passive one.
    for o in ["travel", "body_accel", "body_disp", "tyre_defl", "force"] {
        let (p, q) = (col(&format!("passive_{o}")), col(&format!("pid_{o}")));
        for row in &rows {
            assert_eq!(row[p], row[q], "{o}");
        }
    }
}

// -------------------------------------------------------------------------------------------- poles

#[test]
fn poles_match_reference() {
    let r = sprung(&["poles"]);
    ok(&r);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    let want = json("tests/data/poles_zeros_paper.json");
    for s in ["passive", "pid", "lqr"] {
        let e = &v[s];
        assert!(e["poles"].is_array(), "{s}.poles");
        for o in ["travel", "body_accel", "body_disp"] {
            assert!(e["zeros"][o].is_array(), "{s}.zeros.{o}");
            for z in e["zeros"][o].as_array().unwrap() {
                assert_eq!(z.as_array().unwrap().len(), 2);
            }
        }
        let poles = pairs(&e["poles"]);
        assert_same_roots(
            &poles,
            &pairs(&want[s]["travel"]["poles"]),
            1e-6,
            &format!("{s} poles"),
        );
        let dr = nums(&e["damping_ratios"]);
        for (p, z) in poles.iter().zip(&dr) {
            let m = p.0.hypot(p.1);
            if m > 0.0 {
                assert!((z + p.0 / m).abs() < 1e-12, "{s}: damping ratio of {p:?}");
            }
        }
    }
    for s in ["passive", "lqr"] {
        assert_eq!(v[s]["stability"], "stable");
        for o in ["travel", "body_accel", "body_disp"] {
            assert_same_roots(
                &pairs(&v[s]["zeros"][o]),
                &pairs(&want[s][o]["zeros"]),
                1e-6,
                &format!("{s} {o} zeros"),
            );
        }
    }
    // With the paper's gains the PID loop has a right-half-plane pair (see tests/data/REFERENCE.md).
    assert_eq!(v["pid"]["stability"], "unstable");
    assert!(pairs(&v["pid"]["poles"])
        .iter()
        .any(|p| p.0 > 0.0 && (p.1.abs() - 48.16).abs() < 0.01));
}

// ------------------------------------------------------------------------------------------- report

fn paper() -> Value {
    json("data/paper_tables.json")
}

/// The text between the heading of table `n` and the next blank line.
fn table_block(text: &str, n: u64) -> &str {
    let head = format!("Table {n} —");
    let start = text.find(&head).unwrap_or_else(|| panic!("no {head}"));
    let rest = &text[start..];
    &rest[..rest.find("\n\n").unwrap_or(rest.len())]
}

#[test]
fn report_text_shows_every_paper_value_beside_ours() {
    let r = sprung(&["report"]);
    ok(&r);
    let text = &r.stdout;
    let p = paper();
    let labels = [
        ("passive", "Passive"),
        ("pid", "PID active"),
        ("lqr", "LQR active"),
    ];
    for key in ["nominal", "sprung_mass_plus_20", "white_noise"] {
        assert!(text.contains(&format!("[{key}]")), "scenario {key} missing");
        let sc = &p["scenarios"][key];
        for o in ["travel", "body_accel", "body_disp"] {
            let n = sc["table_numbers"][o].as_u64().unwrap();
            let block = table_block(text, n);
            for (s, label) in labels {
                let line = block
                    .lines()
                    .find(|l| l.starts_with(label))
                    .unwrap_or_else(|| panic!("table {n}: no row {label}"));
                let tokens: Vec<&str> = line[label.len()..].split_whitespace().collect();
                for f in ["rise_time", "overshoot", "settling_time"] {
                    let want = format!("{}", sc[o][s][f].as_f64().unwrap());
                    assert!(
                        tokens.contains(&want.as_str()),
                        "table {n} {label}: {f} {want} not in {line:?}"
                    );
                }
            }
        }
    }
    assert!(text.contains("Differences from the paper"));
    assert!(
        text.contains("unstable"),
        "the PID closed loop is unstable with the paper's gains"
    );
    // Aligned: every row of a table has the same length in characters.
    let block = table_block(text, 3);
    let widths: Vec<usize> = block
        .lines()
        .skip(2)
        .take(4)
        .map(|l| l.chars().count())
        .collect();
    assert!(
        widths.windows(2).all(|w| w[0] == w[1]),
        "{widths:?}\n{block}"
    );
}

fn report_json(config: Option<&str>) -> Value {
    let r = match config {
        Some(c) => sprung_with(c, &["report", "--format", "json"]),
        None => sprung(&["report", "--format", "json"]),
    };
    ok(&r);
    serde_json::from_str(&r.stdout).unwrap()
}

/// Equal up to the last bit or two (serde_json's default float parser is not always correctly rounded).
fn same(json: &Value, x: f64) -> bool {
    json.as_f64()
        .is_some_and(|v| (v - x).abs() <= 4.0 * f64::EPSILON * x.abs())
}

fn same_opt(json: &Value, x: Option<f64>) -> bool {
    match x {
        Some(x) => same(json, x),
        None => json.is_null(),
    }
}

fn argmin(v: &[Option<f64>]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, x) in v.iter().enumerate() {
        if let Some(x) = x {
            if best.is_none_or(|(_, b)| *x < b) {
                best = Some((i, *x));
            }
        }
    }
    best.map(|(i, _)| i)
}

#[test]
fn report_json_agrees_with_the_analysis_and_the_paper() {
    let v = report_json(None);
    let p = paper();
    let keys = ["passive", "pid", "lqr"];
    let scenarios = v["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 3);
    for (sc, preset) in scenarios.iter().zip(sprung::Preset::PAPER) {
        assert_eq!(sc["key"], preset.key());
        // Our numbers are those of the analysis of the preset itself (default base).
        let a = Analysis::run(&preset.scenario()).unwrap();
        for t in sc["tables"].as_array().unwrap() {
            let o = sprung::Output::from_key(t["output"].as_str().unwrap()).unwrap();
            assert_eq!(
                t["table"],
                p["scenarios"][preset.key()]["table_numbers"][o.key()]
            );
            let rows = t["rows"].as_array().unwrap();
            for (row, s) in rows.iter().zip(sprung::Suspension::ALL) {
                let m = a.metric(s, o);
                assert!(same(&row["ours"]["peak"], m.peak), "{row}");
                assert!(same_opt(&row["ours"]["rise_time"], m.rise_time), "{row}");
                assert!(
                    same_opt(&row["ours"]["settling_time"], m.settling_time),
                    "{row}"
                );
                let cell = &p["scenarios"][preset.key()][o.key()][s.key()];
                assert_eq!(row["paper"]["overshoot"], cell["overshoot"]);
                assert_eq!(row["paper"]["rise_time"], cell["rise_time"]);
                assert_eq!(row["paper"]["settling_time"], cell["settling_time"]);
                let ratio = row["peak_ratio"].as_f64().unwrap();
                assert!((ratio - m.peak / cell["overshoot"].as_f64().unwrap()).abs() < 1e-12);
            }
            // The verdicts, recomputed here (undefined = worst; an unstable row is never best, and
            // the paper's PID is unstable, as its poles say independently of the report).
            for (row, s) in rows.iter().zip(sprung::Suspension::ALL) {
                let unstable = a.get(s).pole_zero.poles.iter().any(|p| p.re >= 0.0);
                assert_eq!(row["stable"].as_bool(), Some(!unstable), "{row}");
            }
            let col = |f: &dyn Fn(&Value) -> Option<f64>| -> Vec<Option<f64>> {
                rows.iter()
                    .map(|r| {
                        if r["stable"] == Value::Bool(true) {
                            f(r)
                        } else {
                            None
                        }
                    })
                    .collect()
            };
            let peak = argmin(&col(&|r| r["ours"]["peak"].as_f64().map(f64::abs)));
            let rise = argmin(&col(&|r| r["ours"]["rise_time"].as_f64()));
            let settle = argmin(&col(&|r| r["ours"]["settling_time"].as_f64()));
            assert_eq!(t["best"]["peak"].as_str(), peak.map(|i| keys[i]));
            assert_eq!(t["best"]["rise_time"].as_str(), rise.map(|i| keys[i]));
            assert_eq!(t["best"]["settling_time"].as_str(), settle.map(|i| keys[i]));
            // The paper's own verdicts count every row.
            let all: Vec<Option<f64>> = rows
                .iter()
                .map(|r| r["paper"]["overshoot"].as_f64().map(f64::abs))
                .collect();
            let ppeak = argmin(&all);
            assert_eq!(t["paper_best"]["peak"].as_str(), ppeak.map(|i| keys[i]));
        }
        // Whole-window figures equal the analysis'; the PID loop is unstable, the others stable.
        for (x, s) in sc["suspensions"]
            .as_array()
            .unwrap()
            .iter()
            .zip(sprung::Suspension::ALL)
        {
            let e = &a.get(s).extremes;
            assert!(same(&x["rms_body_accel"], e.rms_body_accel), "{x}");
            assert!(same(&x["max_travel"], e.max_travel), "{x}");
            assert!(same(&x["max_tyre_defl"], e.max_tyre_defl), "{x}");
            assert!(same(&x["max_force"], e.max_force), "{x}");
            let want = if s == sprung::Suspension::Pid {
                "unstable"
            } else {
                "stable"
            };
            assert_eq!(x["stability"], want, "{}", s.key());
        }
    }
    // The PID note: the right-half-plane pair of the reference, and the integrator pole at 0.
    let want = json("tests/data/poles_zeros_paper.json");
    let rhp: Vec<(f64, f64)> = pairs(&want["pid"]["travel"]["poles"])
        .into_iter()
        .filter(|p| p.0 > 1e-6 && p.1 > 0.0)
        .collect();
    assert_eq!(rhp.len(), 1);
    let pid = &scenarios[0]["suspensions"][1];
    assert_same_roots(
        &pairs(&pid["unstable_poles"]),
        &rhp,
        1e-6,
        "PID unstable poles",
    );
    assert_eq!(pairs(&pid["axis_poles"]).len(), 1);
    assert!(pairs(&pid["axis_poles"])[0].0.abs() < 1e-9);
    let notes = v["differences"]["notes"].as_array().unwrap();
    assert_eq!(notes.len(), 1, "{notes:?}");
    let note = notes[0].as_str().unwrap();
    assert!(
        note.contains("unstable") && note.contains("pole at 0") && note.contains("48.16"),
        "{note}"
    );
    let d = &v["differences"];
    assert_eq!(d["verdicts_compared"], 27);
    let agree = d["tables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            [
                "peak_verdict_agrees",
                "rise_verdict_agrees",
                "settling_verdict_agrees",
            ]
            .iter()
            .filter(|k| t[**k] == true)
            .count()
        })
        .sum::<usize>();
    assert_eq!(d["verdicts_agreeing"].as_u64().unwrap() as usize, agree);
}

#[test]
fn report_builds_on_the_config() {
    // The system is linear and starts at rest: halving the bump halves every peak of the two
    // noise-free scenarios and leaves every time unchanged.
    let full = report_json(None);
    let half = report_json(Some(r#"{"road": {"height": 0.04}}"#));
    for i in 0..2 {
        for (tf, th) in full["scenarios"][i]["tables"]
            .as_array()
            .unwrap()
            .iter()
            .zip(half["scenarios"][i]["tables"].as_array().unwrap())
        {
            for (rf, rh) in tf["rows"]
                .as_array()
                .unwrap()
                .iter()
                .zip(th["rows"].as_array().unwrap())
            {
                let (pf, ph) = (
                    rf["ours"]["peak"].as_f64().unwrap(),
                    rh["ours"]["peak"].as_f64().unwrap(),
                );
                assert!((ph - 0.5 * pf).abs() <= 1e-9 * pf.abs(), "{ph} vs {pf}/2");
                assert_eq!(rf["ours"]["peak_time"], rh["ours"]["peak_time"]);
            }
        }
    }
    // The presets' own changes are applied on top of the base.
    assert_eq!(half["scenarios"][1]["sprung_mass_error"], 0.2);
    assert_eq!(half["scenarios"][2]["noise"], true);
    assert_eq!(half["scenarios"][2]["settling_band"], 0.05);
    assert_eq!(half["scenarios"][0]["settling_band"], 0.02);
}

#[test]
fn report_without_pid_has_no_instability_note_and_pid_equals_passive() {
    let v = report_json(Some(
        r#"{"pid": {"body": {"enabled": false}, "travel": {"enabled": false}}}"#,
    ));
    assert!(v["differences"]["notes"].as_array().unwrap().is_empty());
    for sc in v["scenarios"].as_array().unwrap() {
        for t in sc["tables"].as_array().unwrap() {
            assert_eq!(t["rows"][0]["ours"], t["rows"][1]["ours"]);
        }
        assert_eq!(sc["suspensions"][1]["stability"], "stable");
    }
    let text = sprung_with(
        r#"{"pid": {"body": {"enabled": false}, "travel": {"enabled": false}}}"#,
        &["report"],
    );
    ok(&text);
    assert!(!text.stdout.contains("unstable"));
}

// ---------------------------------------------------------------------------------------- bad input

fn assert_bad(r: &Run, key: &str, what: &str) {
    assert_eq!(
        r.code,
        Some(2),
        "{what}: stdout {:?} stderr {:?}",
        r.stdout,
        r.stderr
    );
    assert!(r.stderr.ends_with('\n'), "{what}: {:?}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{what}: {:?}", r.stderr);
    assert!(
        r.stderr.contains(key),
        "{what}: {:?} does not name {key}",
        r.stderr
    );
    assert!(!r.stderr.contains("panicked"), "{what}: {:?}", r.stderr);
}

#[test]
fn bad_configs_exit_2_with_one_line_naming_the_key() {
    let cases: &[(&str, &str)] = &[
        (r#"{"lqr": {"r": 0}}"#, "lqr.r"),
        (r#"{"lqr": {"r": -1}}"#, "lqr.r"),
        (r#"{"lqr": {"r": 1e999}}"#, "lqr.r"),
        (r#"{"lqr": {"q": [1, 2, 3]}}"#, "lqr.q"),
        (r#"{"lqr": {"q": [1, 2, 3, 4, 5]}}"#, "lqr.q"),
        (r#"{"lqr": {"q": []}}"#, "lqr.q"),
        (r#"{"lqr": {"q": [1e10, 1e8, 1, -1]}}"#, "lqr.q"),
        (r#"{"lqr": {"q": [1e10, 1e8, 1, 1e999]}}"#, "lqr.q"),
        (r#"{"vehicle": {"sprung_mass": 0}}"#, "vehicle.sprung_mass"),
        (
            r#"{"vehicle": {"sprung_mass": -234}}"#,
            "vehicle.sprung_mass",
        ),
        (
            r#"{"vehicle": {"sprung_mass": 1e999}}"#,
            "vehicle.sprung_mass",
        ),
        (
            r#"{"vehicle": {"sprung_mass": -1e999}}"#,
            "vehicle.sprung_mass",
        ),
        (
            r#"{"vehicle": {"sprung_mass": "heavy"}}"#,
            "vehicle.sprung_mass",
        ),
        (
            r#"{"vehicle": {"unsprung_mass": 0}}"#,
            "vehicle.unsprung_mass",
        ),
        (r#"{"road": {"height": 1e400}}"#, "road.height"),
        (r#"{"dt": 0}"#, "dt"),
        (r#"{"dt": -0.001}"#, "dt"),
        (r#"{"dt": "small"}"#, "dt"),
        (r#"{"duration": 0}"#, "duration"),
        (r#"{"duration": -5}"#, "duration"),
        (r#"{"duration": 1000.001}"#, "duration"),
        (r#"{"duration": 5, "dt": 1e-9}"#, "duration"),
        (r#"{"bogus": 1}"#, "bogus"),
        (r#"{"vehicle": {"wheel_radius": 0.3}}"#, "wheel_radius"),
        (r#"{"lqr": {"q": [1, 1, 1, 1], "rr": 1}}"#, "rr"),
        // Numerical failures: no stabilising Riccati solution (undamped, nothing weighted), and
        // hostile magnitudes that used to hang the core.
        (
            r#"{"vehicle": {"suspension_damping": 0}, "lqr": {"q": [0, 0, 0, 0]}}"#,
            "lqr",
        ),
        (r#"{"vehicle": {"sprung_mass": 1e-160}}"#, "eigenvalues"),
        (r#"{"vehicle": {"unsprung_mass": 1e-300}}"#, "eigenvalues"),
        (r#"{"pid": {"body": {"kp": 1e100}}}"#, "discretisation"),
    ];
    for (config, key) in cases {
        assert_bad(&sprung_with(config, &["simulate"]), key, config);
    }
    // Validation comes first for every command.
    for cmd in ["lqr", "poles", "report"] {
        for (config, key) in &cases[..3] {
            assert_bad(
                &sprung_with(config, &[cmd]),
                key,
                &format!("{cmd} {config}"),
            );
        }
        assert_bad(&sprung_with(r#"{"dt": 0}"#, &[cmd]), "dt", cmd);
    }
}

#[test]
fn malformed_and_unreadable_configs_exit_2() {
    for text in [
        "{",
        "",
        "[1, 2]",
        "{\"vehicle\": {\"sprung_mass\": 234,}}",
        "nul",
        "{} {}",
        "{\"dt\": NaN}",
    ] {
        let r = sprung_with(text, &["lqr"]);
        assert_eq!(r.code, Some(2), "{text:?}: {r:?}", r = r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{text:?}: {:?}", r.stderr);
    }
    let missing = std::env::temp_dir().join("sprung-cli-test-does-not-exist.json");
    assert_bad(
        &sprung(&["lqr", "--config", missing.to_str().unwrap()]),
        "--config",
        "missing file",
    );
    let dir = std::env::temp_dir();
    assert_bad(
        &sprung(&["lqr", "--config", dir.to_str().unwrap()]),
        "--config",
        "a directory",
    );
    let f = TempFile::new(&[0x7b, 0xff, 0xfe, 0x7d]);
    assert_bad(
        &sprung(&["lqr", "--config", f.path()]),
        "--config",
        "not UTF-8",
    );
}

#[test]
fn arguments() {
    for args in [&["--help"][..], &["help"], &["-h"], &["report", "--help"]] {
        let r = sprung(args);
        ok(&r);
        assert!(
            r.stdout.contains("USAGE") && r.stdout.contains("report"),
            "{args:?}"
        );
    }
    assert_bad(&sprung(&["frobnicate"]), "frobnicate", "unknown command");
    assert_bad(&sprung(&[]), "command", "no command");
    assert_bad(
        &sprung(&["lqr", "--verbose"]),
        "--verbose",
        "unknown option",
    );
    assert_bad(&sprung(&["lqr", "--config"]), "--config", "missing value");
    assert_bad(&sprung(&["lqr", "extra"]), "extra", "extra argument");
    assert_bad(
        &sprung(&["report", "--format", "xml"]),
        "--format",
        "bad format",
    );
    assert_bad(
        &sprung(&["lqr", "--format", "json"]),
        "--format",
        "format on lqr",
    );
    let f = TempFile::new(b"{}");
    ok(&sprung(&["lqr", &format!("--config={}", f.path())]));
}

// ------------------------------------------------------------------------------------- broken pipe

#[test]
fn closed_pipe_is_a_clean_exit() {
    // 60 s at 1 ms is about 10 MB of CSV, far more than a pipe buffer.
    let f = TempFile::new(br#"{"duration": 60}"#);
    let mut child = Command::new(BIN)
        .args(["simulate", "--config", f.path()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut first = String::new();
    BufReader::new(stdout).read_line(&mut first).unwrap();
    assert_eq!(first.trim_end(), HEADER);
    // The reader is dropped here, closing the pipe.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(101), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}

/// A writer that accepts `room` bytes and then fails with `kind`.
struct Failing {
    room: usize,
    kind: std::io::ErrorKind,
}

impl Write for Failing {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.room == 0 {
            return Err(std::io::Error::new(self.kind, "closed"));
        }
        let n = buf.len().min(self.room);
        self.room -= n;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn run_on_writers() {
    let args = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut out = Vec::new();
    let mut err = Vec::new();
    assert_eq!(sprung::cli::run(args(&["simulate"]), &mut out, &mut err), 0);
    let a = Analysis::run(&Scenario::default()).unwrap();
    assert_eq!(
        String::from_utf8(out).unwrap(),
        sprung::present::export::simulate_csv(&a)
    );
    assert!(err.is_empty());
    for cmd in ["simulate", "report", "lqr", "poles"] {
        let mut pipe = Failing {
            room: 100,
            kind: std::io::ErrorKind::BrokenPipe,
        };
        let mut err = Vec::new();
        assert_eq!(
            sprung::cli::run(args(&[cmd]), &mut pipe, &mut err),
            0,
            "{cmd}"
        );
        assert!(err.is_empty(), "{cmd}");
        let mut full = Failing {
            room: 100,
            kind: std::io::ErrorKind::StorageFull,
        };
        let mut err = Vec::new();
        assert_eq!(
            sprung::cli::run(args(&[cmd]), &mut full, &mut err),
            1,
            "{cmd}"
        );
        assert_eq!(String::from_utf8(err).unwrap().lines().count(), 1, "{cmd}");
    }
}

// ------------------------------------------------------------------------------------ freq, sweep

#[test]
fn freq_and_sweep_print_the_library_csv() {
    let s = Scenario::default();
    let r = sprung(&["freq"]);
    ok(&r);
    assert_eq!(r.stdout, sprung::present::export::freq_csv(&s).unwrap());
    assert!(r.stdout.starts_with("f_hz,"));
    let r = sprung(&["sweep"]);
    ok(&r);
    assert_eq!(r.stdout, sprung::present::export::sweep_csv(&s).unwrap());
    for cmd in ["freq", "sweep"] {
        assert_bad(&sprung_with(r#"{"lqr": {"r": 0}}"#, &[cmd]), "lqr.r", cmd);
    }
}

// ------------------------------------------------------------------- metrics and exported configs

/// A valid scenario with full-precision values everywhere (at most `max_steps` steps).
fn random_scenario(r: &mut Rng, max_steps: usize) -> Scenario {
    use sprung::core::scenario::{Noise, RoadClass, RoadKind};
    let mut s = Scenario::default();
    s.vehicle.sprung_mass = r.log_uniform(50.0, 1000.0);
    s.vehicle.unsprung_mass = r.log_uniform(5.0, 200.0);
    s.vehicle.suspension_stiffness = r.log_uniform(1e3, 1e6);
    s.vehicle.suspension_damping = r.log_uniform(1.0, 1e4);
    s.vehicle.tyre_stiffness = r.log_uniform(1e4, 1e6);
    s.vehicle.tyre_damping = if r.unit() < 0.5 {
        0.0
    } else {
        r.log_uniform(1.0, 1e3)
    };
    s.sprung_mass_error = r.unit() - 0.5;
    for q in s.lqr.q.iter_mut() {
        *q = r.log_uniform(1e-2, 1e11);
    }
    s.lqr.r = r.log_uniform(1e-3, 1e3);
    for l in [&mut s.pid.body, &mut s.pid.travel] {
        l.enabled = r.unit() < 0.7;
        l.kp = r.log_uniform(1e-2, 1e6);
        l.ki = r.log_uniform(1e-2, 1e5);
        l.kd = r.log_uniform(1e-2, 1e6);
        l.n = r.log_uniform(1.0, 1e4);
    }
    s.road.kind = [RoadKind::Bump, RoadKind::Step, RoadKind::Iso8608][(r.next() % 3) as usize];
    s.road.class = RoadClass::ALL[(r.next() % 8) as usize];
    s.road.seed = r.next();
    s.road.height = 0.2 * (r.unit() - 0.5);
    s.road.length = r.log_uniform(0.5, 20.0);
    s.road.speed_kmh = r.log_uniform(5.0, 150.0);
    s.duration = r.log_uniform(0.5, 5.0);
    s.road.start = s.duration * r.unit();
    s.dt = s.duration / (10 + r.next() % (max_steps as u64 - 10)) as f64;
    s.settling_band = r.log_uniform(0.005, 0.2);
    if r.unit() < 0.5 {
        s.noise = Some(Noise {
            power: r.log_uniform(1e-8, 1e-4),
            sample_time: r.log_uniform(0.01, 0.5),
            seed: r.next(),
        });
    }
    s.validate().unwrap();
    s
}

#[test]
fn exported_configs_round_trip_exactly() {
    // In process: every exported config reads back to the same scenario, bit for bit.
    let mut r = Rng(2024);
    for _ in 0..2000 {
        let s = random_scenario(&mut r, 2000);
        let text = s.to_json_pretty();
        assert_eq!(Scenario::from_json(&text).as_ref(), Ok(&s), "{text}");
    }
    // Through the binary: `sprung --config` on the exported file computes exactly the library's
    // figures for the scenario (the same JSON text, every number in round-trip precision).
    for _ in 0..12 {
        let s = random_scenario(&mut r, 600);
        let run = sprung_with(&s.to_json_pretty(), &["metrics"]);
        ok(&run);
        let want = serde_json::to_string_pretty(&sprung::present::export::metrics_report(
            &sprung::core::figures::Figures::of(&Analysis::run(&s).unwrap()),
        ))
        .unwrap();
        assert_eq!(run.stdout.trim_end(), want, "{}", s.to_json_pretty());
        let lqr = sprung_with(&s.to_json_pretty(), &["lqr"]);
        ok(&lqr);
        let k: Vec<f64> = serde_json::from_str::<Value>(&lqr.stdout).unwrap()["k"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let design = sprung::core::lqr::design(&s.vehicle, &s.lqr).unwrap();
        assert_eq!(k, design.k.to_vec());
    }
}

#[test]
fn metrics_prints_the_figures_table() {
    let r = sprung(&["metrics"]);
    ok(&r);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    let a = Analysis::run(&Scenario::default()).unwrap();
    use sprung::{Output, Suspension};
    for s in Suspension::ALL {
        for o in Output::PAPER {
            let m = a.metric(s, o);
            let cell = &v[s.key()][o.key()];
            let opt = |x: Option<f64>| x.map_or(Value::Null, |x| serde_json::json!(x));
            assert_eq!(cell["peak"].as_f64(), Some(m.peak), "{s:?} {o:?}");
            assert_eq!(cell["rise_time"], opt(m.rise_time), "{s:?} {o:?}");
            assert_eq!(cell["settling_time"], opt(m.settling_time), "{s:?} {o:?}");
            assert_eq!(cell["peak_time"], opt(m.peak_time), "{s:?} {o:?}");
        }
        let c = &v[s.key()]["comfort"];
        assert_eq!(
            c["weighted_rms_accel"].as_f64(),
            Some(a.get(s).comfort.weighted_rms_accel)
        );
    }
    // The paper's nominal bump: the passive suspension's travel peak is Table 3's order of size.
    assert!(v["passive"]["travel"]["peak"].as_f64().unwrap().abs() > 0.01);
    assert_bad(
        &sprung_with(r#"{"dt": 0}"#, &["metrics"]),
        "dt",
        "metrics dt",
    );
    assert_bad(
        &sprung(&["metrics", "--format", "json"]),
        "--format",
        "format on metrics",
    );
}

/// `sprung svg` draws the page's charts with the same code on plotters' SVG backend: one polyline per
/// suspension and the road on a time chart, one × per closed-loop pole on the pole-zero map.
#[test]
fn svg_charts_come_from_the_same_drawing_code() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sprung"))
        .args(["svg", "--chart", "body_disp"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let svg = String::from_utf8(out.stdout).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
    assert!(
        svg.matches("<polyline").count() >= 4,
        "three suspensions and the road"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sprung"))
        .args(["svg", "--chart", "poles"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_sprung"))
        .args(["svg", "--chart", "<img src=x>"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let msg = String::from_utf8(bad.stderr).unwrap();
    assert_eq!(msg.lines().count(), 1);
    assert!(msg.contains("--chart"), "{msg}");
}

// ------------------------------------------------ hostile keys and values: rms, tradeoff, locus, tune-pid

#[test]
fn hostile_weighting_and_limits_exit_2_naming_the_key() {
    // (config, key the line must name, another word it must contain)
    let cases: &[(&str, &str, &str)] = &[
        (
            r#"{"lqr": {"weighting": "bogus"}}"#,
            "lqr.weighting",
            "bogus",
        ),
        (
            r#"{"lqr": {"weighting": "Output"}}"#,
            "lqr.weighting",
            "output",
        ),
        (r#"{"lqr": {"weighting": 3}}"#, "lqr.weighting", "integer"),
        (r#"{"lqr": {"weighting": null}}"#, "lqr.weighting", "null"),
        (
            r#"{"lqr": {"weighting": ["output"]}}"#,
            "lqr.weighting",
            "sequence",
        ),
        (
            r#"{"lqr": {"weighting": {"output": 1}}}"#,
            "lqr.weighting",
            "map",
        ),
        (r#"{"road": {"kind": 2}}"#, "road.kind", "bump"),
        (r#"{"road": {"class": null}}"#, "road.class", "\"C\""),
        (
            r#"{"lqr": {"limits": {"body_accel": 0}}}"#,
            "lqr.limits.body_accel",
            "greater than 0",
        ),
        (
            r#"{"lqr": {"limits": {"travel": -0.05}}}"#,
            "lqr.limits.travel",
            "greater than 0",
        ),
        (
            r#"{"lqr": {"limits": {"tyre_defl": "NaN"}}}"#,
            "lqr.limits.tyre_defl",
            "string",
        ),
        (
            r#"{"lqr": {"limits": {"force": "inf"}}}"#,
            "lqr.limits.force",
            "string",
        ),
        (
            r#"{"lqr": {"limits": {"force": 1e400}}}"#,
            "lqr.limits.force",
            "out of range",
        ),
        (
            r#"{"lqr": {"limits": {"force": -1e400}}}"#,
            "lqr.limits.force",
            "out of range",
        ),
        (
            r#"{"lqr": {"limits": {"travel": "0.05"}}}"#,
            "lqr.limits.travel",
            "string",
        ),
        (
            r#"{"lqr": {"limits": {"travel": null}}}"#,
            "lqr.limits.travel",
            "null",
        ),
        (
            r#"{"lqr": {"limits": {"speed": 1}}}"#,
            "lqr.limits",
            "speed",
        ),
        (r#"{"lqr": {"limits": 0.05}}"#, "lqr.limits", "float"),
    ];
    let commands: &[&[&str]] = &[
        &["rms"],
        &["lqr"],
        &["tune-pid"],
        &["tradeoff", "--n", "2"],
        &["locus", "--param", "lqr.r", "--n", "2"],
    ];
    for (config, key, word) in cases {
        for cmd in commands {
            let r = sprung_with(config, cmd);
            let what = format!("{cmd:?} {config}");
            assert_bad(&r, key, &what);
            assert!(
                r.stderr.contains(word),
                "{what}: {:?} lacks {word:?}",
                r.stderr
            );
        }
    }
}

#[test]
fn output_limits_whose_weight_is_not_a_number_exit_2_naming_the_key() {
    // Positive and finite, but 1/limit² overflows (below ~1e-154) or underflows to 0 (above ~1e154):
    // the design would meet ∞ (or a zero weight) in Q, N or R. Every command that designs with them
    // names the limit, also the grid and the locus, whose every point would fail.
    let commands: &[&[&str]] = &[
        &["rms"],
        &["lqr"],
        &["tune-pid"],
        &["locus", "--param", "lqr.r", "--n", "2"],
        &["locus", "--param", "lqr.limits.force", "--n", "2"],
    ];
    for (limit, value) in [
        ("body_accel", "1e-300"),
        ("body_accel", "1e300"),
        ("tyre_defl", "1e-160"),
        ("travel", "1e200"),
    ] {
        let config =
            format!(r#"{{"lqr": {{"weighting": "output", "limits": {{"{limit}": {value}}}}}}}"#);
        // The grid over two other limits.
        let others: Vec<String> = ["body_accel", "travel", "tyre_defl", "force"]
            .iter()
            .filter(|k| **k != limit)
            .map(|k| format!("lqr.limits.{k}"))
            .collect();
        let grid = ["tradeoff", "--x", &others[0], "--y", &others[1], "--n", "2"];
        for cmd in commands.iter().copied().chain([&grid[..]]) {
            assert_bad(
                &sprung_with(&config, cmd),
                &format!("lqr.limits.{limit}"),
                &format!("{cmd:?} {config}"),
            );
        }
    }
    // A limit the grid sets on one of its axes is no obstacle; nor are the limits in state weighting.
    let r = sprung_with(
        r#"{"lqr": {"weighting": "output", "limits": {"body_accel": 1e300}}}"#,
        &["tradeoff", "--n", "2"],
    );
    ok(&r);
    assert_eq!(r.stdout.lines().count(), 5);
    ok(&sprung_with(
        r#"{"lqr": {"limits": {"force": 1e-300}}}"#,
        &["lqr"],
    ));
    // The largest and smallest usable limits design.
    ok(&sprung_with(
        r#"{"lqr": {"weighting": "output", "limits": {"force": 1e150, "body_accel": 1e-3}}}"#,
        &["lqr"],
    ));
}

#[test]
fn nothing_weighted_but_the_force_is_the_passive_car() {
    // Q = 0 on the (stable) plant: the optimal gain is 0, not a failure to converge.
    let r = sprung_with(r#"{"lqr": {"q": [0, 0, 0, 0]}}"#, &["lqr"]);
    ok(&r);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(nums(&v["k"]), vec![0.0; 4]);
    assert_eq!(v["relative_residual"].as_f64(), Some(0.0));
    let open = pairs(&v["open_loop_poles"]);
    assert_same_roots(&pairs(&v["closed_loop_poles"]), &open, 0.0, "K = 0");
    let r = sprung_with(r#"{"lqr": {"q": [0, 0, 0, 0]}}"#, &["rms"]);
    ok(&r);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    for f in ["aw", "travel", "tyre_load"] {
        assert_eq!(v["lqr"][f], v["passive"][f], "{f}");
    }
    // Undamped, nothing weighted: still no stabilising solution (the existing case).
    assert_bad(
        &sprung_with(
            r#"{"vehicle": {"suspension_damping": 0}, "lqr": {"q": [0, 0, 0, 0]}}"#,
            &["lqr"],
        ),
        "lqr",
        "undamped",
    );
}

#[test]
fn hostile_tradeoff_and_locus_options_exit_2_naming_the_flag_or_key() {
    let log_keys = "keys with one are";
    let cases: &[(&[&str], &str)] = &[
        // --x / --y: unknown, not numeric, numeric but not a log slider, the same key twice.
        (&["tradeoff", "--x", "bogus.key"], "bogus.key"),
        (&["tradeoff", "--y", "lqr.q.9"], "lqr.q.9"),
        (&["tradeoff", "--x", "road.kind"], "road.kind"),
        (
            &["tradeoff", "--x", "vehicle.sprung_mass"],
            "vehicle.sprung_mass",
        ),
        (&["tradeoff", "--y", "road.speed_kmh"], "road.speed_kmh"),
        (
            &["tradeoff", "--x", "lqr.q.0", "--y", "lqr.q.0", "--n", "2"],
            "lqr.q.0",
        ),
        (&["tradeoff", "--x"], "--x"),
        (&["tradeoff", "--x", "lqr.q.0", "--x", "lqr.q.1"], "--x"),
        // --n
        (&["tradeoff", "--n", "0"], "--n"),
        (&["tradeoff", "--n", "1"], "--n"),
        (&["tradeoff", "--n", "10000"], "--n"),
        (&["tradeoff", "--n", "abc"], "--n"),
        (&["tradeoff", "--n", "-3"], "--n"),
        (&["tradeoff", "--n", "2.5"], "--n"),
        (&["tradeoff", "--n", ""], "--n"),
        (&["locus", "--param", "lqr.r", "--n", "0"], "--n"),
        (&["locus", "--param", "lqr.r", "--n", "1"], "--n"),
        (&["locus", "--param", "lqr.r", "--n", "10000"], "--n"),
        (&["locus", "--param", "lqr.r", "--n", "abc"], "--n"),
        // --param: missing, unknown, not numeric
        (&["locus"], "--param"),
        (&["locus", "--n", "5"], "--param"),
        (&["locus", "--param"], "--param"),
        (&["locus", "--param", "bogus"], "bogus"),
        (
            &["locus", "--param", "bogus", "--from", "1", "--to", "2"],
            "bogus",
        ),
        (
            &["locus", "--param", "road.kind", "--from", "1", "--to", "2"],
            "road.kind",
        ),
        (
            &[
                "locus",
                "--param",
                "lqr.weighting",
                "--from",
                "1",
                "--to",
                "2",
            ],
            "lqr.weighting",
        ),
        (
            &["locus", "--param", "lqr.q", "--from", "1", "--to", "2"],
            "lqr.q",
        ),
        // --from / --to: not numbers, not finite; a range with no valid value of a log key.
        (
            &["locus", "--param", "lqr.r", "--from", "nan", "--to", "1"],
            "--from",
        ),
        (
            &["locus", "--param", "lqr.r", "--from", "1", "--to", "inf"],
            "--to",
        ),
        (
            &["locus", "--param", "lqr.r", "--from", "abc", "--to", "1"],
            "--from",
        ),
        (
            &["locus", "--param", "lqr.r", "--from", "1e400", "--to", "1"],
            "--from",
        ),
        (
            &[
                "locus", "--param", "lqr.r", "--from", "-1", "--to", "-10", "--n", "3",
            ],
            "lqr.r",
        ),
        (
            &[
                "locus", "--param", "lqr.r", "--from", "-10", "--to", "-1", "--n", "3",
            ],
            "lqr.r",
        ),
        (
            &[
                "locus", "--param", "lqr.r", "--from", "0", "--to", "0", "--n", "2",
            ],
            "lqr.r",
        ),
        (
            &[
                "locus",
                "--param",
                "vehicle.sprung_mass",
                "--from",
                "-5",
                "--to",
                "-1",
            ],
            "vehicle.sprung_mass",
        ),
        // Options on the wrong command.
        (&["rms", "--x", "lqr.q.0"], "--x"),
        (&["lqr", "--n", "3"], "--n"),
        (&["tune-pid", "--param", "lqr.r"], "--param"),
        (&["tradeoff", "--param", "lqr.r"], "--param"),
        (&["tradeoff", "--from", "1"], "--from"),
        (&["locus", "--param", "lqr.r", "--y", "lqr.q.0"], "--y"),
        (&["rms", "--chart", "poles"], "--chart"),
        (&["tradeoff", "--format", "json"], "--format"),
        (&["tune-pid", "--format", "text"], "--format"),
    ];
    for (args, key) in cases {
        let r = sprung(args);
        assert_bad(&r, key, &format!("{args:?}"));
        assert!(r.stdout.is_empty(), "{args:?}: {:?}", r.stdout);
    }
    // The messages say what would be right.
    let r = sprung(&["tradeoff", "--x", "road.kind"]);
    assert!(r.stderr.contains(log_keys), "{:?}", r.stderr);
    let r = sprung(&["tradeoff", "--n", "0"]);
    assert!(r.stderr.contains("between 2 and"), "{:?}", r.stderr);
    let r = sprung(&["locus", "--param", "bogus"]);
    assert!(r.stderr.contains("--from and --to"), "{:?}", r.stderr);
    // Not hostile: a reversed range is a descending locus, a partly invalid one has gaps.
    let r = sprung(&[
        "locus", "--param", "lqr.r", "--from", "10", "--to", "0.1", "--n", "3",
    ]);
    ok(&r);
    assert_eq!(r.stdout.lines().count(), 1 + 3 * 4);
    let r = sprung(&[
        "locus", "--param", "lqr.r", "--from", "-1", "--to", "10", "--n", "4",
    ]);
    ok(&r);
    assert_eq!(r.stdout.lines().count(), 1 + 3 * 4, "the value −1 is a gap");
}
