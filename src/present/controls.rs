//! The page's control panel (pure, tested natively): one table of control specs, the markup built
//! from it, and the mapping between the controls' values and the
//! [`Scenario`](crate::core::scenario::Scenario) (by config key path, through serde, so the names
//! on the page are exactly the keys of `sprung --config`; see `values`).
//!
//! Every control is an `<input>` or `<select>` whose `name` is its config key path. A slider and its
//! number box share the name; the slider carries `data-role="slider"` and, for log sliders,
//! `data-scale="log"` (its value is log₁₀ of the config value; its lowest position means 0 where 0 is
//! allowed). The number box (`data-role="number"`) always holds the config value itself.

use crate::core::scenario::Weighting;
use crate::present::format::html_escape;

/// How a control maps to its config value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A linear slider from `min` to `max` in steps of `step`.
    Linear { min: f64, max: f64, step: f64 },
    /// A log₁₀ slider from 10^lo to 10^hi; `zero` adds a lowest position meaning 0.
    Log { lo: f64, hi: f64, zero: bool },
    /// A checkbox.
    Check,
    /// A select with (value, label) options.
    Select(&'static [(&'static str, &'static str)]),
    /// A plain integer box.
    Integer,
}

/// One control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    pub path: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub kind: Kind,
}

pub(crate) const fn lin(
    path: &'static str,
    label: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    step: f64,
) -> Spec {
    Spec {
        path,
        label,
        unit,
        kind: Kind::Linear { min, max, step },
    }
}

pub(crate) const fn log(
    path: &'static str,
    label: &'static str,
    unit: &'static str,
    lo: f64,
    hi: f64,
    zero: bool,
) -> Spec {
    Spec {
        path,
        label,
        unit,
        kind: Kind::Log { lo, hi, zero },
    }
}

pub(crate) const fn check(path: &'static str, label: &'static str) -> Spec {
    Spec {
        path,
        label,
        unit: "",
        kind: Kind::Check,
    }
}

/// The LQR weightings offered by the page.
pub const WEIGHTINGS: &[(&str, &str)] = &[
    ("state", "state weights q, r (the paper's)"),
    ("output", "output limits (Bryson's rule)"),
];

/// The road kinds offered by the page.
pub const ROAD_KINDS: &[(&str, &str)] = &[
    ("bump", "1 − cos bump"),
    ("step", "step"),
    ("iso8608", "ISO 8608 random road"),
];

/// The ISO 8608 road classes offered by the page (`road.class`).
pub const ROAD_CLASSES: &[(&str, &str)] = &[
    ("A", "A (very good)"),
    ("B", "B (good)"),
    ("C", "C (average)"),
    ("D", "D (poor)"),
    ("E", "E (very poor)"),
    ("F", "F"),
    ("G", "G"),
    ("H", "H"),
];

