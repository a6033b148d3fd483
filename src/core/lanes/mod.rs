//! The simulation, and the moments of its Wk-weighted body acceleration, in one pass, four rows at a
//! time (native x86-64 with AVX2); and, for the wasm build, the scalar loops in pairs of rows
//! ([`pairs`]).
//!
//! [`Discrete::run`] and [`WkFilter::each`] sum each row term after term, in a fixed order. Here the
//! rows are held in lanes of four, column by column: term j of four rows is one vector multiply and
//! one vector add, in the same order as the scalar loops (the filter's sums start from their first
//! term, not from 0.0, which changes only the sign of a zero that the flush or the moments erase:
//! `WkState::step`). A multiply and an add are never fused, so the results have the same bits (the
//! tests compare every bit). The Wk filter rides in the same pass: its step from sample k − 1 to k
//! is taken as soon as the body acceleration at k is out, so that its dependency chain overlaps the
//! simulation's, and the weighted signal is never stored.
//!
//! Steps from rest over a road of +0.0 (before a bump) repeat the first step's rows, bit for bit,
//! and are not computed. Where the road is known to be +0.0 from some sample on (after a bump,
//! [`RoadSamples::flat_from`]), a run without traces takes +0.0 there and leaves those samples'
//! memory unread: a long run's first touch of it would cost more than the steps.
//!
//! A run without traces (`sprung metrics`, [`JobState::figures`]) stores none of the five signals:
//! the pass keeps, per block of samples, the least and the largest value of the paper's outputs and
//! the state at the block's start, and [`blocks`] finds the step figures in them, re-simulating a
//! block only where its summary allows a hit; the tyre deflection is kept for the tyre load.
//!
//! Only with AVX2 (detected at run time), for the orders that [`Discrete::run`] specialises (5 to 9) and
//! for the filter of [`crate::core::comfort::wk_state_space`]; anything else takes the scalar loops
//! ([`run`] returns `None`). In the wasm build [`run`] always returns `None`, and [`Discrete::run`]
//! and [`WkFilter::each`] take [`pairs`] (simd128's two lanes, with the scalar loops' bits) where it
//! applies, the generic scalar loops elsewhere.

use crate::core::comfort::{Comfort, Moments, WkFilter};
use crate::core::metrics::StepMetrics;
use crate::core::road::RoadSamples;
use crate::core::scenario::Scenario;
use crate::core::simulate::{Discrete, Trace};

/// What a job of the engine keeps of this pass: per suspension the weighted moments it left for the
/// comfort figures and, in a run without traces ([`crate::core::analysis::Analysis::figures`]), the
/// buffers that the next suspension is simulated into. Empty in a build without the pass (wasm),
/// where every method is a constant.
#[derive(Debug, Clone, Default)]
pub(crate) struct JobState {
    #[cfg(target_arch = "x86_64")]
    moments: [Option<Moments>; 3],
    #[cfg(target_arch = "x86_64")]
    lean: bool,
    #[cfg(target_arch = "x86_64")]
    spare: Trace,
    /// The buffers of [`JobState::figures`].
    #[cfg(target_arch = "x86_64")]
    scratch: avx::Scratch,
    /// Per suspension, the figures [`JobState::figures`] found without its trace.
    #[cfg(target_arch = "x86_64")]
    without_trace: [Option<WithoutTrace>; 3],
}

/// The step figures of [`crate::core::Output::PAPER`] and the comfort figures of a suspension run
/// without its trace.
pub(crate) type WithoutTrace = ([StepMetrics; 3], Comfort);

