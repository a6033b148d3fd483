//! Every lesson under www/lessons/: listed in index.json, parses, its fragment decodes without a
//! message, its view exists, and every figure key it names is a live figure of its scenario's analysis.

use std::collections::BTreeSet;

use sprung::core::analysis::Analysis;
use sprung::present::{figure_keys, lessons, permalink};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/www/lessons");

#[test]
fn every_lesson_file_is_listed_decodes_and_names_live_figures() {
    let index = std::fs::read_to_string(format!("{DIR}/index.json")).unwrap();
    let names = lessons::parse_index(&index).unwrap();
    assert!(
        names.len() >= 6,
        "at least six lessons, got {}",
        names.len()
    );
    let listed: BTreeSet<&str> = names.iter().map(String::as_str).collect();
    assert_eq!(listed.len(), names.len(), "a lesson listed twice");
    let on_disk: BTreeSet<String> = std::fs::read_dir(DIR)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json") && n != "index.json")
        .collect();
    assert_eq!(
        on_disk,
        listed
            .iter()
            .map(|s| s.to_string())
            .collect::<BTreeSet<_>>(),
        "every lesson file is in index.json and every listed file exists"
    );
    for name in &names {
        let text = std::fs::read_to_string(format!("{DIR}/{name}")).unwrap();
        let lesson = lessons::parse(name, &text).unwrap_or_else(|e| panic!("{e}"));
        let decoded = permalink::decode(&lesson.fragment);
        assert!(decoded.errors.is_empty(), "{name}: {:?}", decoded.errors);
        let a = Analysis::run(&decoded.scenario).unwrap_or_else(|e| panic!("{name}: {e}"));
        for key in &lesson.figures {
            assert!(figure_keys::exists(key), "{name}: {key}");
            let f = figure_keys::figure(&a, key).unwrap();
            assert!(f.value.is_ok(), "{name}: {key} has no value: {:?}", f.value);
        }
        let answer = lessons::answer_markup(&lesson, &a);
        assert_eq!(
            answer.matches("<li data-figure=").count(),
            lesson.figures.len(),
            "{name}"
        );
    }
}

#[test]
fn the_lessons_ask_what_they_claim() {
    // The PID lesson's scenario really has an unstable PID and a stable LQR; the tuned-PID lesson's
    // really has a stable PID; the mass lesson's plant really is 351 kg (234 × 1.5).
    let load = |name: &str| {
        let text = std::fs::read_to_string(format!("{DIR}/{name}")).unwrap();
        let l = lessons::parse(name, &text).unwrap();
        Analysis::run(&permalink::decode(&l.fragment).scenario).unwrap()
    };
    let v = |a: &Analysis, k: &str| figure_keys::figure(a, k).unwrap().value.unwrap();
    let a = load("why-the-paper-pid-is-unstable.json");
    assert!(v(&a, "poles.pid.max_real") > 0.0 && v(&a, "poles.lqr.max_real") < 0.0);
    let a = load("lqr-vs-tuned-pid.json");
    assert!(v(&a, "poles.pid.max_real") < 0.0);
    assert!(v(&a, "efficiency.pid") <= 1.0 + 1e-9 && v(&a, "efficiency.lqr") <= 1.0 + 1e-9);
    let a = load("robustness-to-mass.json");
    assert!((v(&a, "plant.sprung_mass") - 351.0).abs() < 1e-9);
    // The hardware lesson's claims: the ideal PID asks for far more than 2.5 kN (the README's figure
    // for the paper's bump: about 4.6 kN); on the Realistic hardware preset the applied force stays
    // within ±2.5 kN, the PID spends time at the limit and is no longer stable, and the LQR is stable.
    let ideal = Analysis::run(&sprung::Scenario::default()).unwrap();
    let f = v(&ideal, "extremes.pid.max_force");
    assert!(f > 4000.0 && f < 5200.0, "{f}");
    let a = load("hardware-limits.json");
    for s in ["pid", "lqr"] {
        let f = v(&a, &format!("extremes.{s}.max_force"));
        assert!(f <= 2500.0 * (1.0 + 1e-12), "{s}: {f}");
    }
    assert!(v(&a, "hardware.pid.at_limit") > 1.0);
    assert!(v(&a, "poles.pid.max_real") > 0.0 && v(&a, "poles.lqr.max_real") < 0.0);
}
