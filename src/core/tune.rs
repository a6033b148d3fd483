//! PID tuned for the LQR's own cost: the gains of the enabled loops (Kp, Ki, Kd each; N kept as set)
//! that minimise J, the cost of the scenario's LQR weighting on its random road
//! ([`crate::core::random_road`]), with every pole of the tuned loop at real part ≤ −[`MARGIN`].
//!
//! **Method.** Nelder–Mead ([`crate::numeric::nelder_mead`]) in log₁₀-gain space, where an infeasible
//! point (a pole right of −0.1 s⁻¹) costs +∞. A gain may also be exactly 0, which switches its term off
//! and which log space cannot reach, so the *structure* is searched too: the search starts from
//! several stable, skyhook-like guesses, each at three scales (the paper's gains are unstable, so
//! they are never a start),
//! minimises over the terms each guess has on, and then, from the best point so far, tries switching
//! each term off and each term that is off on (at 10⁻¹, 10¹ and 10³), keeping any change that lowers J,
//! until none does or [`MAX_EVALUATIONS`] is spent. Everything is deterministic: the same scenario gives
//! the same gains on every machine. [`Tuner::step`] does a bounded amount of work, and
//! [`Tuner::step_within`] works until told to stop, to the evaluation, so that a page can spread the
//! search over frames and cancel it.

use std::collections::VecDeque;

use serde::Serialize;

use crate::core::bound::j_bound;
use crate::core::closed_loop;
use crate::core::lqr;
use crate::core::random_road::{self, CostWeights, RoadModel};
use crate::core::scenario::{PidConfig, Scenario};
use crate::core::Suspension;
use crate::error::{Error, Result};
use crate::numeric::eigen::eigenvalues;
use crate::numeric::nelder_mead::NelderMead;

/// Every pole of the tuned loop has real part ≤ −MARGIN, s⁻¹.
pub const MARGIN: f64 = 0.1;

/// The search's budget of cost evaluations.
pub const MAX_EVALUATIONS: usize = 60_000;

/// Evaluations per Nelder–Mead run at most.
const MAX_PER_RUN: usize = 1_500;

/// The six gains in order: body Kp, Ki, Kd, travel Kp, Ki, Kd.
pub type Gains = [f64; 6];

/// The stable starting guesses (skyhook-like: a body-velocity term Kd with a small body Kp, with or
/// without a small travel loop).
const STARTS: [Gains; 5] = [
    [100.0, 0.0, 3000.0, 0.0, 0.0, 0.0],
    [1000.0, 0.0, 1000.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 3000.0, 100.0, 0.0, 0.0],
    [100.0, 0.0, 3000.0, 100.0, 0.0, 0.0],
    [1e4, 0.0, 1e4, 1e3, 0.0, 1e3],
];

/// The gains of a PID config.
pub fn gains_of(p: &PidConfig) -> Gains {
    [
        p.body.kp,
        p.body.ki,
        p.body.kd,
        p.travel.kp,
        p.travel.ki,
        p.travel.kd,
    ]
}

/// `base` with the six gains set.
pub fn with_gains(base: &PidConfig, g: &Gains) -> PidConfig {
    let mut p = *base;
    (p.body.kp, p.body.ki, p.body.kd) = (g[0], g[1], g[2]);
    (p.travel.kp, p.travel.ki, p.travel.kd) = (g[3], g[4], g[5]);
    p
}

/// The cost J of a PID config on the scenario's random road, or `None` when a pole is right of
/// −[`MARGIN`] (or the figures do not exist).
pub fn pid_cost(s: &Scenario, pid: &PidConfig) -> Option<f64> {
    let mut t = s.clone();
    t.pid = *pid;
    let cl = closed_loop::build(&t, Suspension::Pid, &[0.0; 4]);
    let max_re = eigenvalues(&cl.a)
        .ok()?
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if max_re > -MARGIN {
        return None;
    }
    random_road::figures(
        &cl,
        &t.plant_vehicle(),
        &RoadModel::of(&t.road),
        &CostWeights::of(&t.lqr),
        "pid",
    )
    .ok()
    .map(|f| f.lqr_cost)
}

