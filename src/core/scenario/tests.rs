use super::preset::overlay_differences;
use super::*;

#[test]
fn a_preset_on_the_default_base_is_the_preset() {
    for p in Preset::ALL {
        assert_eq!(p.apply_to(&Scenario::default()), p.scenario(), "{p:?}");
    }
}

#[test]
fn a_preset_sets_its_keys_and_keeps_every_other() {
    let mut base = Scenario::default();
    base.vehicle.sprung_mass = 300.0;
    base.lqr.q[1] = 5e7;
    base.road.kind = RoadKind::Step;
    base.settling_band = 0.03;
    let s = Preset::WhiteNoise.apply_to(&base);
    // The preset's keys.
    assert_eq!(s.noise, Preset::WhiteNoise.scenario().noise);
    assert_eq!(s.settling_band, 0.05);
    // Every other key is the base's.
    assert_eq!(s.vehicle.sprung_mass, 300.0);
    assert_eq!(s.lqr.q[1], 5e7);
    assert_eq!(s.road.kind, RoadKind::Step);
    let s = Preset::SprungMassPlus20.apply_to(&base);
    assert_eq!(s.sprung_mass_error, 0.2);
    assert_eq!(s.settling_band, 0.03);
    assert_eq!(s.noise, None);
    // The nominal preset differs from the default in nothing, so it changes nothing.
    assert_eq!(Preset::Nominal.apply_to(&base), base);
}

#[test]
fn overlay_walks_objects_and_replaces_leaves() {
    use serde_json::json;
    let mut t = json!({"a": {"x": 1, "y": 2}, "q": [1, 2], "n": null});
    let p = json!({"a": {"x": 1, "y": 3}, "q": [1, 5], "n": {"power": 1}});
    let d = json!({"a": {"x": 1, "y": 2}, "q": [1, 2], "n": null});
    overlay_differences(&mut t, &p, &d);
    assert_eq!(
        t,
        json!({"a": {"x": 1, "y": 3}, "q": [1, 5], "n": {"power": 1}})
    );
    let mut t = json!({"a": {"x": 9, "y": 9}, "q": [7, 7], "n": null});
    overlay_differences(&mut t, &d, &d);
    assert_eq!(t, json!({"a": {"x": 9, "y": 9}, "q": [7, 7], "n": null}));
}

#[test]
fn with_number_sets_a_number_as_its_json_round_trip_does() {
    // The direct path for the plain numbers gives what the config's JSON gives, for every such key,
    // both weightings, and hostile values (errors compared by their text).
    let mut output = Scenario::default();
    output.lqr.weighting = Weighting::Output;
    let keys = [
        "lqr.q.0",
        "lqr.q.1",
        "lqr.q.2",
        "lqr.q.3",
        "lqr.r",
        "lqr.limits.body_accel",
        "lqr.limits.travel",
        "lqr.limits.tyre_defl",
        "lqr.limits.force",
        "vehicle.sprung_mass",
        "vehicle.unsprung_mass",
        "vehicle.suspension_stiffness",
        "vehicle.suspension_damping",
        "vehicle.tyre_stiffness",
        "vehicle.tyre_damping",
        "vehicle.max_travel",
        "sprung_mass_error",
        "pid.body.kp",
        "pid.body.ki",
        "pid.body.kd",
        "pid.body.n",
        "pid.travel.kp",
        "pid.travel.ki",
        "pid.travel.kd",
        "pid.travel.n",
        "road.height",
        "road.length",
        "road.speed_kmh",
        "road.start",
        "controller.sample_time",
        "actuator.time_constant",
        "sensors.body_accel_noise",
        "sensors.travel_noise",
        "duration",
        "dt",
        "settling_band",
    ];
    let values = [
        1.0,
        3.7e-3,
        1e12,
        1e-300,
        1e300,
        0.0,
        -0.0,
        -1.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE / 8.0,
    ];
    for base in [Scenario::default(), output] {
        for key in keys {
            assert!(
                base.with_slot(key, 1.0).is_some(),
                "{key} takes the direct path"
            );
            for v in values {
                let direct = base.with_number(key, v);
                let json = base.with_number_by_json(key, v);
                match (&direct, &json) {
                    (Ok(a), Ok(b)) => {
                        assert_eq!(a, b, "{key} = {v}");
                        assert_eq!(
                            serde_json::to_string(a).unwrap(),
                            serde_json::to_string(b).unwrap()
                        );
                    }
                    (Err(a), Err(b)) => {
                        assert_eq!(a.to_string(), b.to_string(), "{key} = {v}");
                    }
                    _ => panic!("{key} = {v}: {direct:?} against {json:?}"),
                }
            }
        }
    }
    // (That every slider's key but the noise's is one of them is the page's test, in
    // `present::controls`.)
    // Other keys, and near misses of these, go through the JSON.
    let s = Scenario::default();
    for key in [
        "lqr.q.4",
        "lqr.q.00",
        "lqr.q",
        "lqr.limits",
        "vehicle",
        "road.seed",
        "noise.power",
        "actuator.max_force",
    ] {
        assert!(s.with_slot(key, 1.0).is_none(), "{key}");
    }
    assert!(s.with_number("lqr.q.4", 1.0).is_err());
    assert!(s.with_number("lqr.q.00", 1.0).is_err());
    assert_eq!(s.with_number("road.seed", 7.0).unwrap().road.seed, 7);
}