/// The groups of controls, in page order.
pub static GROUPS: &[(&str, &[Spec])] = &[
    (
        "Vehicle",
        &[
            lin(
                "vehicle.sprung_mass",
                "sprung mass ms",
                "kg",
                50.0,
                1000.0,
                1.0,
            ),
            lin(
                "sprung_mass_error",
                "plant mass error",
                "×ms",
                -0.5,
                1.0,
                0.01,
            ),
            lin(
                "vehicle.unsprung_mass",
                "unsprung mass mus",
                "kg",
                5.0,
                200.0,
                1.0,
            ),
            log(
                "vehicle.suspension_stiffness",
                "spring ks",
                "N/m",
                3.0,
                6.0,
                true,
            ),
            lin(
                "vehicle.suspension_damping",
                "damper bs",
                "N·s/m",
                0.0,
                10000.0,
                1.0,
            ),
            log("vehicle.tyre_stiffness", "tyre kus", "N/m", 4.0, 6.5, false),
            lin(
                "vehicle.tyre_damping",
                "tyre damping bus",
                "N·s/m",
                0.0,
                5000.0,
                1.0,
            ),
        ],
    ),
    (
        "LQR weights",
        &[
            Spec {
                path: "lqr.weighting",
                label: "weighting",
                unit: "",
                kind: Kind::Select(WEIGHTINGS),
            },
            log("lqr.q.0", "q1 (travel)", "", -2.0, 12.0, true),
            log("lqr.q.1", "q2 (body velocity)", "", -2.0, 12.0, true),
            log("lqr.q.2", "q3 (tyre deflection)", "", -2.0, 12.0, true),
            log("lqr.q.3", "q4 (wheel velocity)", "", -2.0, 12.0, true),
            log("lqr.r", "r (force)", "", -6.0, 6.0, false),
            log(
                "lqr.limits.body_accel",
                "max body accel.",
                "m/s²",
                -2.0,
                2.0,
                false,
            ),
            log("lqr.limits.travel", "max travel", "m", -3.0, 0.0, false),
            log(
                "lqr.limits.tyre_defl",
                "max tyre defl.",
                "m",
                -4.0,
                -1.0,
                false,
            ),
            log("lqr.limits.force", "max force", "N", 1.0, 5.0, false),
        ],
    ),
    (
        "PID on body displacement",
        &[
            check("pid.body.enabled", "loop on"),
            log("pid.body.kp", "Kp", "N/m", -2.0, 9.0, true),
            log("pid.body.ki", "Ki", "N/(m·s)", -2.0, 9.0, true),
            log("pid.body.kd", "Kd", "N·s/m", -2.0, 9.0, true),
            log("pid.body.n", "N (filter)", "rad/s", 0.0, 5.0, true),
        ],
    ),
    (
        "PID on suspension travel",
        &[
            check("pid.travel.enabled", "loop on"),
            log("pid.travel.kp", "Kp", "N/m", -2.0, 9.0, true),
            log("pid.travel.ki", "Ki", "N/(m·s)", -2.0, 9.0, true),
            log("pid.travel.kd", "Kd", "N·s/m", -2.0, 9.0, true),
            log("pid.travel.n", "N (filter)", "rad/s", 0.0, 5.0, true),
        ],
    ),
    (
        "Road",
        &[
            Spec {
                path: "road.kind",
                label: "kind",
                unit: "",
                kind: Kind::Select(ROAD_KINDS),
            },
            Spec {
                path: "road.class",
                label: "ISO 8608 class",
                unit: "",
                kind: Kind::Select(ROAD_CLASSES),
            },
            Spec {
                path: "road.seed",
                label: "road seed",
                unit: "",
                kind: Kind::Integer,
            },
            lin("road.height", "height", "m", -0.2, 0.2, 0.001),
            lin("road.length", "bump length", "m", 0.5, 20.0, 0.1),
            lin("road.speed_kmh", "speed", "km/h", 5.0, 150.0, 1.0),
            lin("road.start", "start", "s", 0.0, 5.0, 0.01),
            check("noise", "white noise"),
            log("noise.power", "noise power", "m²·s", -9.0, -3.0, false),
            lin("noise.sample_time", "noise hold", "s", 0.001, 1.0, 0.001),
            Spec {
                path: "noise.seed",
                label: "noise seed",
                unit: "",
                kind: Kind::Integer,
            },
        ],
    ),
    ("Hardware", crate::present::hardware_controls::SPECS),
    (
        "Simulation",
        &[
            lin("duration", "duration", "s", 0.5, 60.0, 0.5),
            log("dt", "time step", "s", -4.0, -2.0, false),
            lin(
                "settling_band",
                "settling band",
                "×scale",
                0.005,
                0.2,
                0.005,
            ),
        ],
    ),
];

/// The number keys whose config value may be `null`, shown on the page (and written in links) as 0:
/// `actuator.max_force` (null: unlimited; 0 itself is no valid limit).
pub const NULL_AT_ZERO: &[&str] = &["actuator.max_force"];

pub mod reads;
mod values;
pub use values::{apply, get};

/// All specs, flattened.
pub fn all_specs() -> impl Iterator<Item = &'static Spec> {
    // `black_box`: without it the compiler unrolls every search of the table into one comparison per
    // control (10 KB of wasm for `spec` alone).
    std::hint::black_box(GROUPS)
        .iter()
        .flat_map(|(_, specs)| specs.iter())
}

/// The range a slider covers, as (from, to, log-spaced): 10^lo … 10^hi for a log slider (its
/// "0" stop left out), min … max for a linear one; `None` for other controls. The trade-off map and
/// the pole loci sweep a parameter over this range.
pub fn slider_range(path: &str) -> Option<(f64, f64, bool)> {
    match spec(path)?.kind {
        Kind::Log { lo, hi, .. } => {
            Some((crate::numeric::pow10(lo), crate::numeric::pow10(hi), true))
        }
        Kind::Linear { min, max, .. } => Some((min, max, false)),
        _ => None,
    }
}

/// Whether control `path` matters under LQR weighting `w`: the q and r weights only for state
/// weighting, the limits only for output weighting; every other control always. The page hides the
/// others (they stay in the DOM, so that links and exports still carry every key).
pub fn relevant(path: &str, w: Weighting) -> bool {
    let state_only = path.starts_with("lqr.q.") || path == "lqr.r";
    let output_only = path.starts_with("lqr.limits.");
    match w {
        Weighting::State => !output_only,
        Weighting::Output => !state_only,
    }
}

