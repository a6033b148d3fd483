use super::*;
use crate::core::scenario::{Noise, Preset};

#[test]
fn the_python_script_carries_the_whole_config_and_no_placeholder() {
    let s = Preset::CtmsBus.scenario();
    let py = script(&s, ScriptFormat::Python).unwrap();
    assert!(!py.contains("@@"));
    assert!(py.contains("\"tyre_damping\": 15020.0"));
    assert!(py.contains("ROAD_SAMPLES = None"));
    assert!(py.contains("ct.lqr("));
    // The embedded JSON reads back to the same scenario.
    let start = py.find("r\"\"\"").unwrap() + 4;
    let end = start + py[start..].find("\"\"\"").unwrap();
    assert_eq!(Scenario::from_json(&py[start..end]).unwrap(), s);
}

#[test]
fn a_random_road_is_written_sample_by_sample() {
    let s = Scenario {
        noise: Some(Noise::default()),
        ..Scenario::default()
    };
    let py = script(&s, ScriptFormat::Python).unwrap();
    let zr = road::samples(&s);
    let start = py.find("ROAD_SAMPLES = [").unwrap() + "ROAD_SAMPLES = ".len();
    let end = start + py[start..].find(']').unwrap() + 1;
    let parsed: Vec<f64> = serde_json::from_str(&py[start..end].replace("\n", "")).unwrap();
    assert_eq!(parsed, zr);
    let m = script(&s, ScriptFormat::Matlab).unwrap();
    assert!(!m.contains("@@"));
    assert!(m.contains("lqr(a_nom, bf_nom"));
    assert!(m.matches(" ...\n").count() >= zr.len() / 8);
}

#[test]
fn a_bad_scenario_gets_no_script_and_the_error_names_the_key() {
    let mut s = Scenario::default();
    s.vehicle.sprung_mass = -1.0;
    let e = script(&s, ScriptFormat::Python).unwrap_err();
    assert!(crate::error::FieldError::from(e)
        .message
        .contains("vehicle.sprung_mass"));
    assert_eq!(ScriptFormat::from_key("python"), Some(ScriptFormat::Python));
    assert_eq!(ScriptFormat::from_key("octave"), None);
    let e = script_from("print(1)", &Scenario::default(), ScriptFormat::Python).unwrap_err();
    assert!(crate::error::FieldError::from(e)
        .message
        .contains("template.py"));
}
