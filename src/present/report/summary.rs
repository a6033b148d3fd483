//! One suspension over the whole window: stability, extremes, comfort and road holding.

use super::*;

/// Relative tolerance (to the largest pole modulus, at least 1) under which a pole counts as on the
/// imaginary axis; the same rule as [`crate::core::poles`].
const AXIS_TOL: f64 = 1e-9;

pub(super) fn upper_pole(re: f64, im: f64) -> [f64; 2] {
    [re, im.abs()]
}

pub(super) fn dedup_pairs(mut v: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    crate::numeric::sort_by(&mut v, |a, b| {
        a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]))
    });
    v.dedup_by(|a, b| {
        let scale = crate::numeric::hypot(a[0], a[1])
            .max(crate::numeric::hypot(b[0], b[1]))
            .max(1.0);
        crate::numeric::hypot(a[0] - b[0], a[1] - b[1]) <= 1e-9 * scale
    });
    v
}

pub(super) fn fmt_pole(p: [f64; 2]) -> String {
    if p[1] == 0.0 {
        sig(p[0], 3)
    } else {
        let re = if p[0] >= 0.0 {
            format!("+{}", sig(p[0], 2))
        } else {
            sig(p[0], 3)
        };
        format!("{re} ± {}j", sig(p[1], 4))
    }
}

/// Poles on the imaginary axis, written as 0 or ±ωj.
pub(super) fn list_axis(v: &[[f64; 2]]) -> String {
    v.iter()
        .map(|p| {
            if p[1] == 0.0 {
                "0".to_string()
            } else {
                format!("±{}j", sig(p[1], 4))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub(super) fn summarise(s: Suspension, a: &Analysis) -> SuspensionSummary {
    let r = a.get(s);
    let pz: &PoleZero = &r.pole_zero;
    let scale = pz
        .poles
        .iter()
        .map(|p| crate::numeric::hypot(p.re, p.im))
        .fold(1.0, f64::max);
    let tol = AXIS_TOL * scale;
    let unstable = dedup_pairs(
        pz.poles
            .iter()
            .filter(|p| p.re > tol)
            .map(|p| upper_pole(p.re, p.im))
            .collect(),
    );
    let axis = dedup_pairs(
        pz.poles
            .iter()
            .filter(|p| p.re.abs() <= tol)
            .map(|p| upper_pole(p.re, p.im))
            .collect(),
    );
    let least = pz.least_damped;
    let list = |v: &[[f64; 2]]| {
        v.iter()
            .map(|p| fmt_pole(*p))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let stability_text = match pz.stability {
        Stability::Unstable if axis.is_empty() => format!("unstable: {}", list(&unstable)),
        Stability::Unstable => format!(
            "unstable: {}; on the axis: {}",
            list(&unstable),
            list_axis(&axis)
        ),
        Stability::Marginal => format!("marginal: {} on the axis", list_axis(&axis)),
        Stability::Stable => match least {
            Some(p) => format!(
                "stable, ζ = {:.3} ({} rad/s)",
                p.damping_ratio,
                sig(p.natural_frequency, 3)
            ),
            None => "stable".into(),
        },
    };
    SuspensionSummary {
        suspension: s,
        rms_body_accel: r.extremes.rms_body_accel,
        max_travel: r.extremes.max_travel,
        max_tyre_defl: r.extremes.max_tyre_defl,
        max_force: r.extremes.max_force,
        stability: pz.stability,
        least_damping_ratio: least.map(|p| p.damping_ratio),
        least_damped_pole: least.map(|p| upper_pole(p.re, p.im)),
        unstable_poles: unstable,
        axis_poles: axis,
        stability_text,
        comfort: r.comfort,
        hardware: r.hardware.clone(),
    }
}
