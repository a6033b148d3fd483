//! Our figures beside the paper's Tables 3–11, as a [`Report`] (serde `Serialize`) with a text form.
//!
//! The paper's values are read from `data/paper_tables.json` (compiled in); [`paper_figures`] gives one
//! cell of them. [`Report::build`] takes the analyses of the paper's three scenarios
//! ([`Preset::PAPER`]) and, per scenario and per output (travel, body acceleration, body displacement),
//! puts our rise time, peak and settling time of each suspension beside the paper's, names the best
//! suspension by each figure (ours and the paper's), and summarises every suspension over the whole
//! window (RMS body acceleration, largest travel, tyre deflection and force, stability, and the ISO 2631-1
//! comfort and road-holding figures: aw with its label, VDV, the dynamic tyre load coefficient and the
//! working space). A "differences
//! from the paper" part is computed from these numbers: verdict agreement per table, peak ratios, time
//! differences, and notes on stability (for example an unstable PID closed loop) found by the analysis.
//!
//! "Best" is the smallest |peak|, the shortest rise time, the shortest settling time; an undefined time
//! (no rise, not settled within the window) counts as the worst. Ties go to the first suspension in
//! [`Suspension::ALL`] order.

mod differences;
mod paper;
mod summary;
mod text;

pub use paper::{paper_figures, paper_table_number, PaperFigures, PAPER_TABLES_JSON};

use serde::{Deserialize, Serialize};

use crate::core::analysis::Analysis;
use crate::core::comfort::Comfort;
use crate::core::metrics::StepMetrics;
use crate::core::poles::{PoleZero, Stability};
use crate::core::scenario::{Preset, Scenario};
use crate::core::{Output, Suspension};
use crate::error::{Error, Result};
use crate::present::format::sig;
use differences::differences;
use summary::summarise;

/// Our rise, peak and settling of one response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OurFigures {
    /// Absolute time, s; `None` if the response never reaches 90 % of its scale.
    pub rise_time: Option<f64>,
    /// The signed value of largest deviation, in the output's unit.
    pub peak: f64,
    pub peak_time: Option<f64>,
    /// Absolute time, s; `None` if not settled within the window (or no response at all).
    pub settling_time: Option<f64>,
    /// True when the response moved but had not settled by the end of the window.
    pub not_settled: bool,
}

impl From<&StepMetrics> for OurFigures {
    fn from(m: &StepMetrics) -> Self {
        OurFigures {
            rise_time: m.rise_time,
            peak: m.peak,
            peak_time: m.peak_time,
            settling_time: m.settling_time,
            not_settled: m.settling_time.is_none() && m.peak_time.is_some(),
        }
    }
}

/// One row of a table: one suspension.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Row {
    pub suspension: Suspension,
    /// False for a suspension with a pole on or right of the axis: its figures are shown, marked
    /// "unstable", and never named best.
    pub stable: bool,
    pub ours: OurFigures,
    pub paper: Option<PaperFigures>,
    /// Our peak divided by the paper's overshoot (signed: negative means opposite signs).
    pub peak_ratio: Option<f64>,
    /// Our rise time minus the paper's, s.
    pub rise_time_diff: Option<f64>,
    /// Our settling time minus the paper's, s.
    pub settling_time_diff: Option<f64>,
}

/// The best suspension by each figure (`None` when no suspension has the figure defined).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Best {
    pub peak: Option<Suspension>,
    pub rise_time: Option<Suspension>,
    pub settling_time: Option<Suspension>,
}

/// One of the paper's tables: one output in one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    pub output: Output,
    pub unit: &'static str,
    /// The paper's table number.
    pub table: Option<u32>,
    /// One row per suspension, in [`Suspension::ALL`] order.
    pub rows: Vec<Row>,
    pub best: Best,
    pub paper_best: Option<Best>,
}