/// What `sprung tune-pid` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneResult {
    /// The tuned gains, in the `pid` config schema (N and the enabled flags as given).
    pub pid: PidConfig,
    pub j_passive: f64,
    /// `None` when the current PID is not stable.
    pub j_pid_current: Option<f64>,
    pub j_pid_tuned: f64,
    pub j_lqr: f64,
    pub j_bound: f64,
    /// Cost evaluations the search used.
    pub evaluations: usize,
}

/// One Nelder–Mead run over the terms `active` of `start`.
#[derive(Debug, Clone)]
struct Run {
    start: Gains,
    active: Vec<usize>,
    nm: Option<NelderMead>,
}

/// A PID tuning in progress.
#[derive(Debug, Clone)]
pub struct Tuner {
    scenario: Scenario,
    /// The searchable terms (those of the enabled loops).
    terms: Vec<usize>,
    queue: VecDeque<Run>,
    current: Option<Run>,
    best: Option<(Gains, f64)>,
    /// The best at the start of this round of structure changes.
    round_best: f64,
    pub evaluations: usize,
    /// Cost evaluations computed: the page's measure of the work done. A point an iteration evaluates
    /// twice, or one replayed after [`Tuner::step_within`] cut its iteration short, is computed once.
    pub computed: usize,
    /// The costs an iteration cut short had computed, by point.
    memo: Vec<(Vec<f64>, f64)>,
    finished: bool,
    /// The terms [`Tuner::prune_step`] has tried (0…6).
    pruned: usize,
}

/// The gains with the `active` terms at 10^x and every other term off.
fn to_gains(active: &[usize], x: &[f64]) -> Gains {
    let mut g = [0.0; 6];
    for (&i, &v) in active.iter().zip(x) {
        g[i] = crate::numeric::pow10(v);
    }
    g
}

impl Tuner {
    /// A tuning of `s`'s PID; nothing is computed yet. Fails when no loop is enabled.
    pub fn new(s: &Scenario) -> Result<Tuner> {
        s.validate()?;
        let mut terms = Vec::new();
        if s.pid.body.enabled {
            terms.extend([0, 1, 2]);
        }
        if s.pid.travel.enabled {
            terms.extend([3, 4, 5]);
        }
        if terms.is_empty() {
            return Err(Error::Parse {
                field: "pid".into(),
                message:
                    "both loops are off (pid.body.enabled, pid.travel.enabled): nothing to tune"
                        .into(),
            });
        }
        // The cost must be defined before the search (an invalid weight, e.g. an output limit whose
        // weight overflows, would otherwise make every start infeasible): the LQR's design checks
        // the weights and is needed for the result anyway.
        lqr::design(&s.vehicle, &s.lqr)?;
        let mut t = Tuner {
            scenario: s.clone(),
            terms,
            queue: VecDeque::new(),
            current: None,
            best: None,
            round_best: f64::INFINITY,
            evaluations: 0,
            computed: 0,
            memo: Vec::new(),
            finished: false,
            pruned: 0,
        };
        // Each guess at three scales (a decade down, as given, a decade up): the cost's scale varies
        // with the weighting, and Nelder–Mead only refines locally.
        for start in STARTS {
            for scale in [1.0, 0.1, 10.0] {
                let mut g = [0.0; 6];
                for &i in &t.terms {
                    g[i] = start[i] * scale;
                }
                let active: Vec<usize> = t.terms.iter().copied().filter(|&i| g[i] > 0.0).collect();
                if !active.is_empty() {
                    t.queue.push_back(Run {
                        start: g,
                        active,
                        nm: None,
                    });
                }
            }
        }
        Ok(t)
    }

    fn offer(&mut self, g: Gains, j: f64) {
        if j.is_finite() && self.best.is_none_or(|(_, b)| j < b) {
            self.best = Some((g, j));
        }
    }