impl JobState {
    /// The state of a job; `lean` for a run without traces, in which each suspension's buffers go to
    /// the next and [`JobState::figures`] applies.
    pub(crate) fn new(lean: bool) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            JobState {
                lean,
                ..JobState::default()
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = lean;
            JobState::default()
        }
    }

    /// Whether this is a run without traces (never in a build without the pass, the wasm's).
    #[inline(always)]
    pub(crate) fn lean(&self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self.lean
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// Simulates suspension `i` with the pass, keeping its weighted moments from sample `from()` on;
    /// `None` where the pass does not apply.
    #[inline(always)]
    pub(crate) fn simulate(
        &mut self,
        i: usize,
        d: &Discrete,
        wk: &WkFilter,
        zr: &[f64],
        from: impl FnOnce() -> usize,
    ) -> Option<Trace> {
        #[cfg(target_arch = "x86_64")]
        {
            let moments = run_into(d, Some(wk), zr, from(), &mut self.spare)?;
            self.moments[i] = moments;
            Some(std::mem::take(&mut self.spare))
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = (i, d, wk, zr, from);
            None
        }
    }

    /// In a run without traces, finds the step figures of [`crate::core::Output::PAPER`] and the
    /// comfort figures of suspension `i`, the loop `d` of `s`, without its trace, and keeps them for
    /// [`JobState::take_figures`]: the simulation's pass keeps summaries of blocks of samples
    /// ([`blocks`]), and the step figures are found in them, re-simulating the few blocks they
    /// point to. Returns whether it did: not where the pass does not apply (no AVX2, an order it
    /// does not specialise, an empty road), nor where the weighted moments are not finite (the
    /// trace gives them then). Never in a build without the pass (wasm).
    #[inline(always)]
    pub(crate) fn figures(
        &mut self,
        i: usize,
        s: &Scenario,
        d: &Discrete,
        wk: &WkFilter,
        zr: &RoadSamples,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self.without_trace[i] = self.lean.then(|| self.figures_of(s, d, wk, zr)).flatten();
            self.without_trace[i].is_some()
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = (i, s, d, wk, zr);
            false
        }
    }

    /// Whether suspension `i` was run without its trace ([`JobState::figures`]).
    #[inline(always)]
    pub(crate) fn without_trace(&self, i: usize) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self.without_trace[i].is_some()
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = i;
            false
        }
    }

    /// The figures [`JobState::figures`] found for suspension `i`.
    #[inline(always)]
    pub(crate) fn take_figures(&mut self, i: usize) -> Option<WithoutTrace> {
        #[cfg(target_arch = "x86_64")]
        {
            self.without_trace[i].take()
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = i;
            None
        }
    }

    /// The work of [`JobState::figures`].
    #[cfg(target_arch = "x86_64")]
    fn figures_of(
        &mut self,
        s: &Scenario,
        d: &Discrete,
        wk: &WkFilter,
        zr: &RoadSamples,
    ) -> Option<WithoutTrace> {
        let dt = s.dt;
        let time = move |k: usize| crate::core::road::sample_time(k, dt);
        let from = crate::core::metrics::index_before_by(zr.len(), time, s.road.start);
        let scratch = &mut self.scratch;
        let plant = s.plant_vehicle();
        let tyre = (plant.tyre_stiffness, plant.tyre_damping);
        let window = avx::Window {
            from,
            flat_from: zr.flat_from(),
            time: &time,
            band: s.settling_band,
            tyre,
        };
        let lean = avx::figures(d, wk, zr, &window, scratch)?;
        let comfort = crate::core::comfort::assess_lean(
            &scratch.tyre_defl,
            lean.working_space,
            &plant,
            from,
            dt,
            &lean.moments,
            lean.force_sum,
        )?;
        Some((lean.metrics, comfort))
    }

    /// The moments that [`JobState::simulate`] left for suspension `i`.
    #[inline(always)]
    pub(crate) fn take_moments(&mut self, i: usize) -> Option<Moments> {
        #[cfg(target_arch = "x86_64")]
        {
            self.moments[i].take()
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = i;
            None
        }
    }

    /// A suspension's trace once its figures are done: in a run without traces its buffers are kept
    /// for the next suspension and an empty trace is returned; otherwise the trace itself.
    #[inline(always)]
    pub(crate) fn recycle(&mut self, trace: std::sync::Arc<Trace>) -> std::sync::Arc<Trace> {
        #[cfg(target_arch = "x86_64")]
        if self.lean {
            self.spare = std::sync::Arc::try_unwrap(trace).unwrap_or_default();
            return std::sync::Arc::new(Trace::default());
        }
        trace
    }
}

/// The result of [`run`]: the trace, and the weighted moments when a filter was given.
pub(crate) type Pass = (Trace, Option<Moments>);

/// Simulates `d` over the road samples `zr` (as [`Discrete::run`]) and, with `wk`, takes the moments
/// of the weighted body acceleration over the samples from index `from` on (as
/// [`crate::core::comfort::assess`] does); `None` where this pass does not apply (see the module docs).
pub(crate) fn run(d: &Discrete, wk: Option<&WkFilter>, zr: &[f64], from: usize) -> Option<Pass> {
    let mut trace = Trace::default();
    let moments = run_into(d, wk, zr, from, &mut trace)?;
    Some((trace, moments))
}