/// The weighting of a `lqr.weighting` select value (`state`, `output`).
pub fn weighting_of(key: &str) -> Option<Weighting> {
    [Weighting::State, Weighting::Output]
        .into_iter()
        .find(|w| w.key() == key)
}

/// The log sliders of the LQR group that weighting `w` uses, in page order: the weights the
/// trade-off map can sweep.
pub fn lqr_log_keys(w: Weighting) -> Vec<&'static str> {
    all_specs()
        .filter(|s| s.path.starts_with("lqr.") && matches!(s.kind, Kind::Log { .. }))
        .map(|s| s.path)
        .filter(|p| relevant(p, w))
        .collect()
}

/// The spec of a path.
pub fn spec(path: &str) -> Option<&'static Spec> {
    all_specs().find(|s| s.path == path)
}

fn id_of(path: &str) -> String {
    format!("ctl-{}", path.replace('.', "-"))
}

/// The markup of the control panel. It contains only our own static strings (no user input).
pub fn markup() -> String {
    let mut h = String::new();
    for (title, specs) in GROUPS {
        h.push_str(&format!(
            "<fieldset class=\"group\"><legend>{}</legend>",
            html_escape(title)
        ));
        for s in specs.iter() {
            let id = id_of(s.path);
            let unit = if s.unit.is_empty() {
                String::new()
            } else {
                format!("<span class=\"unit\">{}</span>", html_escape(s.unit))
            };
            h.push_str(&format!(
                "<div class=\"ctl\" data-path=\"{p}\"><label for=\"{id}\">{l}</label>",
                p = s.path,
                l = html_escape(s.label)
            ));
            match s.kind {
                Kind::Linear { min, max, step } => h.push_str(&format!(
                    "<input type=\"range\" name=\"{p}\" data-role=\"slider\" min=\"{min}\" max=\"{max}\" step=\"{step}\" aria-label=\"{l} slider\">\
                     <input type=\"number\" id=\"{id}\" name=\"{p}\" data-role=\"number\" step=\"any\">{unit}",
                    p = s.path,
                    l = html_escape(s.label)
                )),
                Kind::Log { lo, hi, zero } => {
                    let min = if zero { lo - 0.5 } else { lo };
                    h.push_str(&format!(
                        "<input type=\"range\" name=\"{p}\" data-role=\"slider\" data-scale=\"log\" min=\"{min}\" max=\"{hi}\" step=\"0.01\" aria-label=\"{l} slider (log scale)\">\
                         <input type=\"number\" id=\"{id}\" name=\"{p}\" data-role=\"number\" step=\"any\">{unit}",
                        p = s.path,
                        l = html_escape(s.label)
                    ))
                }
                Kind::Check => h.push_str(&format!(
                    "<input type=\"checkbox\" id=\"{id}\" name=\"{p}\" data-role=\"check\">",
                    p = s.path
                )),
                Kind::Select(options) => {
                    h.push_str(&format!("<select id=\"{id}\" name=\"{p}\" data-role=\"select\">", p = s.path));
                    for (v, l) in options {
                        h.push_str(&format!("<option value=\"{}\">{}</option>", html_escape(v), html_escape(l)));
                    }
                    h.push_str("</select>");
                }
                Kind::Integer => h.push_str(&format!(
                    "<input type=\"number\" id=\"{id}\" name=\"{p}\" data-role=\"number\" step=\"1\" min=\"0\">",
                    p = s.path
                )),
            }
            h.push_str(&format!(
                "<span class=\"field-error\" data-error-for=\"{p}\" role=\"alert\"></span></div>",
                p = s.path
            ));
        }
        h.push_str("</fieldset>");
    }
    h
}

/// A control value as the page holds it.
#[derive(Debug, Clone, PartialEq)]
pub enum Raw {
    Number(f64),
    Bool(bool),
    Text(String),
}

/// The slider position for a config value.
pub fn slider_position(kind: &Kind, value: f64) -> f64 {
    match *kind {
        Kind::Log { lo, hi, zero } => {
            if value <= 0.0 {
                if zero {
                    lo - 0.5
                } else {
                    lo
                }
            } else {
                value.log10().clamp(lo, hi)
            }
        }
        Kind::Linear { min, max, .. } => value.clamp(min, max),
        _ => value,
    }
}