    /// The structure changes to try from the best point: each active term off, each inactive on.
    fn next_round(&mut self) {
        let Some((g, j)) = self.best else {
            self.finished = true;
            return;
        };
        if j >= self.round_best * (1.0 - 1e-9) {
            self.finished = true;
            return;
        }
        self.round_best = j;
        let active: Vec<usize> = self.terms.iter().copied().filter(|&i| g[i] > 0.0).collect();
        for &off in &active {
            let rest: Vec<usize> = active.iter().copied().filter(|&i| i != off).collect();
            if !rest.is_empty() {
                let mut start = g;
                start[off] = 0.0;
                self.queue.push_back(Run {
                    start,
                    active: rest,
                    nm: None,
                });
            }
        }
        for &on in self.terms.iter().filter(|i| g[**i] == 0.0) {
            for v in [0.1, 10.0, 1000.0] {
                let mut start = g;
                start[on] = v;
                let mut act = active.clone();
                act.push(on);
                crate::numeric::sort_by(&mut act, usize::cmp);
                self.queue.push_back(Run {
                    start,
                    active: act,
                    nm: None,
                });
            }
        }
    }

    /// Does a bounded amount of work (about `evaluations` cost evaluations). Returns true when done.
    pub fn step(&mut self, evaluations: usize) -> bool {
        let stop_at = self.evaluations + evaluations;
        while !self.finished && self.evaluations < stop_at {
            self.iterate(&mut || true);
        }
        self.finished
    }

    /// Works while `more()` says so, asked before each cost evaluation but the first: the page's
    /// frame, time-boxed to the evaluation. An iteration cut short is replayed by the next call from
    /// the evaluations it had computed, so the search takes the path, and gives the result, of
    /// [`Tuner::step`] to the bit, with the same [`Tuner::evaluations`]. Returns true when done.
    pub fn step_within(&mut self, mut more: impl FnMut() -> bool) -> bool {
        let mut first = true;
        let mut ask = || std::mem::take(&mut first) || more();
        while !self.finished && self.iterate(&mut ask) {}
        self.finished
    }

    /// One Nelder–Mead iteration or new simplex (or the next round of structure changes). Before each
    /// cost evaluation that the memo does not hold, `more()` is asked; when it says no, the iteration
    /// is suspended: nothing changes but the memo (and [`Tuner::computed`]), and the next call
    /// replays it. Returns false then.
    fn iterate(&mut self, more: &mut dyn FnMut() -> bool) -> bool {
        if self.evaluations >= MAX_EVALUATIONS {
            self.finished = true;
            return true;
        }
        let Some(mut run) = self.current.take().or_else(|| self.queue.pop_front()) else {
            self.next_round();
            return true;
        };
        let saved = run.clone();
        let active = run.active.clone();
        let (mut evals, mut suspended) = (0usize, false);
        let (scenario, memo, computed) = (&self.scenario, &mut self.memo, &mut self.computed);
        let mut f = |x: &[f64]| {
            evals += 1;
            if suspended {
                return f64::NAN;
            }
            // By bits, as the memos of `numeric::memo`: a point matches only itself.
            let same = |m: &Vec<f64>| {
                m.len() == x.len() && m.iter().zip(x).all(|(a, b)| a.to_bits() == b.to_bits())
            };
            if let Some((_, j)) = memo.iter().find(|(m, _)| same(m)) {
                return *j;
            }
            if !more() {
                suspended = true;
                return f64::NAN;
            }
            *computed += 1;
            let g = to_gains(&active, x);
            let j = pid_cost(scenario, &with_gains(&scenario.pid, &g)).unwrap_or(f64::INFINITY);
            memo.push((x.to_vec(), j));
            j
        };
        match run.nm.as_mut() {
            None => {
                let x0: Vec<f64> = active.iter().map(|&i| run.start[i].log10()).collect();
                // A start that is not stable with the margin is skipped.
                if f(&x0).is_finite() {
                    run.nm = Some(NelderMead::new(&x0, 0.5, 1e-10, &mut f));
                }
            }
            Some(nm) => nm.step(&mut f),
        }
        if suspended {
            self.current = Some(saved);
            return false;
        }
        self.memo.clear();
        self.evaluations += evals;
        let done = match &run.nm {
            None => true,
            Some(nm) => nm.is_done() || nm.evaluations >= MAX_PER_RUN,
        };
        if let Some(nm) = &run.nm {
            let (x, j) = nm.best();
            let g = to_gains(&active, x);
            self.offer(g, j);
        }
        if !done {
            self.current = Some(run);
        }
        true
    }

