//! Figure keys: a name for every live figure of an analysis (`metrics.lqr.travel.peak`,
//! `rms.pid.tyre_load`, `poles.pid.max_real`, …), so that a lesson file can name the figures that
//! answer its question and the page reads them from the current analysis, never from the file.

use crate::core::analysis::Analysis;
use crate::core::freq;
use crate::core::{Output, Suspension};
use crate::numeric::eigen::damping;
use crate::present::format::sig;
use crate::present::view_model::invariant_point;

/// One live figure: its label, its value (or why there is none) and its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub key: String,
    pub label: String,
    pub value: Result<f64, String>,
    pub unit: &'static str,
}

impl Figure {
    /// The value as the page shows it: 4 significant digits and the unit, or the reason.
    pub fn text(&self) -> String {
        match &self.value {
            Ok(v) if self.unit.is_empty() => sig(*v, 4),
            Ok(v) => format!("{} {}", sig(*v, 4), self.unit),
            Err(why) => why.clone(),
        }
    }
}

const METRICS: [(&str, &str); 4] = [
    ("rise_time", "rise time"),
    ("peak", "peak"),
    ("settling_time", "settling time"),
    ("peak_time", "peak time"),
];
const EXTREMES: [(&str, &str, &str); 4] = [
    ("max_force", "peak actuator force |Fa|", "N"),
    ("max_travel", "largest |travel|", "m"),
    ("max_tyre_defl", "largest |tyre deflection|", "m"),
    ("rms_body_accel", "RMS body acceleration", "m/s²"),
];
const COMFORT: [(&str, &str, &str); 3] = [
    ("aw", "ISO 2631 aw on this road", "m/s²"),
    ("dynamic_tyre_load", "dynamic tyre load on this road", ""),
    ("working_space", "working space on this road", "m"),
];
const RMS: [(&str, &str, &str); 5] = [
    ("aw", "random road aw", "m/s²"),
    ("travel", "random road RMS travel", "m"),
    ("tyre_load", "random road RMS tyre load", ""),
    ("force", "random road RMS force", "N"),
    ("lqr_cost", "random road cost J", ""),
];
const HARDWARE: [(&str, &str); 3] = [
    ("at_limit", "time at the force limit"),
    ("beyond_stroke", "time beyond the stroke"),
    ("off_road", "time off the road"),
];
const POLES: [(&str, &str, &str); 3] = [
    ("max_real", "largest real part of the poles", "1/s"),
    ("max_real_hz", "frequency of that pole", "Hz"),
    ("least_damping", "smallest damping ratio", ""),
];

/// Every figure key, in a stable order.
pub fn all_keys() -> Vec<String> {
    let mut keys = Vec::new();
    for s in Suspension::ALL {
        let s = s.key();
        for o in Output::PAPER {
            for (m, _) in METRICS {
                keys.push(format!("metrics.{s}.{}.{m}", o.key()));
            }
        }
        keys.extend(EXTREMES.iter().map(|(k, ..)| format!("extremes.{s}.{k}")));
        keys.extend(COMFORT.iter().map(|(k, ..)| format!("comfort.{s}.{k}")));
        keys.extend(RMS.iter().map(|(k, ..)| format!("rms.{s}.{k}")));
        keys.extend(POLES.iter().map(|(k, ..)| format!("poles.{s}.{k}")));
        keys.push(format!("efficiency.{s}"));
        keys.push(format!("invariant.gain.{s}"));
    }
    keys.extend(
        [
            "bound",
            "invariant.f_hz",
            "invariant.predicted",
            "modes.body_hz",
            "modes.wheel_hop_hz",
            "plant.sprung_mass",
        ]
        .map(String::from),
    );
    keys
}

/// Whether `key` names a figure (one of [`all_keys`], checked by its parts).
pub fn exists(key: &str) -> bool {
    let parts: Vec<&str> = key.split('.').collect();
    let s_ok = |k: &str| suspension(k).is_some();
    match parts.as_slice() {
        ["metrics", s, o, m] => {
            s_ok(s)
                && Output::from_key(o).is_some_and(|o| Output::PAPER.contains(&o))
                && METRICS.iter().any(|(k, _)| k == m)
        }
        ["extremes", s, k] => s_ok(s) && EXTREMES.iter().any(|(e, ..)| e == k),
        ["comfort", s, k] => s_ok(s) && COMFORT.iter().any(|(e, ..)| e == k),
        ["rms", s, k] => s_ok(s) && RMS.iter().any(|(e, ..)| e == k),
        ["poles", s, k] => s_ok(s) && POLES.iter().any(|(e, ..)| e == k),
        ["hardware", s, k] => s_ok(s) && HARDWARE.iter().any(|(e, _)| e == k),
        ["efficiency", s] | ["invariant", "gain", s] => s_ok(s),
        ["bound"]
        | ["invariant", "f_hz" | "predicted"]
        | ["modes", "body_hz" | "wheel_hop_hz"]
        | ["plant", "sprung_mass"] => true,
        _ => false,
    }
}

