//! The text alternative of each chart: a short summary generated from the current analysis (for
//! example "peak travel: Passive 0.0660 m at 1.262 s; PID …"), which the page puts in the element
//! that the canvas's `aria-describedby` names (`<canvas id>-summary`).

use crate::core::analysis::Analysis;
use crate::core::freq;
use crate::core::poles::Stability;
use crate::core::{Output, Suspension};
use crate::present::chart_ids::CanvasId;
use crate::present::format::sig;
use crate::present::view_model::invariant_point;

/// The id of the summary element of canvas `c`.
pub fn summary_id(c: CanvasId) -> String {
    format!("{}-summary", c.id())
}

fn stability_word(s: Stability) -> &'static str {
    match s {
        Stability::Stable => "stable",
        Stability::Marginal => "marginally stable",
        Stability::Unstable => "unstable",
    }
}

/// The summary of chart `c` for analysis `a` (empty for a cursor overlay).
pub fn summary(c: CanvasId, a: &Analysis) -> String {
    if let Some(o) = c.output() {
        let parts: Vec<String> = Suspension::ALL
            .iter()
            .map(|&s| {
                let m = a.metric(s, o);
                let at = m
                    .peak_time
                    .map_or(String::new(), |t| format!(" at {} s", sig(t, 4)));
                let tag = if a.is_stable(s) { "" } else { " (unstable)" };
                format!("{}{tag} {} {}{at}", s.label(), sig(m.peak, 3), o.unit())
            })
            .collect();
        // Lower case by hand: str::to_lowercase would bring Unicode's case tables into the wasm.
        let what = match o {
            Output::Travel => "suspension travel",
            Output::BodyAccel => "body acceleration",
            _ => "body displacement",
        };
        return format!("peak {what}: {}.", parts.join("; "));
    }
    match c {
        CanvasId::Poles => {
            let parts: Vec<String> = Suspension::ALL
                .iter()
                .map(|&s| {
                    let pz = &a.get(s).pole_zero;
                    let top = pz.poles.iter().max_by(|p, q| p.re.total_cmp(&q.re)).map_or(
                        String::new(),
                        |p| {
                            format!(
                                ", largest real part {} 1/s at {} Hz",
                                sig(p.re, 3),
                                sig(p.im.abs() / (2.0 * std::f64::consts::PI), 3)
                            )
                        },
                    );
                    format!(
                        "{} {} ({} poles{top})",
                        s.label(),
                        stability_word(pz.stability),
                        pz.poles.len()
                    )
                })
                .collect();
            format!("poles: {}.", parts.join("; "))
        }
        CanvasId::Freq => {
            let ip = invariant_point(a);
            let modes = freq::passive_modes(&a.scenario.plant_vehicle()).ok();
            let mode = |m: Option<freq::Mode>| {
                m.map_or("none".to_string(), |m| {
                    format!("{} Hz", sig(m.natural_hz, 3))
                })
            };
            let (body, hop) = modes.map_or(("none".into(), "none".into()), |m| {
                (mode(m.body), mode(m.wheel_hop))
            });
            let damped = if a.scenario.vehicle.tyre_damping != 0.0 {
                " (approximate: the tyre is damped)"
            } else {
                ""
            };
            format!(
                "road to body acceleration gain, 0.1 to 50 Hz: passive body mode {body}, wheel hop {hop}; invariant point{damped} at {} Hz, gain {} (m/s²)/m.",
                sig(ip.f_hz, 3),
                sig(ip.predicted, 3)
            )
        }
        CanvasId::Robust => {
            let parts: Vec<String> = Suspension::ALL
                .iter()
                .map(|&s| {
                    format!(
                        "{} {}",
                        s.label(),
                        stability_word(a.get(s).pole_zero.stability)
                    )
                })
                .collect();
            format!(
                "stability margin and peak body displacement for a sprung-mass error of −30 % to +50 %, controllers fixed; at the current error ({} %): {}.",
                sig(100.0 * a.scenario.sprung_mass_error, 3),
                parts.join(", ")
            )
        }
        CanvasId::Car => {
            let parts: Vec<String> = Suspension::ALL
                .iter()
                .map(|&s| format!("{} {} m", s.label(), sig(a.get(s).extremes.max_travel, 3)))
                .collect();
            format!(
                "the three quarter cars moving over the road; largest travel: {}.",
                parts.join(", ")
            )
        }
        CanvasId::Tradeoff => {
            let parts: Vec<String> = Suspension::ALL
                .iter()
                .map(|&s| match &a.get(s).random_road {
                    Ok(f) => format!(
                        "{} aw {} m/s², tyre load {}",
                        s.label(),
                        sig(f.aw, 3),
                        sig(f.tyre_load, 3)
                    ),
                    Err(_) => format!("{} unstable", s.label()),
                })
                .collect();
            format!(
                "LQR designs over two weights, aw against dynamic tyre load on an ISO 8608 class {} road; {}.",
                a.scenario.road.class.key(),
                parts.join("; ")
            )
        }
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::{Preset, Scenario};

    #[test]
    fn the_travel_summary_names_each_peak_and_its_time() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        let s = summary(CanvasId::Travel, &a);
        let m = a.metric(Suspension::Lqr, Output::Travel);
        assert!(s.starts_with("peak suspension travel"), "{s}");
        let lqr = Suspension::Lqr.label();
        let want = format!(
            "{lqr} {} m at {} s",
            sig(m.peak, 3),
            sig(m.peak_time.unwrap(), 4)
        );
        assert!(s.contains(&want), "{s}");
        assert!(
            s.contains(&format!("{} (unstable)", Suspension::Pid.label())),
            "{s}"
        );
    }

    #[test]
    fn every_chart_has_a_summary_on_every_preset() {
        for p in Preset::ALL {
            let a = Analysis::run(&p.scenario()).unwrap();
            for c in CanvasId::CHARTS {
                let s = summary(c, &a);
                assert!(s.len() > 20 && !s.contains("NaN"), "{p:?} {c:?}: {s}");
            }
        }
        let a = Analysis::run(&Preset::CtmsBus.scenario()).unwrap();
        assert!(summary(CanvasId::Freq, &a).contains("approximate"));
    }
}
