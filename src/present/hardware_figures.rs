//! The hardware row of the figures (`#hardware`, issue 12): per suspension the time its command spends
//! at the force limit, beyond the stroke and off the road, with the hardware settings as its caption.
//! Empty unless the scenario is in the hardware mode ([`Scenario::hardware_on`]), so that the page with
//! all defaults shows exactly what it did before.

use crate::core::analysis::Analysis;
use crate::core::scenario::{Measurement, Scenario};
use crate::core::Suspension;
use crate::present::format::round_trip;

/// The caption: the settings in use.
pub fn caption(s: &Scenario) -> String {
    let ts = s.controller.sample_time;
    let mut parts = vec![if ts > 0.0 {
        format!("sampled at {:.4} ms", 1000.0 * ts)
    } else if s.sampled() {
        format!("sampled at dt = {:.4} ms", 1000.0 * s.dt)
    } else {
        "continuous".to_string()
    }];
    if s.controller.delay {
        parts.push("one-sample delay".into());
    }
    parts.push(match s.actuator.max_force {
        Some(f) => format!("limit ±{f:.0} N"),
        None => "no force limit".into(),
    });
    if s.actuator.time_constant > 0.0 {
        parts.push(format!(
            "lag τ = {:.2} ms ({:.1} Hz)",
            1000.0 * s.actuator.time_constant,
            1.0 / (2.0 * std::f64::consts::PI * s.actuator.time_constant)
        ));
    }
    if s.lqr.measurement == Measurement::Sensors {
        parts.push("LQR from sensors (Kalman filter)".into());
    }
    parts.push(format!("stroke ±{:.0} mm", 1000.0 * s.max_travel));
    parts.join(" · ")
}

/// The row (see the module docs). Each figure carries `data-suspension`, `data-figure` (`at_limit`,
/// `beyond_stroke`, `off_road`) and `data-value` (seconds, exactly what `sprung metrics` prints);
/// a non-zero one is marked `class="warn"`.
pub fn hardware_row(a: &Analysis) -> String {
    if !a.scenario.hardware_on() {
        return String::new();
    }
    let mut h = format!(
        "<div class=\"hardware-caption\">Hardware: {}</div>",
        crate::present::format::html_escape(&caption(&a.scenario))
    );
    for (i, s) in Suspension::ALL.iter().enumerate() {
        let f = a.get(*s).hardware.clone().unwrap_or_default();
        h.push_str(&format!(
            "<div class=\"hardware s{i}\" data-suspension=\"{}\"><b>{}</b>",
            s.key(),
            s.label()
        ));
        for (key, label, value) in [
            ("at_limit", "at the force limit", f.at_limit),
            ("beyond_stroke", "beyond the stroke", f.beyond_stroke),
            ("off_road", "off the road", f.off_road),
        ] {
            h.push_str(&format!(
                "<span{warn} data-suspension=\"{s}\" data-figure=\"{key}\" data-value=\"{v}\">{label} {value:.3} s</span>",
                warn = if value > 0.0 { " class=\"warn\"" } else { "" },
                s = s.key(),
                v = round_trip(value),
            ));
        }
        h.push_str("</div>");
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::Preset;

    #[test]
    fn the_row_is_empty_without_hardware_and_carries_every_figure_with_it() {
        let plain = Analysis::run(&Scenario::default()).unwrap();
        assert_eq!(hardware_row(&plain), "");
        let a = Analysis::run(&Preset::RealisticHardware.scenario()).unwrap();
        let h = hardware_row(&a);
        for s in Suspension::ALL {
            let f = a.get(s).hardware.clone().unwrap();
            for (key, v) in [
                ("at_limit", f.at_limit),
                ("beyond_stroke", f.beyond_stroke),
                ("off_road", f.off_road),
            ] {
                let cell = format!(
                    "data-suspension=\"{}\" data-figure=\"{key}\" data-value=\"{}\"",
                    s.key(),
                    round_trip(v)
                );
                assert!(h.contains(&cell), "{cell}");
            }
        }
        assert!(
            h.contains("sampled at 1.0000 ms") && h.contains("limit ±2500 N"),
            "{h}"
        );
        assert!(h.contains("10.0 Hz") && h.contains("Kalman"), "{h}");
    }
}
