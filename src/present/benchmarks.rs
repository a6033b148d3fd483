//! The textbook benchmark presets beside their published values, as the paper's figures are shown
//! beside ours: the CTMS bus suspension (its published open-loop poles and its design specification for
//! a 10 cm road step) and MathWorks' active-suspension quarter car (its published parameters and
//! invariant points).
//!
//! Our figures come from the current analysis: the open-loop poles are the eigenvalues of eq. 4 for the
//! plant vehicle, the invariant points are the zeros of the plant's transfer from the actuator force to
//! body acceleration and to suspension travel (Rosenbrock pencil, no formula): a suspension force, any
//! force, cannot act at such a frequency. With tyre damping (the bus) those zeros leave the imaginary
//! axis, so the invariant points are undefined, and the page says so.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::core::analysis::Analysis;
use crate::core::plant::Plant;
use crate::core::scenario::{Preset, Scenario, Vehicle};
use crate::core::{Output, Suspension};
use crate::numeric::eigen::eigenvalues;
use crate::numeric::zeros::siso_zeros;
use crate::present::format::sig;

/// The CTMS tutorial's published open-loop poles (`pole(sys)` of its bus model), [re, im] with im ≥ 0.
pub const CTMS_POLES: [[f64; 2]; 2] = [[-23.9758, 35.1869], [-0.1098, 5.2504]];
/// The CTMS tutorial's specification for a 10 cm step: overshoot below 5 %.
pub const CTMS_MAX_OVERSHOOT: f64 = 0.05;
/// … and a settling time below 5 s.
pub const CTMS_MAX_SETTLING_S: f64 = 5.0;
/// MathWorks' published invariant points, rad/s: body acceleration √(kt/mw) = 56.27 and suspension
/// deflection √(kt/(mb + mw)) = 22.97.
pub const MATHWORKS_INVARIANT_RAD_S: [f64; 2] = [56.27, 22.97];

/// One suspension against the CTMS specification (body displacement after the step).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecCheck {
    pub suspension: &'static str,
    /// (largest zs − h) / h after the step, or `None` when it never rises above h.
    pub overshoot: f64,
    /// Settling time (the figures table's, band `settling_band`) counted from the step, s; `None`: not
    /// settled in the window.
    pub settling_time: Option<f64>,
    pub stable: bool,
    pub meets: bool,
}

/// A benchmark preset's published values and ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchmarkReport {
    pub preset: &'static str,
    pub title: &'static str,
    pub vehicle: Vehicle,
    /// Published open-loop poles (upper half-plane), if the source gives them.
    pub published_poles: Vec<[f64; 2]>,
    /// Ours: the eigenvalues of eq. 4 (upper half-plane and real, sorted by real part).
    pub open_loop_poles: Vec<[f64; 2]>,
    /// Published invariant points (body acceleration, suspension travel), rad/s.
    pub published_invariant_rad_s: Option<[f64; 2]>,
    /// Ours: the imaginary-axis zeros of force → body acceleration and force → travel, rad/s; `None`
    /// where the zeros are off the axis (tyre damping ≠ 0): no invariant point exists.
    pub invariant_rad_s: [Option<f64>; 2],
    /// The CTMS specification, per suspension (the bus only).
    pub spec: Vec<SpecCheck>,
}

/// The benchmark whose vehicle `s` uses, if any.
pub fn benchmark_of(s: &Scenario) -> Option<Preset> {
    Preset::BENCHMARKS
        .into_iter()
        .find(|p| p.scenario().vehicle == s.vehicle)
}

/// Upper half-plane poles of eq. 4 for `v`, sorted by real part.
pub fn open_loop_poles(v: &Vehicle) -> Vec<[f64; 2]> {
    let plant = Plant::new(v);
    let a = DMatrix::from_fn(4, 4, |i, j| plant.a[(i, j)]);
    let mut out: Vec<[f64; 2]> = eigenvalues(&a)
        .unwrap_or_default()
        .into_iter()
        .filter(|p| p.im >= 0.0)
        .map(|p| [p.re, p.im])
        .collect();
    crate::numeric::sort_by(&mut out, |a, b| a[0].total_cmp(&b[0]));
    out
}

/// The invariant point of force → `o` (body acceleration or travel), rad/s: the frequency of the
/// plant's zero pair on the imaginary axis, or `None` when no zero lies on it (within 1e-9 relative).
pub fn invariant_rad_s(v: &Vehicle, o: Output) -> Option<f64> {
    let plant = Plant::new(v);
    let a = DMatrix::from_fn(4, 4, |i, j| plant.a[(i, j)]);
    let b = DVector::from_column_slice(plant.b_force.as_slice());
    let (c, d) = match o {
        Output::BodyAccel => (
            DVector::from_fn(4, |j, _| plant.a[(1, j)]),
            plant.b_force[1],
        ),
        Output::Travel => (DVector::from_column_slice(&[1.0, 0.0, 0.0, 0.0]), 0.0),
        _ => return None,
    };
    let zeros = siso_zeros(&a, &b, &c, d, d.abs()).ok()??;
    zeros
        .into_iter()
        .filter(|z| z.im > 0.0 && z.re.abs() <= 1e-9 * z.norm())
        .map(|z| z.im)
        .next()
}