/// The config value for a slider position.
pub fn slider_value(kind: &Kind, position: f64) -> f64 {
    match *kind {
        Kind::Log { lo, zero, .. } => {
            if zero && position < lo {
                0.0
            } else {
                crate::numeric::pow10(position)
            }
        }
        _ => position,
    }
}

/// One Shift+arrow step of a slider: a twentieth of its range in whole steps (at least one), clamped
/// to the range; `sign` is +1 or −1.
pub fn coarse_step(value: f64, min: f64, max: f64, step: f64, sign: f64) -> f64 {
    let coarse = ((max - min) / 20.0 / step).round().max(1.0) * step;
    (value + sign * coarse).clamp(min, max)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_coarse_step_is_a_twentieth_of_the_range_in_whole_steps() {
        // A log slider over 14.5 decades in steps of 0.01: 14.5 / 20 = 0.725 decades, rounded to 73
        // whole steps of 0.01.
        let v = super::coarse_step(10.0, -2.5, 12.0, 0.01, 1.0);
        assert!((v - 10.73).abs() < 1e-9, "{v}");
        assert_eq!(super::coarse_step(11.9, -2.5, 12.0, 0.01, 1.0), 12.0);
        assert_eq!(super::coarse_step(0.0, 0.0, 1.0, 0.5, -1.0), 0.0);
        assert_eq!(super::coarse_step(0.0, 0.0, 1.0, 0.5, 1.0), 0.5);
    }

    use super::*;
    use crate::core::scenario::Scenario;

    #[test]
    fn the_iso_8608_road_is_offered_with_its_class_and_seed() {
        let s = Scenario::default();
        let out = apply(
            &s,
            &[
                ("road.kind".into(), Raw::Text("iso8608".into())),
                ("road.class".into(), Raw::Text("E".into())),
                ("road.seed".into(), Raw::Number(9.0)),
            ],
        )
        .unwrap();
        assert_eq!(out.road.kind, crate::core::scenario::RoadKind::Iso8608);
        assert_eq!(out.road.class, crate::core::scenario::RoadClass::E);
        assert_eq!(out.road.seed, 9);
        assert_eq!(get(&out, "road.class"), Some(Raw::Text("E".into())));
        // Every class is an option, by its key.
        for c in crate::core::scenario::RoadClass::ALL {
            assert!(ROAD_CLASSES.iter().any(|(k, _)| *k == c.key()));
        }
        let m = markup();
        assert!(m.contains("name=\"road.class\""));
        assert!(m.contains("<option value=\"iso8608\">"));
        assert!(m.contains("name=\"road.seed\""));
    }

    #[test]
    fn log_slider_round_trips_and_has_a_zero_stop() {
        let k = Kind::Log {
            lo: -2.0,
            hi: 9.0,
            zero: true,
        };
        for v in [0.01, 1.0, 3.2e5, 1e9] {
            let back = slider_value(&k, slider_position(&k, v));
            assert!((back - v).abs() <= 1e-12 * v);
        }
        assert_eq!(slider_value(&k, slider_position(&k, 0.0)), 0.0);
    }

    #[test]
    fn the_weighting_shows_its_own_weights() {
        for p in ["lqr.q.0", "lqr.q.3", "lqr.r"] {
            assert!(
                relevant(p, Weighting::State) && !relevant(p, Weighting::Output),
                "{p}"
            );
        }
        for p in ["lqr.limits.body_accel", "lqr.limits.force"] {
            assert!(
                !relevant(p, Weighting::State) && relevant(p, Weighting::Output),
                "{p}"
            );
        }
        for spec in all_specs().filter(|s| !s.path.starts_with("lqr.")) {
            assert!(
                relevant(spec.path, Weighting::State) && relevant(spec.path, Weighting::Output)
            );
        }
        assert!(relevant("lqr.weighting", Weighting::Output));
        for (k, _) in WEIGHTINGS {
            assert_eq!(weighting_of(k).map(|w| w.key()), Some(*k));
        }
        assert_eq!(weighting_of("Output"), None);
        assert_eq!(
            lqr_log_keys(Weighting::State),
            ["lqr.q.0", "lqr.q.1", "lqr.q.2", "lqr.q.3", "lqr.r"]
        );
        assert_eq!(
            lqr_log_keys(Weighting::Output),
            [
                "lqr.limits.body_accel",
                "lqr.limits.travel",
                "lqr.limits.tyre_defl",
                "lqr.limits.force"
            ]
        );
        for w in [Weighting::State, Weighting::Output] {
            for k in lqr_log_keys(w) {
                assert!(slider_range(k).is_some_and(|(lo, hi, log)| log && 0.0 < lo && lo < hi));
            }
        }
    }
}