/// [`run`] into the signals of `trace`, which are overwritten, reusing their memory: no allocation
/// when each already has room for `zr.len()` samples. Returns the moments (`Some` with a filter), or
/// `None` where this pass does not apply (and `trace` is left as it was).
#[inline(always)]
pub(crate) fn run_into(
    d: &Discrete,
    wk: Option<&WkFilter>,
    zr: &[f64],
    from: usize,
    trace: &mut Trace,
) -> Option<Option<Moments>> {
    #[cfg(target_arch = "x86_64")]
    {
        avx::run(d, wk, zr, from, trace)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (d, wk, zr, from, trace);
        None
    }
}

#[cfg(target_arch = "x86_64")]
mod avx;
#[cfg(target_arch = "x86_64")]
mod blocks;
#[cfg(target_arch = "x86_64")]
mod huge;
#[cfg(any(target_arch = "wasm32", test))]
pub(crate) mod pairs;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::comfort::weighted_moments;
    use crate::core::scenario::{Preset, RoadKind, Scenario};
    use crate::core::simulate::tests::{bits, discretes};
    use crate::core::{road, Output};

    fn avx2() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx2")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// The pass against the scalar loops: every bit of the trace, and of the weighted moments from
    /// several first samples, including none.
    fn check(d: &Discrete, wk: &WkFilter, zr: &[f64], what: &str) {
        let Some((trace, moments)) = run(d, Some(wk), zr, 0) else {
            assert!(
                !avx2() || !(5..=9).contains(&d.n),
                "{what}: no pass on AVX2"
            );
            return;
        };
        assert!(moments.is_some(), "{what}");
        let scalar = d.run_scalar(zr);
        assert_eq!(bits(&trace), bits(&scalar), "{what}: trace");
        let accel = scalar.get(Output::BodyAccel);
        let mut reused = Trace::default();
        for from in [
            0,
            1,
            zr.len() / 3,
            zr.len().saturating_sub(1),
            zr.len(),
            zr.len() + 5,
        ] {
            let m = run_into(d, Some(wk), zr, from, &mut reused).expect("the pass applies");
            assert_eq!(bits(&reused), bits(&scalar), "{what}: reused buffers");
            let want = weighted_moments(wk, accel, from);
            let got = m.expect("moments");
            assert_eq!(
                format!("{got:?}"),
                format!("{want:?}"),
                "{what}, from {from}"
            );
            assert_eq!(got, want, "{what}, from {from}");
        }
        // Without a filter: the trace alone.
        let (plain, none) = run(d, None, zr, 0).expect("the pass applies");
        assert!(none.is_none());
        assert_eq!(bits(&plain), bits(&scalar), "{what}: without the filter");
    }

    #[test]
    fn the_pass_gives_the_bits_of_the_scalar_loops_for_every_preset() {
        for p in Preset::ALL {
            let s = p.scenario();
            let zr = road::samples(&s);
            let wk = WkFilter::new(s.dt).expect("dt");
            for d in discretes(&s) {
                check(&d, &wk, &zr, &format!("{p:?}, order {}", d.n));
            }
        }
    }

    /// A run without traces gives what the trace gives, to the bit: the step figures of the paper's
    /// outputs, the working space, the tyre deflection and the weighted moments, for every preset
    /// and every order, from several first samples and with several bands.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_figures_without_a_trace_are_those_of_the_trace() {
        use crate::core::comfort::spring_force;
        use crate::core::metrics::{max_abs, step_metrics};
        let mut cases: Vec<Scenario> = Preset::ALL.iter().map(|p| p.scenario()).collect();
        for (travel_kd, travel_ki, dt, kind) in [
            (1e3, 1.27e4, 2e-3, RoadKind::Step),
            (1e3, 1.27e4, 1e-3, RoadKind::Bump),
            (0.0, 1.27e4, 1e-2, RoadKind::Bump),
            (1e3, 0.0, 1e-4, RoadKind::Iso8608),
        ] {
            let mut s = Scenario {
                dt,
                duration: 2.0,
                ..Scenario::default()
            };
            s.road.kind = kind;
            s.pid.travel.kd = travel_kd;
            s.pid.travel.ki = travel_ki;
            cases.push(s);
        }
        let mut seen = 0;
        // One set of buffers for every run, as in a job.
        let mut scratch = avx::Scratch::default();
        // The orders run on a road that ends flat.
        let mut flat = std::collections::BTreeSet::new();
        for s in &cases {
            // Natively, a bump's samples are +0.0 from `flat_from` on, which the pass does not read.
            let zr = road::shared_samples(s);
            let wk = WkFilter::new(s.dt).expect("dt");
            let dt = s.dt;
            let t: Vec<f64> = (0..zr.len()).map(|k| road::sample_time(k, dt)).collect();
            for d in discretes(s) {
                if zr.flat_from() < zr.len() {
                    flat.insert(d.n);
                }
                let scalar = d.run_scalar(&zr);
                for from in [0, 1, zr.len() / 3, zr.len() - 64, zr.len() - 1] {
                    for band in [0.02, 0.0] {
                        let time = |k| road::sample_time(k, dt);
                        let tyre = [(s.vehicle.tyre_stiffness, 0.0), (2e5, -35.0)][from % 2];
                        let window = avx::Window {
                            from,
                            flat_from: zr.flat_from(),
                            time: &time,
                            band,
                            tyre,
                        };
                        let lean = avx::figures(&d, &wk, &zr, &window, &mut scratch);
                        let Some(lean) = lean else {
                            assert!(!avx2(), "no figures on AVX2, order {}", d.n);
                            continue;
                        };
                        seen += 1;
                        let t0 = t[from] + 0.5 * dt;
                        for (o, got) in Output::PAPER.iter().zip(&lean.metrics) {
                            let want = step_metrics(&t, scalar.get(*o), t0, band);
                            assert_eq!(format!("{got:?}"), format!("{want:?}"), "{o:?}, {from}");
                            assert_eq!(got.peak.to_bits(), want.peak.to_bits());
                        }
                        let travel = max_abs(scalar.get(Output::Travel));
                        assert_eq!(lean.working_space.to_bits(), travel.to_bits());
                        let x3 = scalar.get(Output::TyreDefl);
                        let got = &scratch.tyre_defl;
                        assert!(got.iter().zip(x3).all(|(a, b)| a.to_bits() == b.to_bits()));
                        assert_eq!(got.len(), x3.len());
                        // The tyre load's first sum, as `Iterator::sum` takes it.
                        let forces = x3[from..].iter().map(|x| spring_force(tyre, *x));
                        let want = forces.sum::<f64>();
                        assert_eq!(lean.force_sum.to_bits(), want.to_bits(), "{from}");
                        let accel = scalar.get(Output::BodyAccel);
                        assert_eq!(lean.moments, weighted_moments(&wk, accel, from));
                    }
                }
                // A first sample beyond the last (which `index_before_by` never gives) has no figures.
                let beyond = avx::Window {
                    from: zr.len(),
                    flat_from: zr.len(),
                    time: &|k| k as f64,
                    band: 0.02,
                    tyre: (1.0, 0.0),
                };
                let none = avx::figures(&d, &wk, &zr, &beyond, &mut scratch);
                assert!(none.is_none());
            }
        }
        assert!(seen > 0 || !avx2());
        // Orders 5 and 9: one and two lane groups of state rows.
        assert!(flat.contains(&5) && flat.contains(&9), "{flat:?}");
    }

    #[test]
    fn the_pass_gives_the_bits_of_the_scalar_loops_for_every_order() {
        // PID loops with 0 to 4 controller states: orders 5 to 9 (see `simulate`'s tests); a fine
        // and a coarse step, a step road (never at rest) and the paper's bump (at rest at the end of
        // 60 s, through the flush).
        let mut seen = Vec::new();
        for (body_kd, travel_kd, travel_ki, dt, kind, duration) in [
            (0.0, 0.0, 0.0, 1e-3, RoadKind::Bump, 5.0),
            (3.8e6, 0.0, 0.0, 1e-4, RoadKind::Step, 1.0),
            (3.8e6, 0.0, 1.27e4, 1e-2, RoadKind::Bump, 60.0),
            (3.8e6, 1e3, 1.27e4, 2e-3, RoadKind::Step, 5.0),
        ] {
            let mut s = Scenario {
                dt,
                duration,
                ..Scenario::default()
            };
            s.road.kind = kind;
            s.pid.body.kd = body_kd;
            s.pid.travel.kd = travel_kd;
            s.pid.travel.ki = travel_ki;
            let zr = road::samples(&s);
            let wk = WkFilter::new(dt).expect("dt");
            for d in discretes(&s) {
                seen.push(d.n);
                check(&d, &wk, &zr, &format!("order {}, dt {dt}, {kind:?}", d.n));
            }
        }
        for n in 5..=9 {
            assert!(seen.contains(&n), "order {n} not covered: {seen:?}");
        }
    }

    #[test]
    fn a_huge_or_empty_road_gives_the_scalar_results() {
        let s = Scenario::default();
        let wk = WkFilter::new(s.dt).expect("dt");
        let huge: Vec<f64> = road::samples(&s).iter().map(|z| z * 1e150).collect();
        for d in discretes(&s) {
            // y² overflows: the moments are not finite, and the comfort figures recompute them.
            check(&d, &wk, &huge, &format!("huge, order {}", d.n));
            check(&d, &wk, &[], &format!("empty, order {}", d.n));
            check(&d, &wk, &[0.3], &format!("one sample, order {}", d.n));
            // Quiet steps (a road of +0.0 from rest) end at a -0.0, a subnormal or the last sample.
            for lead in [-0.0, 5e-324, 0.0] {
                let mut zr = road::samples(&s);
                zr[..700].fill(0.0);
                zr[650] = lead;
                check(&d, &wk, &zr, &format!("lead {lead:e}, order {}", d.n));
                check(&d, &wk, &[0.0; 40], &format!("all +0.0, order {}", d.n));
                check(
                    &d,
                    &wk,
                    &[-0.0, 0.0, 0.0],
                    &format!("-0.0 first, order {}", d.n),
                );
            }
        }
    }

    /// An order-5 loop whose body acceleration is the road itself (travel half of it, body
    /// displacement −2 times it), so that the filter and the figures see any input.
    fn echo_loop(dt: f64) -> Discrete {
        let mut c = vec![0.0; 25];
        c[Output::BodyAccel.index() * 5 + 4] = 1.0;
        c[Output::Travel.index() * 5 + 4] = 0.5;
        c[Output::BodyDisp.index() * 5 + 4] = -2.0;
        let mut phi = vec![0.0; 25];
        for i in 0..5 {
            phi[i * 5 + i] = 0.9;
        }
        Discrete {
            n: 5,
            phi,
            gamma: vec![0.0; 5],
            c,
            dt,
        }
    }

    /// Zeros of both signs and subnormals into the filter, through the echo loop with the body
    /// acceleration's other coefficients −0.0 (so that a road of −0.0 reaches the filter as −0.0:
    /// −0.0 + (−0.0)·(+0.0) stays −0.0). The filter's sums start from their first term, not from 0.0
    /// as the scalar loop's do (`WkState::step`), and can differ from those in the sign of a zero:
    /// the flush and the moments erase it, and every bit of the trace and of the moments is the
    /// scalar loops'.
    #[test]
    fn signed_zeros_and_subnormals_give_the_moments_of_the_scalar_loop() {
        let dt = 1e-3;
        let mut d = echo_loop(dt);
        for j in 0..4 {
            d.c[Output::BodyAccel.index() * 5 + j] = -0.0;
        }
        let wk = WkFilter::new(dt).expect("dt");
        let values = [
            -0.0,
            0.0,
            5e-324,
            -5e-324,
            1e-300,
            -1e-300,
            f64::MIN_POSITIVE,
            0.25,
        ];
        let negative_zeros = |zr: &[f64]| {
            let trace = d.run_scalar(zr);
            let accel = trace.get(Output::BodyAccel);
            accel
                .iter()
                .filter(|a| a.to_bits() == (-0.0f64).to_bits())
                .count()
        };
        let mut rng = crate::numeric::rng::Rng::new(5);
        let mut seen = 0;
        for case in 0..40 {
            let len = [3, 17, 200, 1000][case % 4];
            let zr: Vec<f64> = (0..len)
                .map(|_| values[(rng.uniform_open0() * 8.0) as usize % 8])
                .collect();
            check(&d, &wk, &zr, &format!("zeros and subnormals, case {case}"));
            seen += negative_zeros(&zr);
        }
        assert!(seen > 100, "the filter saw {seen} inputs of -0.0");
        check(&d, &wk, &[-0.0; 50], "all -0.0");
        assert_eq!(negative_zeros(&[-0.0; 50]), 50);
        let mut zr = vec![-0.0; 300];
        zr[100] = -5e-324;
        zr[200] = 0.25;
        check(&d, &wk, &zr, "-0.0, a subnormal, then a step");
    }

    /// Road `case` of the hostile ones: huge values, ±∞, NaN, a tail of zeros, lengths 1 to 333.
    fn hostile_road(rng: &mut crate::numeric::rng::Rng, case: usize) -> Vec<f64> {
        let len = [1, 2, 5, 40, 333][case % 5];
        (0..len)
            .map(|k| {
                let u = rng.uniform_open0() - 0.5;
                match (case / 5) % 6 {
                    0 => u,
                    1 => u * 1e300,
                    2 if k == len / 2 => f64::INFINITY,
                    3 if k % 7 == 2 => f64::NAN,
                    4 if k > len / 3 => 0.0,
                    5 => u * f64::MAX,
                    _ => u,
                }
            })
            .collect()
    }

    #[test]
    fn any_body_acceleration_gives_the_comfort_figures_of_the_trace() {
        use crate::core::comfort::{assess, assess_with};
        use crate::core::scenario::Vehicle;
        let dt = 1e-3;
        let d = echo_loop(dt);
        let wk = WkFilter::new(dt).expect("dt");
        let plant = Vehicle::default();
        let mut rng = crate::numeric::rng::Rng::new(11);
        for case in 0..60 {
            let zr = hostile_road(&mut rng, case);
            let t: Vec<f64> = (0..zr.len()).map(|k| k as f64 * dt).collect();
            for start in [0.0, 0.0105, 1.0] {
                let from = crate::core::metrics::index_before(&t, start);
                let (trace, moments) = run(&d, Some(&wk), &zr, from).expect("the pass applies");
                let got = assess_with(&t, &trace, &plant, start, &wk, moments);
                let want = assess(&t, &d.run_scalar(&zr), &plant, start, &wk);
                assert_eq!(format!("{got:?}"), format!("{want:?}"), "case {case}");
            }
        }
    }

    /// The figures without a trace through the pass itself (its least and largest values in
    /// lanes) for outputs that are huge, infinite or NaN, against those of the trace.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_figures_without_a_trace_hold_for_any_output() {
        use crate::core::metrics::{max_abs, step_metrics};
        let dt = 1e-3;
        let d = echo_loop(dt);
        let wk = WkFilter::new(dt).expect("dt");
        let mut scratch = avx::Scratch::default();
        let mut rng = crate::numeric::rng::Rng::new(12);
        let mut seen = 0;
        for case in 0..120 {
            let zr = hostile_road(&mut rng, case);
            let t: Vec<f64> = (0..zr.len()).map(|k| k as f64 * dt).collect();
            let scalar = d.run_scalar(&zr);
            for start in [0.0, 0.0105, 1.0] {
                let from = crate::core::metrics::index_before(&t, start);
                for band in [0.02, 0.0] {
                    // The road is +0.0 after its last sample of other bits (and not read there).
                    let flat_from = zr
                        .iter()
                        .rposition(|z| z.to_bits() != 0)
                        .map_or(0, |i| i + 1);
                    let window = avx::Window {
                        from,
                        flat_from,
                        time: &|k| t[k],
                        band,
                        tyre: (1.0, 0.0),
                    };
                    let lean = avx::figures(&d, &wk, &zr, &window, &mut scratch);
                    let Some(lean) = lean else {
                        assert!(!avx2(), "case {case}: no figures on AVX2");
                        continue;
                    };
                    seen += 1;
                    for (o, got) in Output::PAPER.iter().zip(&lean.metrics) {
                        let want = step_metrics(&t, scalar.get(*o), start, band);
                        assert_eq!(
                            format!("{got:?}"),
                            format!("{want:?}"),
                            "case {case}, {o:?}"
                        );
                        assert_eq!(got.peak.to_bits(), want.peak.to_bits(), "case {case}");
                    }
                    let travel = max_abs(scalar.get(Output::Travel));
                    assert_eq!(
                        lean.working_space.to_bits(),
                        travel.to_bits(),
                        "case {case}"
                    );
                }
            }
        }
        assert!(seen > 0 || !avx2());
    }

    #[test]
    fn another_filter_or_order_takes_the_scalar_loops() {
        let s = Scenario::default();
        let zr = road::samples(&s);
        let d = &discretes(&s)[0];
        // A filter for another dt still has the cascade's pattern; a loop of the wrong size does not
        // apply.
        let broken = Discrete {
            phi: d.phi[1..].to_vec(),
            ..d.clone()
        };
        assert!(run(&broken, None, &zr, 0).is_none());
        let small = Discrete {
            n: 1,
            phi: vec![0.5],
            gamma: vec![1.0],
            c: vec![1.0; 5],
            dt: s.dt,
        };
        assert!(run(&small, None, &zr, 0).is_none());
    }
}
