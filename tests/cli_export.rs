//! `sprung export` and `sprung benchmarks`: arguments, hostile input and the figures against
//! independent evaluations (the published values and closed forms). The Python script's numbers are
//! compared with `sprung metrics` by scripts/export-check.sh (python-control in a venv).

use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_sprung");

fn sprung(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn config(text: &str) -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let p = std::env::temp_dir().join(format!(
        "sprung-cli-export-{}-{}.json",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::write(&p, text).unwrap();
    p
}

fn bad(args: &[&str], needle: &str) {
    let (code, out, err) = sprung(args);
    assert_eq!(code, Some(2), "{args:?}: {err}");
    assert!(out.is_empty(), "{args:?}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

#[test]
fn export_needs_a_known_format_and_a_good_config() {
    bad(&["export"], "--format");
    bad(&["export", "--format", "octave"], "--format");
    bad(&["export", "--format", "json"], "--format");
    bad(
        &["export", "--format", "python", "--format", "matlab"],
        "--format",
    );
    bad(&["report", "--format", "python"], "--format");
    bad(&["lqr", "--format", "python"], "--format");
    for (cfg, key) in [
        (
            r#"{"vehicle": {"tyre_damping": -1}}"#,
            "vehicle.tyre_damping",
        ),
        (r#"{"vehicle": {"sprung_mass": 0}}"#, "vehicle.sprung_mass"),
        (r#"{"lqr": {"r": "x"}}"#, "lqr.r"),
        (r#"{"dt": 1e-9}"#, "dt"),
        (r#"{"frobnicate": 1}"#, "frobnicate"),
    ] {
        let p = config(cfg);
        for f in ["python", "matlab"] {
            bad(
                &["export", "--format", f, "--config", p.to_str().unwrap()],
                key,
            );
        }
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn export_writes_each_script() {
    let (code, py, _) = sprung(&["export", "--format", "python"]);
    assert_eq!(code, Some(0));
    assert!(py.starts_with("#!/usr/bin/env python3"));
    assert!(py.contains("import control as ct") && py.contains("ct.lqr("));
    let (code, m, _) = sprung(&["export", "--format=matlab"]);
    assert_eq!(code, Some(0));
    assert!(m.contains("function sprung_crosscheck()") && m.contains("jsonencode"));
}

#[test]
fn benchmarks_give_the_published_poles_and_closed_form_invariant_points() {
    let (code, out, err) = sprung(&["benchmarks"]);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let bus = &v[0];
    assert_eq!(bus["preset"], "ctms_bus");
    // CTMS publishes −23.9758 ± 35.1869j and −0.1098 ± 5.2504j (4 decimals).
    let poles = bus["open_loop_poles"].as_array().unwrap();
    for (p, want) in poles.iter().zip([[-23.9758, 35.1869], [-0.1098, 5.2504]]) {
        assert!((p[0].as_f64().unwrap() - want[0]).abs() < 5e-5, "{p}");
        assert!((p[1].as_f64().unwrap() - want[1]).abs() < 5e-5, "{p}");
    }
    // Tyre damping 15020 N·s/m: no invariant point.
    assert!(bus["invariant_rad_s"][0].is_null() && bus["invariant_rad_s"][1].is_null());
    assert_eq!(bus["spec"].as_array().unwrap().len(), 3);
    let mw = &v[1];
    assert_eq!(mw["preset"], "mathworks_quarter_car");
    let w = |i: usize| mw["invariant_rad_s"][i].as_f64().unwrap();
    assert!((w(0) - (190_000.0f64 / 60.0).sqrt()).abs() < 1e-9 * w(0));
    assert!((w(1) - (190_000.0f64 / 360.0).sqrt()).abs() < 1e-9 * w(1));
    // Its open-loop poles: the characteristic polynomial of eq. 4 has these roots; check the
    // product of all four poles (= det A = ks·kus/(ms·mus)) independently.
    let poles = mw["open_loop_poles"].as_array().unwrap();
    let prod: f64 = poles
        .iter()
        .map(|p| {
            let (re, im) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            if im > 0.0 {
                re * re + im * im
            } else {
                re
            }
        })
        .product();
    let det = 16_000.0 * 190_000.0 / (300.0 * 60.0);
    assert!((prod - det).abs() < 1e-9 * det, "{prod} vs {det}");
}
