//! The whole pipeline, scenario → LQR → closed loops → simulation → figures, and an [`Engine`] that
//! keeps each stage's last result so that a change redoes only what depends on it: a road slider does not
//! re-solve the LQR, a PID gain does not re-discretise the passive or LQR suspension.

use std::sync::Arc;

use serde::Serialize;

use crate::core::closed_loop::{self, ClosedLoop};
use crate::core::comfort::{self, Comfort, WkFilter};
use crate::core::figures::Figures;
use crate::core::hardware::{self, Gains};
use crate::core::lanes;
use crate::core::lqr::{self, LqrDesign};
use crate::core::metrics::{extremes, step_metrics, Extremes, StepMetrics};
use crate::core::poles::{self, PoleZero};
use crate::core::random_road::{self, CostWeights, RoadFigures, RoadModel};
use crate::core::road;
use crate::core::sampled::{self, HardwareFigures, Sampled};
use crate::core::scenario::{
    Actuator, Controller, LqrConfig, Noise, PidConfig, Road, Scenario, Sensors, Vehicle,
};
use crate::core::simulate::{Discrete, Trace};
use crate::core::{Output, Suspension};
use crate::error::{Error, Result};

/// Everything the page, the CLI and the tests show for one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub scenario: Scenario,
    pub lqr: LqrDesign,
    /// Sample times, s (shared with the engine's cache and the next update's job, never copied).
    pub t: Arc<[f64]>,
    /// Road displacement zr at each sample, m (shared likewise).
    pub road: road::Samples,
    /// Per suspension, in [`Suspension::ALL`] order.
    pub suspensions: Vec<SuspensionResult>,
    /// j_bound: the least random-road cost any controller of this plant can reach
    /// ([`crate::core::bound`]), in the cost of the scenario's weighting.
    pub bound: std::result::Result<f64, Error>,
    /// The gains of the hardware mode (the DARE's, the Kalman filter), when its loops are on
    /// ([`Scenario::hardware_loops`]).
    pub hardware: Option<Gains>,
}

/// The result for one suspension.
#[derive(Debug, Clone, PartialEq)]
pub struct SuspensionResult {
    pub which: Suspension,
    pub closed_loop: ClosedLoop,
    /// The five output signals (shared with the next update when it does not re-simulate this
    /// suspension).
    pub trace: Arc<Trace>,
    /// Per output, in [`Output::ALL`] order.
    pub metrics: Vec<StepMetrics>,
    pub extremes: Extremes,
    pub pole_zero: PoleZero,
    /// ISO 2631 comfort and road-holding figures.
    pub comfort: Comfort,
    /// Stationary figures on the random road of the scenario's class and speed; an error for a loop
    /// that is not stable.
    pub random_road: std::result::Result<RoadFigures, Error>,
    /// Time at the force limit, beyond the stroke and off the road, when [`Scenario::hardware_on`].
    pub hardware: Option<HardwareFigures>,
}

impl Analysis {
    /// Runs the whole pipeline once, with no cache.
    pub fn run(s: &Scenario) -> Result<Analysis> {
        let mut engine = Engine::default();
        let mut job = engine.begin(s)?;
        while !engine.step(&mut job) {}
        Ok(engine.commit(job))
    }

    /// The figures of [`Analysis::run`] that `sprung metrics` prints ([`Figures`]), without the
    /// zeros, the traces, the sample times, the random-road figures or the bound. (So it does not
    /// fail where only the zeros could not be found; the poles are still found, and must be. A
    /// sampled loop of the hardware mode still finds its continuous loop's zeros, in
    /// `hardware::sampled_pole_zero`.) On x86-64 (the build of `core::lanes`) a suspension's pass
    /// keeps summaries of blocks of samples and the tyre deflection only
    /// (`lanes::JobState::figures`), since first-touch page faults are a large part of a one-off
    /// run's time; a sampled loop, the hardware figures and moments that overflow take the trace,
    /// each suspension simulated into the buffers of the one before.
    pub fn figures(s: &Scenario) -> Result<Figures> {
        let mut engine = Engine::default();
        let mut job = engine.begin_with(s, true)?;
        while !engine.step(&mut job) {}
        Ok(Figures::of(&engine.commit(job)))
    }

