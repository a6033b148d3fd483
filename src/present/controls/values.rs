//! The mapping between the controls' values and the [`Scenario`]: a control's value read from a
//! scenario ([`get`]) and values applied to one ([`apply`]), by config key path through serde.

use serde_json::Value;

use super::{all_specs, Kind, Raw, NULL_AT_ZERO};
use crate::core::scenario::{config_slot, Noise, Scenario};
use crate::error::FieldError;

/// The value of `path` in `s`, as the page shows it.
pub fn get(s: &Scenario, path: &str) -> Option<Raw> {
    if path == "noise" {
        return Some(Raw::Bool(s.noise.is_some()));
    }
    let v = if let Some(rest) = path.strip_prefix("noise.") {
        // Show the noise settings even while noise is off.
        let n = s.noise.unwrap_or_default();
        serde_json::to_value(n).ok()?.get(rest)?.clone()
    } else {
        config_slot(&mut serde_json::to_value(s).ok()?, path)?.take()
    };
    match v {
        Value::Null if NULL_AT_ZERO.contains(&path) => Some(Raw::Number(0.0)),
        Value::Number(n) => n.as_f64().map(Raw::Number),
        Value::Bool(b) => Some(Raw::Bool(b)),
        Value::String(t) => Some(Raw::Text(t)),
        _ => None,
    }
}

/// Applies control values (path, raw) to a copy of `base`. Numbers must be finite; keys and types are
/// checked by serde exactly as for a config file. Range checks are left to [`Scenario::validate`].
pub fn apply(base: &Scenario, values: &[(String, Raw)]) -> Result<Scenario, FieldError> {
    // Finite numbers at the keys of plain floats (a slider's) are set in place: the config's JSON
    // gives the same scenario, as a float reads back to the bit (`Scenario::with_number`'s test),
    // without serialising the scenario and reading a section back.
    let mut direct = base.clone();
    let all_direct = values.iter().all(|(path, raw)| match raw {
        Raw::Number(x) if x.is_finite() => direct.number_slot(path).map(|v| *v = *x).is_some(),
        _ => false,
    });
    if all_direct {
        return Ok(direct);
    }
    let (v, changed) = config_of(base, values)?;
    read_back(base, &v, &changed)
}

/// The config of `base` with `values` set, and the top-level keys whose values changed.
fn config_of<'p>(
    base: &Scenario,
    values: &'p [(String, Raw)],
) -> Result<(Value, Vec<&'p str>), FieldError> {
    let mut v = serde_json::to_value(base).map_err(|e| FieldError {
        field: "config".into(),
        message: e.to_string(),
    })?;
    // The sections whose values change: only those are read back (see the end).
    let mut changed: Vec<&str> = Vec::new();
    let mut noise_on = base.noise.is_some();
    let mut noise = base.noise.unwrap_or_default();
    let mut noise_fields: Vec<(String, Value)> = Vec::new();
    // The integer keys, found in one pass over the table (a search per value would be one pass each).
    let integers: Vec<&str> = all_specs()
        .filter(|s| s.kind == Kind::Integer)
        .map(|s| s.path)
        .collect();
    for (path, raw) in values {
        let json = match raw {
            Raw::Number(x) => {
                if !x.is_finite() {
                    return Err(FieldError {
                        field: path.clone(),
                        message: format!("{path} must be a finite number"),
                    });
                }
                let integer = integers.contains(&path.as_str());
                if *x == 0.0 && NULL_AT_ZERO.contains(&path.as_str()) {
                    Value::Null
                } else if integer {
                    if *x < 0.0 || x.fract() != 0.0 || *x > 9.0e15 {
                        return Err(FieldError {
                            field: path.clone(),
                            message: format!("{path} must be a whole number 0 or more, got {x}"),
                        });
                    }
                    Value::from(*x as u64)
                } else {
                    serde_json::Number::from_f64(*x)
                        .map(Value::Number)
                        .unwrap_or(Value::Null)
                }
            }
            Raw::Bool(b) => Value::Bool(*b),
            Raw::Text(t) => Value::String(t.clone()),
        };
        if path == "noise" {
            noise_on = matches!(raw, Raw::Bool(true));
        } else if let Some(rest) = path.strip_prefix("noise.") {
            noise_fields.push((rest.to_string(), json));
        } else {
            match config_slot(&mut v, path) {
                Some(slot) => {
                    if !same_bits(slot, &json) {
                        // The top-level key: up to the first `.` (or `/`, see `config_slot`).
                        let key = path.split(['.', '/']).next().unwrap_or_default();
                        if !changed.contains(&key) {
                            changed.push(key);
                        }
                        *slot = json;
                    }
                }
                None => {
                    return Err(FieldError {
                        field: path.clone(),
                        message: format!("{path} is not a config key"),
                    })
                }
            }
        }
    }
    // The noise is read back where it is switched or any of its settings is given.
    if noise_on != base.noise.is_some() || !noise_fields.is_empty() {
        changed.push("noise");
    }
    if !noise_fields.is_empty() {
        let mut nv = serde_json::to_value(noise).map_err(|e| FieldError {
            field: "noise".into(),
            message: e.to_string(),
        })?;
        for (k, val) in noise_fields {
            if let Some(slot) = nv.get_mut(&k) {
                *slot = val;
            }
        }
        noise = serde_json::from_value::<Noise>(nv).map_err(|e| FieldError {
            field: "noise".into(),
            message: e.to_string(),
        })?;
    }
    if let Some(obj) = v.as_object_mut() {
        obj.insert(
            "noise".into(),
            if noise_on {
                serde_json::to_value(noise).unwrap_or(Value::Null)
            } else {
                Value::Null
            },
        );
    }
    Ok((v, changed))
}