/// Whole-window figures and stability of one suspension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuspensionSummary {
    pub suspension: Suspension,
    /// m/s².
    pub rms_body_accel: f64,
    /// m.
    pub max_travel: f64,
    /// m.
    pub max_tyre_defl: f64,
    /// N.
    pub max_force: f64,
    pub stability: Stability,
    /// The least-damped mode's damping ratio (of the poles off the origin).
    pub least_damping_ratio: Option<f64>,
    /// That mode, as [re, im] (im ≥ 0).
    pub least_damped_pole: Option<[f64; 2]>,
    /// Poles with Re > 0 (im ≥ 0 of each pair), as [re, im].
    pub unstable_poles: Vec<[f64; 2]>,
    /// Poles on the imaginary axis (within rounding; im ≥ 0 of each pair), as [re, im].
    pub axis_poles: Vec<[f64; 2]>,
    /// A human summary: "ζ = 0.220 (9.63 rad/s)", "unstable: …", "marginal: …".
    pub stability_text: String,
    /// ISO 2631-1 comfort (aw and its label) and road holding (dynamic tyre load coefficient, working
    /// space), from [`crate::core::comfort`].
    pub comfort: Comfort,
    /// Seconds at the force limit, beyond the stroke and off the road (hardware mode only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hardware: Option<crate::core::sampled::HardwareFigures>,
}

/// One scenario of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioReport {
    pub preset: Preset,
    pub key: &'static str,
    pub title: &'static str,
    pub sprung_mass_error: f64,
    pub noise: bool,
    pub settling_band: f64,
    pub duration: f64,
    pub dt: f64,
    /// Time the disturbance starts, s.
    pub start: f64,
    /// Travel, body acceleration, body displacement.
    pub tables: Vec<Table>,
    pub suspensions: Vec<SuspensionSummary>,
}

/// The comparison with the paper for one table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableDifference {
    pub preset: Preset,
    pub output: Output,
    pub table: Option<u32>,
    pub peak_verdict_agrees: Option<bool>,
    pub rise_verdict_agrees: Option<bool>,
    pub settling_verdict_agrees: Option<bool>,
    /// Our peak / the paper's, per suspension in [`Suspension::ALL`] order.
    pub peak_ratios: Vec<Option<f64>>,
}

/// The "differences from the paper" part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Differences {
    pub tables: Vec<TableDifference>,
    /// Verdicts (best by peak, rise, settling) that agree with the paper's, out of `verdicts_compared`.
    pub verdicts_agreeing: usize,
    pub verdicts_compared: usize,
    /// Per suspension, the smallest and largest ratio of our peak to the paper's, over all tables.
    pub peak_ratio_range: Vec<(Suspension, Option<[f64; 2]>)>,
    /// Per suspension, the largest |our rise time − the paper's| and |our settling − the paper's|, s.
    pub largest_time_differences: Vec<(Suspension, Option<f64>, Option<f64>)>,
    /// Findings of the analysis that explain differences (stability of the closed loops).
    pub notes: Vec<String>,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub scenarios: Vec<ScenarioReport>,
    pub differences: Differences,
}

fn best_by<F: Fn(Suspension) -> Option<f64>>(f: F) -> Option<Suspension> {
    crate::core::metrics::best_index(Suspension::ALL.map(f)).map(|i| Suspension::ALL[i])
}

/// Our best: as [`best_by`], but an unstable suspension is never crowned.
fn best_stable_by<F: Fn(Suspension) -> Option<f64>>(a: &Analysis, f: F) -> Option<Suspension> {
    crate::core::metrics::best_eligible_index(Suspension::ALL.map(f), |i| {
        a.is_stable(Suspension::ALL[i])
    })
    .map(|i| Suspension::ALL[i])
}

fn ratio(ours: f64, paper: f64) -> Option<f64> {
    let r = ours / paper;
    (paper != 0.0 && r.is_finite()).then_some(r)
}