    pub fn get(&self, which: Suspension) -> &SuspensionResult {
        &self.suspensions[which.index()]
    }

    /// Whether every pole of `which` has a negative real part (only such a suspension can be "best").
    pub fn is_stable(&self, which: Suspension) -> bool {
        self.get(which).pole_zero.stability == crate::core::poles::Stability::Stable
    }

    pub fn metric(&self, which: Suspension, o: Output) -> &StepMetrics {
        &self.get(which).metrics[o.index()]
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
    /// The hardware keys the loop depends on (only with [`Scenario::hardware_loops`]).
    hardware: Option<HardwareKey>,
    /// The stroke and whether the hardware figures are on (they are computed with the simulation).
    figures: (f64, bool),
}

/// What a hardware loop depends on besides the plant, dt, the PID and K.
#[derive(Debug, Clone, PartialEq)]
struct HardwareKey {
    controller: Controller,
    actuator: Actuator,
    sensors: Sensors,
    gains: Gains,
}

#[derive(Debug, Clone)]
struct LoopSlot {
    key: LoopKey,
    closed_loop: ClosedLoop,
    discrete: Discrete,
    /// The sampled simulation of a sampled or clipped loop (hardware mode).
    sampled: Option<Sampled>,
    pole_zero: PoleZero,
    /// The random-road figures and what they were computed for.
    random_road: (
        RoadModel,
        CostWeights,
        std::result::Result<RoadFigures, Error>,
    ),
    /// The sensor noise of an LQG (see [`hardware::HardwareLoop::sensor_noise`]).
    sensor_noise: Option<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>)>,
}

#[derive(Debug, Clone, PartialEq)]
struct RoadKey {
    road: Road,
    noise: Option<Noise>,
    steps: usize,
    dt: f64,
}

/// The sample times and road samples, and what they were made for.
type RoadSlot = (RoadKey, Arc<[f64]>, road::Samples);

/// j_bound, keyed by what it depends on: the plant, the road model and the LQR's weighting.
type BoundSlot = (
    (Vehicle, RoadModel, LqrConfig),
    std::result::Result<f64, Error>,
);

/// A sampled loop that does not settle has no stationary figures either (its continuous counterpart's
/// would describe another loop): the error that says so, or `None` for a stable one.
fn not_settling(which: Suspension, pz: &PoleZero) -> Option<Error> {
    if pz.stability == poles::Stability::Stable {
        return None;
    }
    let worst = pz
        .poles
        .iter()
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .map_or((0.0, 0.0), |p| (p.re, p.im.abs()));
    Some(Error::NotStable {
        what: format!("{} (sampled)", which.key()),
        re: worst.0,
        im: worst.1,
    })
}

/// The sample times of `s`.
fn sample_times(s: &Scenario) -> Arc<[f64]> {
    (0..=s.steps())
        .map(|k| road::sample_time(k, s.dt))
        .collect()
}

/// What a run of [`Analysis::figures`] leaves out, in its place (never shown: [`Figures`] has none).
fn not_computed(what: &str) -> Error {
    Error::Numerical {
        what: what.into(),
        reason: "not computed in a run without traces".into(),
    }
}

/// What the hardware gains depend on: the design vehicle, the weights, the sample time, the road's
/// class and speed (the Kalman filter's process noise) and the sensors.
type GainsKey = (Vehicle, LqrConfig, f64, Road, Sensors);