/// Each suspension of `a` against the CTMS specification, on a step road of height h.
pub fn ctms_spec(a: &Analysis) -> Vec<SpecCheck> {
    let h = a.scenario.road.height;
    let t0 = a.scenario.road.start;
    let i0 = crate::core::metrics::index_before(&a.t, t0);
    Suspension::ALL
        .iter()
        .map(|&s| {
            let zs = a.get(s).trace.get(Output::BodyDisp);
            let top = zs
                .iter()
                .skip(i0)
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max);
            let overshoot = if h != 0.0 { (top - h) / h } else { f64::NAN };
            let settling_time = a.metric(s, Output::BodyDisp).settling_time.map(|t| t - t0);
            let stable = a.is_stable(s);
            let meets = stable
                && overshoot.is_finite()
                && overshoot < CTMS_MAX_OVERSHOOT
                && settling_time.is_some_and(|t| t < CTMS_MAX_SETTLING_S);
            SpecCheck {
                suspension: s.key(),
                overshoot,
                settling_time,
                stable,
                meets,
            }
        })
        .collect()
}

/// The report of benchmark `p` on analysis `a` (`a` should be of a scenario with `p`'s vehicle).
pub fn report(p: Preset, a: &Analysis) -> BenchmarkReport {
    let v = a.scenario.plant_vehicle();
    let published_poles = match p {
        Preset::CtmsBus => CTMS_POLES.to_vec(),
        _ => Vec::new(),
    };
    let published_invariant_rad_s = match p {
        Preset::MathworksQuarterCar => Some(MATHWORKS_INVARIANT_RAD_S),
        _ => None,
    };
    let step = a.scenario.road.kind == crate::core::scenario::RoadKind::Step;
    BenchmarkReport {
        preset: p.key(),
        title: p.title(),
        vehicle: v,
        published_poles,
        open_loop_poles: open_loop_poles(&v),
        published_invariant_rad_s,
        invariant_rad_s: [
            invariant_rad_s(&v, Output::BodyAccel),
            invariant_rad_s(&v, Output::Travel),
        ],
        spec: if p == Preset::CtmsBus && step {
            ctms_spec(a)
        } else {
            Vec::new()
        },
    }
}

fn pole_text(p: &[f64; 2]) -> String {
    if p[1] == 0.0 {
        sig(p[0], 6)
    } else {
        format!("{} ± {}j", sig(p[0], 6), sig(p[1], 6))
    }
}

