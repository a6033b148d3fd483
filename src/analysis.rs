//! The whole pipeline, scenario → LQR → closed loops → simulation → figures, and an [`Engine`] that
//! keeps each stage's last result so that a change redoes only what depends on it: a road slider does not
//! re-solve the LQR, a PID gain does not re-discretise the passive or LQR suspension.

use serde::Serialize;

use crate::closed_loop::{self, ClosedLoop, Output, Suspension};
use crate::comfort::{self, Comfort, WkFilter};
use crate::error::Result;
use crate::lqr::{self, LqrDesign};
use crate::metrics::{extremes, step_metrics, Extremes, StepMetrics};
use crate::poles::{self, PoleZero};
use crate::road;
use crate::scenario::{LqrConfig, Noise, PidConfig, Road, Scenario, Vehicle};
use crate::simulate::{Discrete, Trace};

/// Everything the page, the CLI and the tests show for one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub scenario: Scenario,
    pub lqr: LqrDesign,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Road displacement zr at each sample, m.
    pub road: Vec<f64>,
    /// Per suspension, in [`Suspension::ALL`] order.
    pub suspensions: Vec<SuspensionResult>,
}

/// The result for one suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionResult {
    pub which: Suspension,
    pub closed_loop: ClosedLoop,
    pub trace: Trace,
    /// Per output, in [`Output::ALL`] order.
    pub metrics: Vec<StepMetrics>,
    pub extremes: Extremes,
    pub pole_zero: PoleZero,
    /// ISO 2631 comfort and road-holding figures.
    pub comfort: Comfort,
}

impl Analysis {
    /// Runs the whole pipeline once, with no cache.
    pub fn run(s: &Scenario) -> Result<Analysis> {
        Engine::default().update(s).cloned()
    }

    pub fn get(&self, which: Suspension) -> &SuspensionResult {
        &self.suspensions[which.index()]
    }

    pub fn metric(&self, which: Suspension, o: Output) -> &StepMetrics {
        &self.get(which).metrics[o.index()]
    }

    /// The suspension with the smallest |peak| for output `o` (the paper's "least overshoot").
    pub fn best_peak(&self, o: Output) -> Suspension {
        *Suspension::ALL
            .iter()
            .min_by(|a, b| {
                self.metric(**a, o)
                    .peak
                    .abs()
                    .total_cmp(&self.metric(**b, o).peak.abs())
            })
            .unwrap_or(&Suspension::Lqr)
    }
}

/// Statistics of what the last update recomputed (for benchmarks and the status line).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Recomputed {
    pub lqr: bool,
    pub road: bool,
    /// Per suspension: re-discretised.
    pub discretised: [bool; 3],
    /// Per suspension: re-simulated.
    pub simulated: [bool; 3],
}

#[derive(Debug, Clone, PartialEq)]
struct LoopKey {
    plant: Vehicle,
    dt: f64,
    pid: Option<PidConfig>,
    k: Option<[f64; 4]>,
}

#[derive(Debug, Clone)]
struct LoopSlot {
    key: LoopKey,
    closed_loop: ClosedLoop,
    discrete: Discrete,
    pole_zero: PoleZero,
}

#[derive(Debug, Clone, PartialEq)]
struct RoadKey {
    road: Road,
    noise: Option<Noise>,
    steps: usize,
    dt: f64,
}

/// The cached pipeline. `update` returns the new analysis, or an error and keeps the last good one.
#[derive(Debug, Clone, Default)]
pub struct Engine {
    lqr: Option<((Vehicle, LqrConfig), LqrDesign)>,
    road: Option<(RoadKey, Vec<f64>, Vec<f64>)>,
    loops: [Option<LoopSlot>; 3],
    last: Option<Analysis>,
    /// What the last successful update recomputed.
    pub recomputed: Recomputed,
}

impl Engine {
    /// The last good analysis, if any.
    pub fn last(&self) -> Option<&Analysis> {
        self.last.as_ref()
    }

    /// Validates `s` and brings the analysis up to date. On error nothing cached is lost.
    pub fn update(&mut self, s: &Scenario) -> Result<&Analysis> {
        s.validate()?;
        let mut rec = Recomputed::default();

        let lqr_key = (s.vehicle, s.lqr.clone());
        let lqr = match &self.lqr {
            Some((k, d)) if *k == lqr_key => d.clone(),
            _ => {
                let d = lqr::design(&s.vehicle, &s.lqr)?;
                rec.lqr = true;
                d
            }
        };

        let road_key = RoadKey {
            road: s.road,
            noise: s.noise,
            steps: s.steps(),
            dt: s.dt,
        };
        let (t, zr) = match &self.road {
            Some((k, t, zr)) if *k == road_key => (t.clone(), zr.clone()),
            _ => {
                rec.road = true;
                let t: Vec<f64> = (0..=s.steps())
                    .map(|k| road::sample_time(k, s.dt))
                    .collect();
                (t, road::samples(s))
            }
        };

        let plant = s.plant_vehicle();
        let mut slots: Vec<LoopSlot> = Vec::with_capacity(3);
        for which in Suspension::ALL {
            let key = LoopKey {
                plant,
                dt: s.dt,
                pid: (which == Suspension::Pid).then_some(s.pid),
                k: (which == Suspension::Lqr).then_some(lqr.k),
            };
            match &self.loops[which.index()] {
                Some(slot) if slot.key == key => slots.push(slot.clone()),
                _ => {
                    let cl = closed_loop::build(s, which, &lqr.k);
                    let discrete = Discrete::new(&cl, s.dt)?;
                    let pole_zero = poles::analyse(&cl)?;
                    rec.discretised[which.index()] = true;
                    slots.push(LoopSlot {
                        key,
                        closed_loop: cl,
                        discrete,
                        pole_zero,
                    });
                }
            }
        }

        let mut suspensions = Vec::with_capacity(3);
        let mut wk: Option<WkFilter> = None;
        for (which, slot) in Suspension::ALL.into_iter().zip(&slots) {
            let reuse = !rec.road && !rec.discretised[which.index()];
            let (trace, comfort) = match (&self.last, reuse) {
                (Some(last), true) => (last.get(which).trace.clone(), last.get(which).comfort),
                _ => {
                    rec.simulated[which.index()] = true;
                    let trace = slot.discrete.run(&zr);
                    let filter = match wk.take() {
                        Some(f) => f,
                        None => WkFilter::new(s.dt)?,
                    };
                    let c = comfort::assess(&t, &trace, &plant, s.road.start, &filter);
                    wk = Some(filter);
                    (trace, c)
                }
            };
            let metrics = Output::ALL
                .iter()
                .map(|o| step_metrics(&t, trace.get(*o), s.road.start, s.settling_band))
                .collect();
            suspensions.push(SuspensionResult {
                which,
                closed_loop: slot.closed_loop.clone(),
                extremes: extremes(&trace),
                trace,
                metrics,
                pole_zero: slot.pole_zero.clone(),
                comfort,
            });
        }

        // Commit the caches only now that every stage has succeeded.
        self.lqr = Some((lqr_key, lqr.clone()));
        self.road = Some((road_key, t.clone(), zr.clone()));
        for (i, slot) in slots.into_iter().enumerate() {
            self.loops[i] = Some(slot);
        }
        self.recomputed = rec;
        Ok(self.last.insert(Analysis {
            scenario: s.clone(),
            lqr,
            t,
            road: zr,
            suspensions,
        }))
    }
}