/// The scenario of the config `v`, which is `base`'s but in the top-level keys `changed`. A config
/// of finite numbers (every scenario the page holds) reads back from its JSON to the bit, so only
/// those keys are read ([`Scenario::with_keys_json`]): reading the whole config was most of the time
/// an update spent reading its controls.
fn read_back(base: &Scenario, v: &Value, changed: &[&str]) -> Result<Scenario, FieldError> {
    let mut part = serde_json::Map::new();
    for key in changed {
        part.insert(key.to_string(), v[*key].clone());
    }
    Ok(base.with_keys_json(&Value::Object(part).to_string(), changed)?)
}

/// Whether a control's value (a number, a flag or a word) is its slot's to the bit (a number's sign
/// of zero included, which `==` ignores).
fn same_bits(a: &Value, b: &Value) -> bool {
    match (a, b) {
        // `==` compares the kind (integer or float) and the value; of the floats a JSON number can
        // hold (never NaN), only ±0 are equal with other bits.
        (Value::Number(x), Value::Number(y)) => {
            x == y && x.as_f64().map(f64::is_sign_negative) == y.as_f64().map(f64::is_sign_negative)
        }
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_control_reads_a_config_key() {
        let s = Scenario::default();
        for spec in all_specs() {
            assert!(
                get(&s, spec.path).is_some(),
                "{} is not a config key",
                spec.path
            );
        }
    }

    #[test]
    fn every_slider_but_the_noises_sets_its_float_in_place_as_the_json_does() {
        use crate::core::scenario::Preset;
        for spec in all_specs() {
            let slider = matches!(spec.kind, Kind::Linear { .. } | Kind::Log { .. });
            // The noise's keys and the force limit are in options.
            let plain =
                slider && !spec.path.starts_with("noise.") && !NULL_AT_ZERO.contains(&spec.path);
            let mut s = Scenario::default();
            assert_eq!(s.number_slot(spec.path).is_some(), plain, "{}", spec.path);
            if !plain {
                continue;
            }
            // Each preset's value and a value off every preset's, set in place and through the
            // config's JSON: the same scenario (to the bit of every float: compared as JSON too).
            for p in Preset::ALL {
                let base = p.scenario();
                let Some(Raw::Number(x)) = get(&base, spec.path) else {
                    panic!("{}", spec.path)
                };
                for v in [x, x * 1.5 + 1e-3, -0.0] {
                    let values = [(spec.path.to_string(), Raw::Number(v))];
                    let direct = apply(&base, &values).expect("a finite number applies");
                    let (json, changed) = config_of(&base, &values).unwrap();
                    let by_json = read_back(&base, &json, &changed).unwrap();
                    assert_eq!(direct, by_json, "{} = {v}", spec.path);
                    assert_eq!(
                        serde_json::to_string(&direct).unwrap(),
                        serde_json::to_string(&by_json).unwrap()
                    );
                }
            }
        }
    }

    #[test]
    fn applying_the_shown_values_changes_nothing() {
        let s = Scenario::default();
        let values: Vec<(String, Raw)> = all_specs()
            .map(|spec| (spec.path.to_string(), get(&s, spec.path).unwrap()))
            .collect();
        assert_eq!(apply(&s, &values).unwrap(), s);
    }

    /// Each control moved alone, to every preset's value, sets that control and no other; a key that
    /// is not a config key's path is refused by name. A `/` separates keys in finding a slot, as in
    /// the JSON pointer of before (the checks on the path itself, for the noise's keys, the integer
    /// keys and `actuator.max_force`, take dots only, as before).
    #[test]
    fn apply_moves_each_control_alone_and_refuses_malformed_keys() {
        use crate::core::scenario::Preset;
        let base = Scenario::default();
        let mut moved = 0;
        for preset in Preset::ALL {
            let other = preset.scenario();
            for spec in all_specs().filter(|s| !s.path.starts_with("noise")) {
                let value = get(&other, spec.path).unwrap();
                let out = apply(&base, &[(spec.path.to_string(), value.clone())]).unwrap();
                assert_eq!(
                    get(&out, spec.path),
                    Some(value),
                    "{preset:?} {}",
                    spec.path
                );
                for q in all_specs().filter(|q| q.path != spec.path) {
                    assert_eq!(
                        get(&out, q.path),
                        get(&base, q.path),
                        "{} moved {}",
                        spec.path,
                        q.path
                    );
                }
                moved += usize::from(get(&base, spec.path) != get(&other, spec.path));
            }
        }
        assert!(
            moved > 10,
            "{moved} controls differ from the default in the presets"
        );
        for key in [
            "lqr.q.+1",
            "lqr.q.01",
            "lqr.q.9",
            "vehicle..sprung_mass",
            "",
            "nope",
        ] {
            let err = apply(&base, &[(key.into(), Raw::Number(1.0))]).unwrap_err();
            assert_eq!(err.field, key);
            assert!(
                err.message.contains("not a config key"),
                "{key:?}: {}",
                err.message
            );
        }
        let slash = apply(&base, &[("vehicle/sprung_mass".into(), Raw::Number(300.0))]).unwrap();
        assert_eq!(slash.vehicle.sprung_mass, 300.0);
    }

    /// Reading back the changed sections alone gives the scenario that reading the whole config
    /// gives, to the bit (its JSON), or the same error, field and message, but for the error's
    /// position in the text: every preset as the base, every control set to each preset's value,
    /// to ±0, a huge, a subnormal, a negative and a whole number, a flag and a word, each with a
    /// second control moved. (`config_of` makes the config the whole read took before this one.)
    #[test]
    fn reading_back_the_changed_sections_is_reading_the_whole_config() {
        use crate::core::scenario::Preset;
        let position = |m: &str| m.split(" at line ").next().unwrap_or(m).to_string();
        let bases: Vec<Scenario> = Preset::ALL.iter().map(|p| p.scenario()).collect();
        let (mut read, mut refused) = (0, 0);
        for base in &bases {
            for spec in all_specs() {
                let mut raws: Vec<Raw> = bases.iter().filter_map(|b| get(b, spec.path)).collect();
                raws.extend([-0.0, 0.0, 1e300, 5e-324, -3.5, 7.0].map(Raw::Number));
                raws.extend([Raw::Bool(true), Raw::Text("nope".into())]);
                for raw in raws {
                    let values = [
                        (spec.path.to_string(), raw.clone()),
                        ("lqr.q.1".to_string(), Raw::Number(123.0)),
                    ];
                    let Ok((v, changed)) = config_of(base, &values) else {
                        continue;
                    };
                    let sections = read_back(base, &v, &changed);
                    let whole =
                        Scenario::from_json_unchecked(&v.to_string()).map_err(FieldError::from);
                    let json = |s: &Scenario| serde_json::to_string(s).unwrap();
                    match (sections, whole) {
                        (Ok(a), Ok(b)) => {
                            assert_eq!(json(&a), json(&b), "{} = {raw:?}", spec.path);
                            read += 1;
                        }
                        (Err(a), Err(b)) => {
                            assert_eq!(a.field, b.field, "{} = {raw:?}", spec.path);
                            assert_eq!(position(&a.message), position(&b.message));
                            refused += 1;
                        }
                        (a, b) => panic!("{} = {raw:?}: {a:?} against {b:?}", spec.path),
                    }
                }
            }
        }
        assert!(
            read > 1000 && refused > 100,
            "{read} read, {refused} refused"
        );
        // Two bad values in two sections: the same one is reported (the keys are read in order).
        let base = Scenario::default();
        let bad = [
            ("road.kind".to_string(), Raw::Text("nope".into())),
            ("lqr.weighting".to_string(), Raw::Number(1.0)),
            ("vehicle.sprung_mass".to_string(), Raw::Bool(true)),
        ];
        for pair in [[0, 1], [1, 0], [0, 2], [2, 1]] {
            let values = pair.map(|i| bad[i].clone());
            let (v, changed) = config_of(&base, &values).unwrap();
            let a = read_back(&base, &v, &changed).unwrap_err();
            let b = Scenario::from_json_unchecked(&v.to_string()).unwrap_err();
            assert_eq!(a.field, FieldError::from(b).field, "{pair:?}");
        }
    }

    #[test]
    fn apply_sets_one_field_and_keeps_the_others() {
        let s = Scenario::default();
        let out = apply(&s, &[("lqr.q.2".into(), Raw::Number(42.0))]).unwrap();
        assert_eq!(out.lqr.q, vec![1e10, 1e8, 42.0, 1.0]);
        assert_eq!(out.vehicle, s.vehicle);
        let err = apply(&s, &[("lqr.r".into(), Raw::Number(f64::NAN))]).unwrap_err();
        assert_eq!(err.field, "lqr.r");
        let on = apply(
            &s,
            &[
                ("noise".into(), Raw::Bool(true)),
                ("noise.seed".into(), Raw::Number(7.0)),
            ],
        )
        .unwrap();
        assert_eq!(on.noise.unwrap().seed, 7);
        assert_eq!(on.noise.unwrap().power, Noise::default().power);
    }
}