/// "<suspension>: <label>".
fn named(s: Suspension, label: &str) -> String {
    [s.label(), ": ", label].concat()
}

fn suspension(key: &str) -> Option<Suspension> {
    Suspension::ALL.into_iter().find(|s| s.key() == key)
}

/// The figure `key` of analysis `a`; `None` for an unknown key.
pub fn figure(a: &Analysis, key: &str) -> Option<Figure> {
    let parts: Vec<&str> = key.split('.').collect();
    let made = |label: String, value: Result<f64, String>, unit: &'static str| Figure {
        key: key.to_string(),
        label,
        value,
        unit,
    };
    match parts.as_slice() {
        ["metrics", s, o, m] => {
            let s = suspension(s)?;
            let o = Output::from_key(o).filter(|o| Output::PAPER.contains(o))?;
            let (_, mlabel) = METRICS.iter().find(|(k, _)| k == m)?;
            let st = a.metric(s, o);
            let value = match *m {
                "rise_time" => st.rise_time.ok_or("none"),
                "peak" => Ok(st.peak),
                "settling_time" => st.settling_time.ok_or("not settled in the window"),
                _ => st.peak_time.ok_or("none"),
            }
            .map_err(String::from);
            let unit = if m.ends_with("time") { "s" } else { o.unit() };
            Some(made(
                format!("{}: {} {mlabel}", s.label(), o.label()),
                value,
                unit,
            ))
        }
        ["extremes", s, k] => {
            let s = suspension(s)?;
            let (_, label, unit) = EXTREMES.iter().find(|(e, ..)| e == k)?;
            let e = &a.get(s).extremes;
            let v = match *k {
                "max_force" => e.max_force,
                "max_travel" => e.max_travel,
                "max_tyre_defl" => e.max_tyre_defl,
                _ => e.rms_body_accel,
            };
            Some(made(named(s, label), Ok(v), unit))
        }
        ["comfort", s, k] => {
            let s = suspension(s)?;
            let (_, label, unit) = COMFORT.iter().find(|(e, ..)| e == k)?;
            let c = &a.get(s).comfort;
            let v = match *k {
                "aw" => c.weighted_rms_accel,
                "dynamic_tyre_load" => c.dynamic_tyre_load,
                _ => c.working_space,
            };
            Some(made(named(s, label), Ok(v), unit))
        }
        ["rms", s, k] => {
            let s = suspension(s)?;
            let (_, label, unit) = RMS.iter().find(|(e, ..)| e == k)?;
            let v = a
                .get(s)
                .random_road
                .as_ref()
                .map(|f| match *k {
                    "aw" => f.aw,
                    "travel" => f.travel,
                    "tyre_load" => f.tyre_load,
                    "force" => f.force,
                    _ => f.lqr_cost,
                })
                .map_err(|_| "unstable: no stationary figures".to_string());
            Some(made(named(s, label), v, unit))
        }
        ["poles", s, k] => {
            let s = suspension(s)?;
            let (_, label, unit) = POLES.iter().find(|(e, ..)| e == k)?;
            let poles = &a.get(s).pole_zero.poles;
            let top = poles
                .iter()
                .max_by(|p, q| p.re.total_cmp(&q.re))
                .ok_or_else(|| "no poles".to_string());
            let v = match *k {
                "max_real" => top.map(|p| p.re),
                "max_real_hz" => top.map(|p| p.im.abs() / (2.0 * std::f64::consts::PI)),
                _ => poles
                    .iter()
                    .map(|p| damping(nalgebra::Complex::new(p.re, p.im)).0)
                    .min_by(f64::total_cmp)
                    .ok_or_else(|| "no poles".to_string()),
            };
            Some(made(named(s, label), v, unit))
        }
        ["hardware", s, k] => {
            let s = suspension(s)?;
            let (_, label) = HARDWARE.iter().find(|(e, _)| e == k)?;
            let v = match &a.get(s).hardware {
                Some(h) => Ok(match *k {
                    "at_limit" => h.at_limit,
                    "beyond_stroke" => h.beyond_stroke,
                    _ => h.off_road,
                }),
                None => Err("hardware off (ideal actuator, unlimited stroke)".to_string()),
            };
            Some(made(named(s, label), v, "s"))
        }
        ["efficiency", s] => {
            let s = suspension(s)?;
            let v = match (&a.get(s).random_road, &a.bound) {
                (Ok(f), Ok(b)) if f.lqr_cost > 0.0 => Ok(b / f.lqr_cost),
                (Err(_), _) => Err("unstable: no stationary cost".to_string()),
                _ => Err("no bound for this scenario".to_string()),
            };
            Some(made(
                format!("{}: efficiency j_bound / J", s.label()),
                v,
                "",
            ))
        }
        ["invariant", "gain", s] => {
            let s = suspension(s)?;
            let g = invariant_point(a).gains[s.index()];
            Some(made(
                format!("{}: |zs''/zr| at the invariant frequency", s.label()),
                if g.is_finite() {
                    Ok(g)
                } else {
                    Err("a pole on the axis there".into())
                },
                "(m/s²)/m",
            ))
        }
        ["invariant", "f_hz"] => Some(made(
            "invariant frequency √(kus/mus)/2π".into(),
            Ok(invariant_point(a).f_hz),
            "Hz",
        )),
        ["invariant", "predicted"] => Some(made(
            "kus/ms, the gain every curve has there".into(),
            Ok(invariant_point(a).predicted),
            "(m/s²)/m",
        )),
        ["modes", which] if *which == "body_hz" || *which == "wheel_hop_hz" => {
            let modes = freq::passive_modes(&a.scenario.plant_vehicle()).map_err(|e| e.to_string());
            let m = modes.and_then(|m| {
                if *which == "body_hz" {
                    m.body
                } else {
                    m.wheel_hop
                }
                .map(|m| m.natural_hz)
                .ok_or_else(|| "no such mode (overdamped)".to_string())
            });
            let label = if *which == "body_hz" {
                "passive body mode"
            } else {
                "passive wheel hop"
            };
            Some(made(label.into(), m, "Hz"))
        }
        ["bound"] => Some(made(
            "j_bound, the least cost any controller can reach".into(),
            a.bound.clone().map_err(|e| e.to_string()),
            "",
        )),
        ["plant", "sprung_mass"] => Some(made(
            "the plant's sprung mass".into(),
            Ok(a.scenario.plant_vehicle().sprung_mass),
            "kg",
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::Scenario;

    #[test]
    fn every_key_has_a_figure_and_unknown_keys_have_none() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let keys = all_keys();
        assert_eq!(keys.len(), 3 * (3 * 4 + 4 + 3 + 5 + 3 + 2) + 6);
        for k in &keys {
            assert!(figure(&a, k).is_some() && exists(k), "{k}");
        }
        // exists() agrees with the list on near misses too.
        for k in [
            "metrics.lqr.tyre_defl.peak",
            "invariant.gain",
            "modes.hop_hz",
            "plant",
        ] {
            assert!(!exists(k) && figure(&a, k).is_none(), "{k}");
        }
        for bad in [
            "",
            "metrics",
            "metrics.lqr.force.peak",
            "metrics.lqr.travel.mean",
            "rms.car.aw",
            "poles.pid",
            "bound.x",
        ] {
            assert!(figure(&a, bad).is_none(), "{bad}");
            assert!(!exists(bad));
        }
    }

    #[test]
    fn figures_are_the_analysis_numbers() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let v = |k: &str| figure(&a, k).unwrap().value;
        // The paper's PID: the wheel-hop pair +0.0067 ± 48.2j (the reference README's value).
        let re = v("poles.pid.max_real").unwrap();
        assert!((re - 0.0067).abs() < 0.0005, "{re}");
        let hz = v("poles.pid.max_real_hz").unwrap();
        assert!(
            (hz - 48.2 / (2.0 * std::f64::consts::PI)).abs() < 0.02,
            "{hz}"
        );
        assert!(v("rms.pid.aw").is_err());
        // √(100000/43)/2π, computed here.
        let f = v("invariant.f_hz").unwrap();
        assert!((f - (100_000.0f64 / 43.0).sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        // The peak force is the largest |Fa| of the trace.
        let force = a.get(Suspension::Pid).trace.get(Output::Force);
        let max = force.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert_eq!(v("extremes.pid.max_force").unwrap(), max);
        assert_eq!(figure(&a, "metrics.lqr.travel.peak").unwrap().unit, "m");
        assert_eq!(
            figure(&a, "metrics.lqr.travel.peak_time").unwrap().unit,
            "s"
        );
    }
}