/// The cached pipeline. `update` returns the new analysis, or an error and keeps the last good one.
#[derive(Debug, Clone, Default)]
pub struct Engine {
    lqr: Option<((Vehicle, LqrConfig), LqrDesign)>,
    /// j_bound and what it depends on (the plant, the road model, the weighting).
    bound: Option<BoundSlot>,
    road: Option<RoadSlot>,
    loops: [Option<LoopSlot>; 3],
    /// The hardware gains and what they were designed for.
    gains: Option<(GainsKey, Gains)>,
    /// The Wk filter of the last dt.
    wk: Option<WkFilter>,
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
        let mut job = self.begin(s)?;
        while !self.step(&mut job) {}
        Ok(self.finish(job))
    }

    /// Starts an update: validates `s` and does every step that can fail (the LQR, the discretisations,
    /// the poles and zeros, the road), none of which is long. The simulations and figures are then done
    /// by [`Engine::step`], one suspension stage at a time, so that a page can spread a long run over
    /// several frames and show its progress; [`Engine::finish`] commits the result. Until then
    /// [`Engine::last`] still holds the previous analysis, and dropping the job changes nothing.
    pub fn begin(&mut self, s: &Scenario) -> Result<Job> {
        self.begin_with(s, false)
    }

    /// [`Engine::begin`]; `lean` for a run of [`Analysis::figures`], which leaves out the zeros
    /// (natively, on every platform) and, on x86-64, the sample times, the random-road figures and
    /// the bound (placeholders, which the engine never keeps).
    fn begin_with(&mut self, s: &Scenario, lean: bool) -> Result<Job> {
        // The zeros are left out natively, so that `sprung metrics` fails (or not) alike on every
        // platform. Only the native x86-64 pass runs without traces; the wasm build (whose size is
        // budgeted) leaves nothing out, and has none of this code.
        let figures_only = lean && cfg!(not(target_arch = "wasm32"));
        let lean = lean && cfg!(target_arch = "x86_64");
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
                let t = match lean {
                    true => Arc::default(),
                    false => sample_times(s),
                };
                (t, road::shared_samples(s))
            }
        };

        let gains = if s.hardware_loops() {
            let key = (
                s.vehicle,
                s.lqr.clone(),
                s.controller.sample_time,
                s.road,
                s.sensors,
            );
            let g = match &self.gains {
                Some((k, g)) if *k == key => g.clone(),
                _ => hardware::gains(s, &lqr)?,
            };
            self.gains = Some((key, g.clone()));
            Some(g)
        } else {
            None
        };
        let plant = s.plant_vehicle();
        let road_model = RoadModel::of(&s.road);
        let cost = CostWeights::of(&s.lqr);
        let figures =
            |cl: &ClosedLoop,
             which: Suspension,
             noise: Option<&(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>)>| {
                let figures = match lean {
                    true => Err(not_computed("random-road figures")),
                    false => random_road::figures_with_noise(
                        cl,
                        &plant,
                        &road_model,
                        &cost,
                        which.key(),
                        noise,
                    ),
                };
                (road_model, cost, figures)
            };
        let mut slots: Vec<LoopSlot> = Vec::with_capacity(3);
        for which in Suspension::ALL {
            let key = LoopKey {
                plant,
                dt: s.dt,
                pid: (which == Suspension::Pid).then_some(s.pid),
                k: (which == Suspension::Lqr).then_some(lqr.k),
                hardware: gains
                    .as_ref()
                    .filter(|_| which != Suspension::Passive)
                    .map(|g| HardwareKey {
                        controller: s.controller,
                        actuator: s.actuator,
                        sensors: s.sensors,
                        gains: g.clone(),
                    }),
                figures: (s.max_travel, s.hardware_on()),
            };
            match &self.loops[which.index()] {
                Some(slot) if slot.key == key => {
                    let mut slot = slot.clone();
                    if slot.random_road.0 != road_model || slot.random_road.1 != cost {
                        slot.random_road =
                            figures(&slot.closed_loop, which, slot.sensor_noise.as_ref());
                        if slot.sampled.is_some() {
                            if let Some(e) = not_settling(which, &slot.pole_zero) {
                                slot.random_road.2 = Err(e);
                            }
                        }
                    }
                    slots.push(slot);
                }
                _ => {
                    let (cl, sampled, sensor_noise) = match (&gains, which) {
                        (Some(g), Suspension::Pid | Suspension::Lqr) => {
                            let h = hardware::build(s, which, g)?;
                            (h.closed_loop, h.sampled, h.sensor_noise)
                        }
                        _ => (closed_loop::build(s, which, &lqr.k), None, None),
                    };
                    // A sampled loop is simulated by its own; its continuous counterpart is not
                    // (it may be far from the loop that runs, unstable beyond f64 within a step).
                    let discrete = match &sampled {
                        Some(_) => Discrete {
                            n: 0,
                            phi: Vec::new(),
                            gamma: Vec::new(),
                            c: Vec::new(),
                            dt: s.dt,
                        },
                        None => Discrete::new(&cl, s.dt)?,
                    };
                    // A run without traces prints no zeros: it takes the poles alone.
                    let pole_zero = match &sampled {
                        Some(sm) => hardware::sampled_pole_zero(&cl, sm)?,
                        None if figures_only => poles::poles_only(&cl)?,
                        None => poles::analyse(&cl)?,
                    };
                    rec.discretised[which.index()] = true;
                    let mut random_road = figures(&cl, which, sensor_noise.as_ref());
                    if sampled.is_some() {
                        if let Some(e) = not_settling(which, &pole_zero) {
                            random_road.2 = Err(e);
                        }
                    }
                    slots.push(LoopSlot {
                        key,
                        closed_loop: cl,
                        discrete,
                        sampled,
                        pole_zero,
                        random_road,
                        sensor_noise,
                    });
                }
            }
        }
        // The Wk filter depends on dt alone: discretised once per dt.
        let wk = match self.wk.take() {
            Some(wk) if wk.dt() == s.dt => wk,
            _ => WkFilter::new(s.dt)?,
        };
        self.wk = Some(wk.clone());
        let bound_key = (plant, road_model, s.lqr.clone());
        let bound = match &self.bound {
            Some((k, b)) if *k == bound_key => b.clone(),
            _ if lean => Err(not_computed("j_bound")),
            _ => crate::core::bound::j_bound(s),
        };
        if !lean {
            self.bound = Some((bound_key, bound.clone()));
        }
        Ok(Job {
            hardware: gains,
            hardware_figures: vec![None, None, None],
            bound,
            scenario: s.clone(),
            lqr_key,
            lqr,
            road_key,
            t,
            zr,
            slots,
            wk,
            traces: vec![None, None, None],
            pass: lanes::JobState::new(lean),
            figures_only,
            comforts: vec![None, None, None],
            results: Vec::with_capacity(3),
            stage: 0,
            rec,
        })
    }

    /// Does the next stage of `job` (simulate one suspension, or one suspension's comfort or other
    /// figures). Returns true when
    /// nothing is left to do.
    pub fn step(&mut self, job: &mut Job) -> bool {
        if job.stage >= Job::STAGES {
            return true;
        }
        // Without traces, one suspension after another (see `Analysis::figures`).
        let stage = match job.pass.lean() {
            true => [0, 3, 6, 1, 4, 7, 2, 5, 8][job.stage],
            false => job.stage,
        };
        let s = &job.scenario;
        if stage < 3 {
            let which = Suspension::ALL[stage];
            let reuse = !job.rec.road && !job.rec.discretised[stage];
            let on = s.hardware_on();
            let (trace, figures) = match (&self.last, reuse) {
                (Some(last), true) => (
                    last.get(which).trace.clone(),
                    last.get(which).hardware.clone(),
                ),
                _ => {
                    job.rec.simulated[stage] = true;
                    let slot = &job.slots[stage];
                    let lean = match (&slot.sampled, on) {
                        (None, false) => {
                            job.pass.figures(stage, s, &slot.discrete, &job.wk, &job.zr)
                        }
                        _ => false,
                    };
                    if job.t.len() != job.zr.len() && !lean {
                        // A run without traces that takes the trace after all needs the times.
                        job.t = sample_times(s);
                    }
                    match &slot.sampled {
                        _ if lean => (Arc::default(), None),
                        Some(sm) => {
                            let (trace, figures) = sm.run(&job.zr);
                            (Arc::new(trace), Some(figures))
                        }
                        None => {
                            // The weighted moments in the simulation's pass, where it applies.
                            let from = || crate::core::metrics::index_before(&job.t, s.road.start);
                            let pass = &mut job.pass;
                            match pass.simulate(stage, &slot.discrete, &job.wk, &job.zr, from) {
                                Some(trace) => (Arc::new(trace), None),
                                None => (Arc::new(slot.discrete.run(&job.zr)), None),
                            }
                        }
                    }
                }
            };
            job.hardware_figures[stage] = match (on, figures) {
                (false, _) => None,
                (true, Some(f)) => Some(f),
                (true, None) => {
                    let limits = sampled::Limits::of(s);
                    let x4 = (limits.tyre_damping != 0.0)
                        .then(|| sampled::wheel_velocity(&job.slots[stage].discrete, &job.zr));
                    Some(sampled::trace_figures(
                        &trace,
                        &job.zr,
                        s.dt,
                        &limits,
                        x4.as_deref(),
                    ))
                }
            };
            job.traces[stage] = Some(trace);
        } else if stage < 6 {
            let i = stage - 3;
            let which = Suspension::ALL[i];
            let previous = self.last.as_ref().map(|l| l.get(which));
            job.comforts[i] = match (previous, &job.traces[i]) {
                _ if job.pass.without_trace(i) => None,
                (Some(p), _) if !job.rec.simulated[i] => Some(p.comfort),
                (_, Some(trace)) => Some(comfort::assess_with(
                    &job.t,
                    trace,
                    &s.plant_vehicle(),
                    s.road.start,
                    &job.wk,
                    job.pass.take_moments(i),
                )),
                (_, None) => None,
            };
        } else {
            let i = stage - 6;
            let which = Suspension::ALL[i];
            let trace = job.traces[i].take().unwrap_or_default();
            let lean = job.pass.take_figures(i);
            let comfort = match (&lean, job.comforts[i].take()) {
                (Some((_, c)), _) => *c,
                (None, Some(c)) => c,
                (None, None) => {
                    comfort::assess(&job.t, &trace, &s.plant_vehicle(), s.road.start, &job.wk)
                }
            };
            let previous = self.last.as_ref().map(|l| l.get(which));
            let metrics = match (previous, lean) {
                (_, Some((metrics, _))) => metrics.to_vec(),
                (Some(p), None)
                    if !job.rec.simulated[i]
                        && p.metrics.len() == Output::ALL.len()
                        && self.last.as_ref().is_some_and(|l| {
                            l.scenario.settling_band == s.settling_band
                                && l.scenario.road.start == s.road.start
                        }) =>
                {
                    p.metrics.clone()
                }
                _ => Output::ALL
                    .iter()
                    .map(|o| step_metrics(&job.t, trace.get(*o), s.road.start, s.settling_band))
                    .collect(),
            };
            let slot = &job.slots[i];
            let extremes = extremes(&trace);
            let trace = job.pass.recycle(trace);
            job.results.push(SuspensionResult {
                which,
                closed_loop: slot.closed_loop.clone(),
                extremes,
                trace,
                metrics,
                pole_zero: slot.pole_zero.clone(),
                comfort,
                random_road: slot.random_road.2.clone(),
                hardware: job.hardware_figures[i].take(),
            });
        }
        job.stage += 1;
        job.stage >= Job::STAGES
    }

    /// Commits a finished job (running what is left of it first) and returns the new analysis.
    pub fn finish(&mut self, job: Job) -> &Analysis {
        let analysis = self.commit(job);
        self.last.insert(analysis)
    }

    /// Runs what is left of `job`, keeps its stages' results for the next update and returns the new
    /// analysis (which [`Engine::finish`] then keeps as the last one).
    fn commit(&mut self, mut job: Job) -> Analysis {
        while !self.step(&mut job) {}
        let Job {
            scenario,
            lqr_key,
            lqr,
            road_key,
            t,
            zr,
            slots,
            results,
            rec,
            bound,
            hardware,
            figures_only,
            ..
        } = job;
        self.recomputed = rec;
        // A run of `Analysis::figures` has no zeros and, without traces (only ever in such a run),
        // no sample times and placeholders for the random-road figures: nothing of it may serve a
        // later update.
        if !figures_only {
            self.lqr = Some((lqr_key, lqr.clone()));
            self.road = Some((road_key, t.clone(), zr.clone()));
            for (i, slot) in slots.into_iter().enumerate() {
                self.loops[i] = Some(slot);
            }
        }
        Analysis {
            scenario,
            lqr,
            t,
            road: zr,
            suspensions: results,
            bound,
            hardware,
        }
    }
}