fn build_table(preset: Preset, a: &Analysis, o: Output) -> Table {
    let rows: Vec<Row> = Suspension::ALL
        .iter()
        .map(|&s| {
            let ours = OurFigures::from(a.metric(s, o));
            let paper = paper_figures(preset, o, s);
            Row {
                suspension: s,
                stable: a.is_stable(s),
                ours,
                paper,
                peak_ratio: paper.and_then(|p| ratio(ours.peak, p.overshoot)),
                rise_time_diff: paper.and_then(|p| ours.rise_time.map(|r| r - p.rise_time)),
                settling_time_diff: paper
                    .and_then(|p| ours.settling_time.map(|t| t - p.settling_time)),
            }
        })
        .collect();
    let row = |s: Suspension| &rows[s.index()];
    let best = Best {
        peak: best_stable_by(a, |s| Some(row(s).ours.peak.abs())),
        rise_time: best_stable_by(a, |s| row(s).ours.rise_time),
        settling_time: best_stable_by(a, |s| row(s).ours.settling_time),
    };
    let paper_best = rows.iter().all(|r| r.paper.is_some()).then(|| Best {
        peak: best_by(|s| row(s).paper.map(|p| p.overshoot.abs())),
        rise_time: best_by(|s| row(s).paper.map(|p| p.rise_time)),
        settling_time: best_by(|s| row(s).paper.map(|p| p.settling_time)),
    });
    Table {
        output: o,
        unit: o.unit(),
        table: paper_table_number(preset, o),
        rows,
        best,
        paper_best,
    }
}

impl ScenarioReport {
    /// The report of one scenario's analysis, compared with the paper's tables of `preset`.
    pub fn build(preset: Preset, a: &Analysis) -> ScenarioReport {
        let sc = &a.scenario;
        ScenarioReport {
            preset,
            key: preset.key(),
            title: preset.title(),
            sprung_mass_error: sc.sprung_mass_error,
            noise: sc.noise.is_some(),
            settling_band: sc.settling_band,
            duration: sc.duration,
            dt: sc.dt,
            start: sc.road.start,
            tables: Output::PAPER
                .iter()
                .map(|&o| build_table(preset, a, o))
                .collect(),
            suspensions: Suspension::ALL.iter().map(|&s| summarise(s, a)).collect(),
        }
    }
}

impl Report {
    /// The report from analyses of the paper's scenarios, in [`Preset::PAPER`] order (one per preset).
    pub fn build(analyses: &[(Preset, &Analysis)]) -> Report {
        let scenarios: Vec<ScenarioReport> = analyses
            .iter()
            .map(|(p, a)| ScenarioReport::build(*p, a))
            .collect();
        let only: Vec<&Analysis> = analyses.iter().map(|(_, a)| *a).collect();
        let differences = differences(&scenarios, &only);
        Report {
            scenarios,
            differences,
        }
    }

    /// Runs the three presets on top of `base` (see [`Preset::apply_to`]) and builds the report.
    pub fn run(base: &Scenario) -> Result<Report> {
        let mut engine = crate::core::analysis::Engine::default();
        let mut analyses = Vec::with_capacity(3);
        for p in Preset::PAPER {
            let s = p.apply_to(base);
            analyses.push((p, engine.update(&s)?.clone()));
        }
        let refs: Vec<(Preset, &Analysis)> = analyses.iter().map(|(p, a)| (*p, a)).collect();
        Ok(Report::build(&refs))
    }

    /// The report as pretty JSON.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| Error::Numerical {
            what: "report".into(),
            reason: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_has_the_comfort_and_road_holding_figures_of_each_suspension() {
        let s = Preset::SprungMassPlus20.apply_to(&Scenario::default());
        let a = Analysis::run(&s).unwrap();
        let r = Report::build(&[(Preset::SprungMassPlus20, &a)]);
        for (sum, w) in r.scenarios[0].suspensions.iter().zip(Suspension::ALL) {
            assert_eq!(sum.comfort, a.get(w).comfort);
        }
        let text = r.to_text();
        assert!(text.contains("Comfort and road holding"), "{text}");
        for w in Suspension::ALL {
            let c = a.get(w).comfort;
            let line = text
                .lines()
                .filter(|l| l.starts_with(w.label()))
                .find(|l| l.contains(c.label.text()))
                .unwrap_or_else(|| panic!("no comfort line for {w:?}"));
            assert!(line.contains(&sig(c.weighted_rms_accel, 4)), "{line}");
            assert!(line.contains(&sig(c.dynamic_tyre_load, 4)), "{line}");
            assert!(line.contains(&sig(c.working_space, 4)), "{line}");
        }
        let json: serde_json::Value = serde_json::from_str(&r.to_json().unwrap()).unwrap();
        let aw = json["scenarios"][0]["suspensions"][2]["comfort"]["weighted_rms_accel"]
            .as_f64()
            .unwrap();
        assert_eq!(aw, a.get(Suspension::Lqr).comfort.weighted_rms_accel);
    }
}
