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