/// The page's benchmark panel (`#benchmark`): empty unless the scenario's vehicle is a benchmark's.
pub fn panel(a: &Analysis) -> String {
    let Some(p) = benchmark_of(&a.scenario) else {
        return String::new();
    };
    let r = report(p, a);
    let mut rows = String::new();
    let ours = r
        .open_loop_poles
        .iter()
        .map(pole_text)
        .collect::<Vec<_>>()
        .join(", ");
    let published = if r.published_poles.is_empty() {
        "not published".to_string()
    } else {
        r.published_poles
            .iter()
            .map(pole_text)
            .collect::<Vec<_>>()
            .join(", ")
    };
    rows.push_str(&format!(
        "<tr><th scope=\"row\">open-loop poles (1/s)</th><td data-figure=\"open_loop_poles\">{ours}</td><td class=\"published\">{published}</td></tr>"
    ));
    for (i, (name, o)) in [
        ("body acceleration", Output::BodyAccel),
        ("suspension travel", Output::Travel),
    ]
    .into_iter()
    .enumerate()
    {
        let ours = match r.invariant_rad_s[i] {
            Some(w) => format!(
                "<span data-value=\"{w}\">{} rad/s ({} Hz)</span>",
                sig(w, 4),
                sig(w / (2.0 * std::f64::consts::PI), 4)
            ),
            None => "undefined: with tyre damping ≠ 0 the force's zeros leave the imaginary axis, so no frequency is invariant".to_string(),
        };
        let published = match r.published_invariant_rad_s {
            Some(w) => format!("{} rad/s", sig(w[i], 4)),
            None => "not published".into(),
        };
        rows.push_str(&format!(
            "<tr><th scope=\"row\">invariant point, {name}</th><td data-figure=\"invariant_{}\">{ours}</td><td class=\"published\">{published}</td></tr>",
            o.key()
        ));
    }
    let mut spec = String::new();
    if !r.spec.is_empty() {
        spec.push_str("<p class=\"bench-spec\">CTMS design specification for the 10 cm step (body displacement): overshoot &lt; 5 % and settling time &lt; 5 s.</p><ul class=\"bench-spec\">");
        for c in &r.spec {
            let label = Suspension::ALL
                .iter()
                .find(|s| s.key() == c.suspension)
                .map_or("", |s| s.label());
            let settle = c
                .settling_time
                .map_or("not settled in the window".to_string(), |t| {
                    format!("settles in {} s", sig(t, 3))
                });
            let verdict = if !c.stable {
                "unstable: does not meet it"
            } else if c.meets {
                "meets it"
            } else {
                "does not meet it"
            };
            spec.push_str(&format!(
                "<li data-suspension=\"{}\" data-meets=\"{}\">{label}: overshoot {} %, {settle} — {verdict}</li>",
                c.suspension,
                c.meets,
                sig(100.0 * c.overshoot, 3)
            ));
        }
        spec.push_str("</ul>");
    }
    let damping_note = if r.vehicle.tyre_damping != 0.0 {
        "<p class=\"bench-note\">Tyre damping is not zero: the random-road tyre load counts the tyre spring force only (white road velocity through a damper has no finite RMS), and the invariant point ◆ of the frequency view is only approximate.</p>"
    } else {
        ""
    };
    format!(
        "<h2>Benchmark: {title}</h2><table class=\"bench\"><thead><tr><th scope=\"col\">figure</th><th scope=\"col\">ours</th><th scope=\"col\">published</th></tr></thead><tbody>{rows}</tbody></table>{spec}{damping_note}",
        title = r.title
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ctms_bus_has_the_published_open_loop_poles() {
        let v = Preset::CtmsBus.scenario().vehicle;
        let ours = open_loop_poles(&v);
        assert_eq!(ours.len(), 2);
        // Published to 4 decimals.
        for (o, p) in ours.iter().zip(CTMS_POLES) {
            assert!(
                (o[0] - p[0]).abs() < 1e-4 && (o[1] - p[1]).abs() < 1e-4,
                "{o:?} vs {p:?}"
            );
        }
    }

    #[test]
    fn the_mathworks_invariant_points_are_the_published_ones() {
        let v = Preset::MathworksQuarterCar.scenario().vehicle;
        let w_acc = invariant_rad_s(&v, Output::BodyAccel).unwrap();
        let w_tr = invariant_rad_s(&v, Output::Travel).unwrap();
        // Independent: the wheel's own equation and the two masses on the tyre.
        assert!((w_acc - (190_000.0f64 / 60.0).sqrt()).abs() < 1e-9 * w_acc);
        assert!((w_tr - (190_000.0f64 / 360.0).sqrt()).abs() < 1e-9 * w_tr);
        assert!((w_acc - 56.27).abs() < 0.005 && (w_tr - 22.97).abs() < 0.005);
    }

    #[test]
    fn tyre_damping_has_no_invariant_point_and_the_page_says_so() {
        let a = Analysis::run(&Preset::CtmsBus.scenario()).unwrap();
        let r = report(Preset::CtmsBus, &a);
        assert_eq!(r.invariant_rad_s, [None, None]);
        let html = panel(&a);
        assert!(html.contains("undefined: with tyre damping"));
        assert!(html.contains("-23.9758 ± 35.1869j"));
        assert_eq!(r.spec.len(), 3);
    }

    #[test]
    fn the_ctms_spec_is_read_from_the_trace() {
        let a = Analysis::run(&Preset::CtmsBus.scenario()).unwrap();
        let spec = ctms_spec(&a);
        let passive = &spec[0];
        // The passive bus body mode has ζ = 0.1098 / 5.2516 ≈ 0.021: its 2 % envelope decays as
        // e^(−0.1098 t), so it cannot settle within 5 s, and its first overshoot is near
        // e^(−ζπ/√(1−ζ²)) ≈ 94 % of h in the uncoupled approximation (the wheel changes it a little).
        assert!(!passive.meets);
        assert!(passive.overshoot > 0.5, "{passive:?}");
        // Independent check of the overshoot from the samples.
        let zs = a.get(Suspension::Passive).trace.get(Output::BodyDisp);
        let max = zs.iter().cloned().fold(f64::MIN, f64::max);
        assert!((passive.overshoot - (max - 0.1) / 0.1).abs() < 1e-12);
    }

    #[test]
    fn no_panel_for_the_papers_vehicle() {
        let a = Analysis::run(&Scenario::default()).unwrap();
        assert_eq!(panel(&a), "");
    }
}
