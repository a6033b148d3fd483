//! Hostile values for every key of the hardware mode: `sprung` exits 2 with one line on stderr that
//! names the key. And the CLI's own hardware outputs: `--preset`, `sprung lqr`'s Kalman gain and
//! estimator poles, the hardware figures of `metrics` and `report`, and the applied force of `simulate`.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sprung");

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn sprung(args: &[&str], config: Option<&str>) -> Run {
    let path = std::env::temp_dir().join(format!(
        "sprung-hw-{}-{:x}.json",
        std::process::id(),
        config.map_or(0, |c| c
            .bytes()
            .fold(7u64, |h, b| h.wrapping_mul(31) ^ b as u64))
    ));
    let mut all: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    if let Some(c) = config {
        std::fs::write(&path, c).unwrap();
        all.push("--config".into());
        all.push(path.to_str().unwrap().into());
    }
    let out = Command::new(BIN).args(&all).output().unwrap();
    let _ = std::fs::remove_file(&path);
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// `{"a": {"b": value}}` for key path `a.b` (plus `extra` merged at the top level).
fn config(path: &str, value: &str, extra: &str) -> String {
    let parts: Vec<&str> = path.split('.').collect();
    let mut s = value.to_string();
    for p in parts.iter().rev() {
        s = format!("{{\"{p}\": {s}}}");
    }
    if extra.is_empty() {
        s
    } else {
        // Merge: both are objects; a key in both is merged one level down (enough for these cases).
        let mut a: serde_json::Value = serde_json::from_str(&s).unwrap();
        let b: serde_json::Value = serde_json::from_str(extra).unwrap();
        for (k, v) in b.as_object().unwrap() {
            match (a.get_mut(k), v) {
                (Some(serde_json::Value::Object(x)), serde_json::Value::Object(y)) => {
                    for (k2, v2) in y {
                        x.insert(k2.clone(), v2.clone());
                    }
                }
                _ => {
                    a[k] = v.clone();
                }
            }
        }
        a.to_string()
    }
}

fn assert_rejected(path: &str, value: &str, extra: &str) {
    let c = config(path, value, extra);
    for cmd in ["metrics", "lqr"] {
        let r = sprung(&[cmd], Some(&c));
        assert_eq!(r.code, Some(2), "{cmd} {c}: {}", r.stderr);
        assert_eq!(r.stderr.lines().count(), 1, "{c}: {}", r.stderr);
        assert!(r.stderr.contains(path), "{c}: {}", r.stderr);
        assert!(r.stdout.is_empty());
    }
}

const NUMBERS: [&str; 6] = ["1e999", "-1e999", "\"NaN\"", "true", "[1]", "{}"];

#[test]
fn every_hardware_number_rejects_non_numbers_and_infinities() {
    for path in [
        "controller.sample_time",
        "actuator.max_force",
        "actuator.time_constant",
        "vehicle.max_travel",
        "sensors.body_accel_noise",
        "sensors.travel_noise",
    ] {
        for v in NUMBERS {
            assert_rejected(path, v, "");
        }
    }
    for v in ["1", "\"yes\"", "null", "[true]"] {
        assert_rejected("controller.delay", v, "");
    }
    for path in ["lqr.design", "lqr.measurement"] {
        for v in ["\"Discrete\"", "\"kalman\"", "1", "null", "true"] {
            assert_rejected(path, v, "");
        }
    }
}

#[test]
fn out_of_range_hardware_values_are_named() {
    // A negative sample time, one that is no whole multiple of dt, one longer than the window, one
    // shorter than dt.
    for v in ["-0.001", "0.0015", "6", "0.0004", "1e300"] {
        assert_rejected("controller.sample_time", v, "");
    }
    // A sample time that is a multiple within rounding is accepted (0.003 / 0.001 = 2.9999999999999996).
    let r = sprung(
        &["metrics"],
        Some(r#"{"controller": {"sample_time": 0.003}}"#),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // A non-positive force limit.
    for v in ["0", "-2500", "-1e-300"] {
        assert_rejected("actuator.max_force", v, "");
    }
    // A negative, too small or huge time constant.
    for v in ["-0.01", "1e-300", "1e300"] {
        assert_rejected("actuator.time_constant", v, "");
    }
    // A zero or negative stroke.
    for v in ["0", "-0.1"] {
        assert_rejected("vehicle.max_travel", v, "");
    }
    // Zero noise with the sensors on: V is singular. Negative or huge noise always.
    let sensors = r#"{"lqr": {"measurement": "sensors"}}"#;
    for path in ["sensors.body_accel_noise", "sensors.travel_noise"] {
        assert_rejected(path, "0", sensors);
        assert_rejected(path, "1e-300", sensors);
        assert_rejected(path, "-1e-6", "");
        assert_rejected(path, "1e200", "");
    }
    // The Kalman filter's process noise is the road at its speed: a step road at 0 km/h has none.
    assert_rejected(
        "road.speed_kmh",
        "0",
        r#"{"lqr": {"measurement": "sensors"}, "road": {"kind": "step"}}"#,
    );
    // Without a suspension spring the free travel has no Kalman filter.
    assert_rejected(
        "lqr.measurement",
        "\"sensors\"",
        r#"{"vehicle": {"suspension_stiffness": 0}}"#,
    );
    // Zero noise with full-state feedback is no error (the sensors are not used).
    let r = sprung(
        &["metrics"],
        Some(r#"{"sensors": {"body_accel_noise": 0, "travel_noise": 0}}"#),
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // A discrete design needs a sample time.
    assert_rejected("lqr.design", "\"discrete\"", "");
    // An unknown key in a hardware section.
    assert_rejected("controller.rate", "1", "");
    assert_rejected("actuator.bandwidth", "1", "");
    assert_rejected("sensors.gyro_noise", "1", "");
}

#[test]
fn a_bad_preset_is_named() {
    let r = sprung(&["metrics", "--preset", "real"], None);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("--preset") && r.stderr.contains("realistic_hardware"));
    let r = sprung(&["metrics", "--preset"], None);
    assert_eq!(r.code, Some(2));
}

#[test]
fn lqr_reports_the_kalman_filter_with_sensors() {
    let r = sprung(&["lqr", "--preset", "realistic_hardware"], None);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let l = v["kalman_gain"].as_array().unwrap();
    assert_eq!(l.len(), 4);
    assert!(l.iter().all(|row| row.as_array().unwrap().len() == 2));
    let est = v["estimator_poles"].as_array().unwrap();
    assert_eq!(est.len(), 4);
    assert!(est.iter().all(|p| p[0].as_f64().unwrap() < 0.0));
    // Without hardware, exactly the keys of before.
    let plain = sprung(&["lqr"], None);
    let p: serde_json::Value = serde_json::from_str(&plain.stdout).unwrap();
    let keys: Vec<&String> = p.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "closed_loop_poles",
            "k",
            "open_loop_poles",
            "p",
            "relative_residual"
        ]
    );
    // The CARE part is the same with hardware on.
    assert_eq!(v["k"], p["k"]);
    // A discrete design reports the DARE's gain, stable in the z-plane.
    let r = sprung(
        &["lqr"],
        Some(r#"{"controller": {"sample_time": 0.002}, "lqr": {"design": "discrete"}}"#),
    );
    let d: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(d["discrete"]["sample_time"].as_f64(), Some(0.002));
    assert!(d["discrete"]["closed_loop_poles"]
        .as_array()
        .unwrap()
        .iter()
        .all(|z| z[0].as_f64().unwrap().hypot(z[1].as_f64().unwrap()) < 1.0));
    assert!(d.get("kalman_gain").is_none());
}

#[test]
fn metrics_report_and_simulate_carry_the_hardware() {
    let r = sprung(&["metrics", "--preset", "realistic_hardware"], None);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let m: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for s in ["passive", "pid", "lqr"] {
        let h = &m[s]["hardware"];
        for k in ["at_limit", "beyond_stroke", "off_road"] {
            let t = h[k].as_f64().unwrap();
            assert!((0.0..=5.0).contains(&t), "{s} {k} {t}");
        }
    }
    assert_eq!(m["passive"]["hardware"]["at_limit"].as_f64(), Some(0.0));
    let plain = sprung(&["metrics"], None);
    assert!(!plain.stdout.contains("hardware"));
    let rep = sprung(&["report", "--preset", "realistic_hardware"], None);
    assert_eq!(rep.code, Some(0), "{}", rep.stderr);
    assert!(rep.stdout.contains("beyond stroke") && rep.stdout.contains("off road"));
    assert!(!sprung(&["report"], None).stdout.contains("beyond stroke"));
    // simulate: the force column is the applied force, within the limit.
    let sim = sprung(&["simulate", "--preset", "realistic_hardware"], None);
    let mut lines = sim.stdout.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.ends_with("_force"))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(cols.len(), 3);
    let mut peak: f64 = 0.0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        for &c in &cols {
            peak = peak.max(f[c].parse::<f64>().unwrap().abs());
        }
    }
    assert!(peak <= 2500.0 && peak > 1000.0, "{peak}");
}