/// Every dotted path of a JSON value, inner ones included.
fn dotted_paths(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    let mut visit = |key: String, child: &serde_json::Value| {
        let path = match prefix {
            "" => key,
            _ => format!("{prefix}.{key}"),
        };
        out.push(path.clone());
        dotted_paths(child, &path, out);
    };
    match v {
        serde_json::Value::Object(m) => m.iter().for_each(|(k, c)| visit(k.clone(), c)),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, c)| visit(i.to_string(), c)),
        _ => {}
    }
}

/// `config_slot` finds what the JSON pointer of a dotted path finds, for every key of a config (and
/// the sections holding them), and nothing for malformed paths: an index with a sign, a leading 0, or
/// beyond the array or `usize`; empty keys; a key past a leaf; and the pointer's separator and
/// escapes.
#[test]
fn a_config_slot_is_what_the_json_pointer_of_its_path_finds() {
    let s = Scenario {
        noise: Some(Noise::default()),
        ..Scenario::default()
    };
    let config = serde_json::to_value(&s).expect("a config's JSON");
    let mut paths = Vec::new();
    dotted_paths(&config, "", &mut paths);
    assert!(paths.len() > 60, "{} paths", paths.len());
    assert!(paths.iter().any(|p| p == "lqr.q.0"));
    let hostile = [
        "",
        ".",
        "vehicle.",
        ".vehicle",
        "vehicle..sprung_mass",
        "lqr.q.+1",
        "lqr.q.01",
        "lqr.q.-1",
        "lqr.q. 1",
        "lqr.q.1 ",
        "lqr.q.99",
        "lqr.q.18446744073709551616",
        "vehicle.sprung_mass.x",
        "nope",
        "VEHICLE.sprung_mass",
        "lqr.q.0.0",
    ];
    // A `/` separates keys, as in the pointer the path used to be made; escapes match no key.
    let slashes = [
        ("vehicle/sprung_mass", true),
        ("lqr/q.0", true),
        ("/vehicle", false),
        ("~1vehicle", false),
        ("lqr.q~0", false),
        ("vehicle~1sprung_mass", false),
    ];
    let keys = paths.iter().map(|p| (p.as_str(), true));
    let cases = keys.chain(hostile.map(|p| (p, false))).chain(slashes);
    for (path, found) in cases {
        let mut a = config.clone();
        let mut b = config.clone();
        let pointer = format!("/{}", path.replace('.', "/"));
        let (got, want) = (config_slot(&mut a, path), b.pointer_mut(&pointer));
        assert_eq!(got.as_deref(), want.as_deref(), "{path:?}");
        assert_eq!(got.is_some(), found, "{path:?}");
    }
}
