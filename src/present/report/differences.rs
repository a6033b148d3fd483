//! The "differences from the paper" part: verdict agreement, peak ratios, time differences and
//! stability notes, all computed from the figures.

use std::fmt::Write as _;

use super::summary::fmt_pole;
use super::*;

pub(super) fn agree(
    ours: Option<Suspension>,
    paper: Option<Best>,
    f: fn(&Best) -> Option<Suspension>,
) -> Option<bool> {
    let p = paper.as_ref().and_then(f)?;
    Some(ours == Some(p))
}

pub(super) fn differences(scenarios: &[ScenarioReport], analyses: &[&Analysis]) -> Differences {
    let mut tables = Vec::new();
    let (mut agreeing, mut compared) = (0, 0);
    let mut ratios: Vec<Vec<f64>> = vec![Vec::new(); 3];
    let mut rise_d: Vec<Option<f64>> = vec![None; 3];
    let mut settle_d: Vec<Option<f64>> = vec![None; 3];
    for sc in scenarios {
        for t in &sc.tables {
            let verdicts = [
                agree(t.best.peak, t.paper_best, |b| b.peak),
                agree(t.best.rise_time, t.paper_best, |b| b.rise_time),
                agree(t.best.settling_time, t.paper_best, |b| b.settling_time),
            ];
            for v in verdicts.iter().flatten() {
                compared += 1;
                agreeing += usize::from(*v);
            }
            for r in &t.rows {
                let i = r.suspension.index();
                if let Some(x) = r.peak_ratio {
                    ratios[i].push(x);
                }
                if let Some(d) = r.rise_time_diff {
                    rise_d[i] = Some(rise_d[i].map_or(d.abs(), |m: f64| m.max(d.abs())));
                }
                if let Some(d) = r.settling_time_diff {
                    settle_d[i] = Some(settle_d[i].map_or(d.abs(), |m: f64| m.max(d.abs())));
                }
            }
            tables.push(TableDifference {
                preset: sc.preset,
                output: t.output,
                table: t.table,
                peak_verdict_agrees: verdicts[0],
                rise_verdict_agrees: verdicts[1],
                settling_verdict_agrees: verdicts[2],
                peak_ratios: t.rows.iter().map(|r| r.peak_ratio).collect(),
            });
        }
    }
    let peak_ratio_range = Suspension::ALL
        .iter()
        .map(|&s| {
            let v = &ratios[s.index()];
            let range = (!v.is_empty()).then(|| {
                [
                    v.iter().cloned().fold(f64::INFINITY, f64::min),
                    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                ]
            });
            (s, range)
        })
        .collect();
    let largest_time_differences = Suspension::ALL
        .iter()
        .map(|&s| (s, rise_d[s.index()], settle_d[s.index()]))
        .collect();
    Differences {
        tables,
        verdicts_agreeing: agreeing,
        verdicts_compared: compared,
        peak_ratio_range,
        largest_time_differences,
        notes: stability_notes(scenarios, analyses),
    }
}

/// Notes on closed loops that are not stable, from the analyses themselves (`analyses[i]` is the
/// analysis of `scenarios[i]`).
pub(super) fn stability_notes(scenarios: &[ScenarioReport], analyses: &[&Analysis]) -> Vec<String> {
    let mut notes = Vec::new();
    for s in Suspension::ALL {
        let bad: Vec<usize> = (0..scenarios.len().min(analyses.len()))
            .filter(|&i| scenarios[i].suspensions[s.index()].stability != Stability::Stable)
            .collect();
        let Some(&i) = bad.first() else {
            continue;
        };
        let first = &scenarios[i].suspensions[s.index()];
        let a = analyses[i];
        let which: Vec<&str> = bad.iter().map(|&k| scenarios[k].key).collect();
        let paper_gains = a.scenario.pid == Scenario::default().pid;
        let who = if s == Suspension::Pid && paper_gains {
            "With the paper's gains (Table 2) our PID closed loop".to_string()
        } else {
            format!("Our {} closed loop", s.label())
        };
        let mut note = String::new();
        if first.unstable_poles.is_empty() {
            let _ = write!(
                note,
                "{who} is only marginally stable in {}.",
                which.join(", ")
            );
        } else {
            let poles: Vec<String> = first.unstable_poles.iter().map(|p| fmt_pole(*p)).collect();
            let plural = poles.len() > 1 || first.unstable_poles.iter().any(|p| p[1] != 0.0);
            let slowest = first
                .unstable_poles
                .iter()
                .map(|p| p[0])
                .fold(f64::INFINITY, f64::min);
            let _ = write!(
                note,
                "{who} is unstable in {}: the pole{} at {} {} a positive real part",
                which.join(", "),
                if plural { "s" } else { "" },
                poles.join(", "),
                if plural { "have" } else { "has" },
            );
            // The wheel-hop mode: the wheel bouncing on the tyre and suspension springs,
            // ω ≈ √((ks + kus)/mus).
            let v = a.scenario.plant_vehicle();
            let hop = ((v.suspension_stiffness + v.tyre_stiffness) / v.unsprung_mass).sqrt();
            if first.unstable_poles.iter().any(|p| {
                p[1] != 0.0 && (crate::numeric::hypot(p[0], p[1]) / hop - 1.0).abs() < 0.25
            }) {
                let _ = write!(
                    note,
                    " (the wheel-hop mode; √((ks + kus)/mus) = {} rad/s)",
                    sig(hop, 3)
                );
            }
            let _ = write!(
                note,
                ", so its response grows without bound, doubling every {} s.",
                sig(std::f64::consts::LN_2 / slowest, 3)
            );
        }
        if first.axis_poles.iter().any(|p| p[1].abs() <= 1e-6) {
            let pid = &a.scenario.pid;
            let both_integrators = s == Suspension::Pid
                && pid.body.enabled
                && pid.travel.enabled
                && pid.body.ki != 0.0
                && pid.travel.ki != 0.0;
            if both_integrators {
                note.push_str(
                    " It also has a pole at 0: the two integrators reach the actuator only through \
                     Ki_body·ξ_body + Ki_travel·ξ_travel, so one combination of them is a free \
                     integrator that no input moves.",
                );
            } else {
                note.push_str(" It also has a pole at 0 (a free integrator).");
            }
        }
        note.push_str(" This is why its figures differ from the paper's.");
        notes.push(note);
    }
    notes
}