    /// Switches off every term whose removal does not raise J by more than 1e-9 relative (a gain that
    /// log space drove towards 0, which would otherwise keep a needless filter or integrator state).
    fn prune(&mut self) {
        while !self.prune_step() {}
    }

    /// One term of [`Tuner::prune`] (the terms in order, each tried on the result of the ones
    /// before): at most one cost evaluation. Returns whether pruning is complete. The page prunes one
    /// term per frame; the result is that of `prune`, to the bit.
    pub fn prune_step(&mut self) -> bool {
        let Some((mut g, mut j)) = self.best else {
            return true;
        };
        let Some(i) = (self.pruned..6).find(|&i| g[i] != 0.0) else {
            self.pruned = 6;
            return true;
        };
        self.pruned = i + 1;
        let mut t = g;
        t[i] = 0.0;
        self.evaluations += 1;
        self.computed += 1;
        if let Some(jt) = pid_cost(&self.scenario, &with_gains(&self.scenario.pid, &t)) {
            if jt <= j * (1.0 + 1e-9) {
                g = t;
                j = jt.min(j);
            }
        }
        self.best = Some((g, j));
        self.pruned == 6
    }

    /// The fraction of the evaluation budget used (1 when done).
    pub fn progress(&self) -> f64 {
        if self.finished {
            1.0
        } else {
            (self.evaluations as f64 / MAX_EVALUATIONS as f64).min(0.99)
        }
    }

    pub fn is_done(&self) -> bool {
        self.finished
    }

    /// The tuned PID config so far (`None` until a stable point is found).
    pub fn best(&self) -> Option<(PidConfig, f64)> {
        self.best
            .map(|(g, j)| (with_gains(&self.scenario.pid, &g), j))
    }

    /// Runs to the end and prunes: the tuned PID config and its J, exactly those of [`Tuner::finish`]
    /// (`None` when no stable start was found). The page uses it: the other costs it already has.
    pub fn tuned(&mut self) -> Option<(PidConfig, f64)> {
        while !self.step(usize::MAX / 2) {}
        self.prune();
        self.best()
    }

    /// Runs to the end and returns the result with the other controllers' costs and the bound.
    pub fn finish(mut self) -> Result<TuneResult> {
        let (pid, j_pid_tuned) = self.tuned().ok_or_else(|| Error::Numerical {
            what: "tune-pid".into(),
            reason: format!(
                "no stable start with every pole at real part ≤ −{MARGIN} s⁻¹ was found"
            ),
        })?;
        let s = &self.scenario;
        let figures = random_road::assess(s, &lqr::design(&s.vehicle, &s.lqr)?);
        let [passive, _, lqr] = &figures;
        let j = |f: &Result<random_road::RoadFigures>| {
            f.as_ref().map(|f| f.lqr_cost).map_err(Clone::clone)
        };
        Ok(TuneResult {
            pid,
            j_passive: j(passive)?,
            j_pid_current: pid_cost_any(s),
            j_pid_tuned,
            j_lqr: j(lqr)?,
            j_bound: j_bound(s)?,
            evaluations: self.evaluations,
        })
    }
}

/// The current PID's cost with no margin (any stable loop), `None` when it is not stable.
fn pid_cost_any(s: &Scenario) -> Option<f64> {
    let cl = closed_loop::build(s, Suspension::Pid, &[0.0; 4]);
    random_road::figures(
        &cl,
        &s.plant_vehicle(),
        &RoadModel::of(&s.road),
        &CostWeights::of(&s.lqr),
        "pid",
    )
    .ok()
    .map(|f| f.lqr_cost)
}

/// Tunes the PID of `s` to the end (`sprung tune-pid`).
pub fn tune(s: &Scenario) -> Result<TuneResult> {
    Tuner::new(s)?.finish()
}