/// An update in progress (see [`Engine::begin`]).
#[derive(Debug, Clone)]
pub struct Job {
    hardware: Option<Gains>,
    hardware_figures: Vec<Option<HardwareFigures>>,
    bound: std::result::Result<f64, Error>,
    scenario: Scenario,
    lqr_key: (Vehicle, LqrConfig),
    lqr: LqrDesign,
    road_key: RoadKey,
    t: Arc<[f64]>,
    zr: road::Samples,
    slots: Vec<LoopSlot>,
    wk: WkFilter,
    traces: Vec<Option<Arc<Trace>>>,
    /// The native simulation pass's moments and buffers ([`lanes`]), and whether it runs without
    /// traces.
    pass: lanes::JobState,
    /// A run of [`Analysis::figures`] (see [`Engine::begin_with`]), whose placeholders the engine
    /// never keeps.
    figures_only: bool,
    comforts: Vec<Option<comfort::Comfort>>,
    results: Vec<SuspensionResult>,
    stage: usize,
    rec: Recomputed,
}

impl Job {
    /// Three simulations, then the comfort figures of each suspension, then its other figures.
    pub const STAGES: usize = 9;

    /// The scenario being computed.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The fraction done, 0 … 1.
    pub fn progress(&self) -> f64 {
        self.stage as f64 / Self::STAGES as f64
    }

    /// Samples per simulated signal (a measure of how long each stage takes).
    pub fn samples(&self) -> usize {
        self.t.len()
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::core::scenario::Preset;

    /// The whole run of a job without traces; whether it needed the sample times (only a
    /// suspension that took its trace does).
    fn took_a_trace(s: &Scenario) -> bool {
        let mut engine = Engine::default();
        let mut job = engine.begin_with(s, true).expect("a valid scenario");
        while !engine.step(&mut job) {}
        !job.t.is_empty()
    }

    /// `Analysis::figures` runs without traces wherever the pass applies (every preset outside the
    /// hardware mode), and takes the trace where it does not (moments that overflow, a sampled
    /// loop).
    #[test]
    fn the_figures_take_no_trace_where_the_pass_applies() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut lean = 0;
        for p in Preset::ALL {
            let s = p.scenario();
            if s.hardware_on() || s.hardware_loops() {
                continue;
            }
            assert!(!took_a_trace(&s), "{p:?}");
            lean += 1;
        }
        assert!(lean >= 3, "{lean} presets");
        let mut huge = Scenario::default();
        huge.road.height = 1e150;
        assert!(took_a_trace(&huge));
        let mut sampled = Scenario::default();
        sampled.controller.sample_time = 0.005;
        assert!(took_a_trace(&sampled));
    }
}
