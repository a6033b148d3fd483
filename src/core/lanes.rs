//! The simulation, and the moments of its Wk-weighted body acceleration, in one pass, four rows at a
//! time (native x86-64 with AVX2).
//!
//! [`Discrete::run`] and [`WkFilter::each`] sum each row term after term, in a fixed order. Here the
//! rows are held in lanes of four, column by column: term j of four rows is one vector multiply and
//! one vector add, in the same order as the scalar loops. A multiply and an add are never fused, so the
//! results have the same bits (the tests compare every bit). The Wk filter rides in the same pass: its
//! step from sample k − 1 to k is taken as soon as the body acceleration at k is out, so that its
//! dependency chain overlaps the simulation's, and the weighted signal is never stored.
//!
//! Only with AVX2 (detected at run time), for the orders that [`Discrete::run`] specialises (5 to 9) and
//! for the filter of [`crate::core::comfort::wk_state_space`]; anything else, and the wasm build, takes
//! the scalar loops ([`run`] returns `None`).

use crate::core::comfort::{Moments, WkFilter};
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
}

impl JobState {
    /// Runs without traces from now on: each suspension's buffers go to the next.
    pub(crate) fn set_lean(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            self.lean = true;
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
mod avx {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_andnot_pd, _mm256_castpd256_pd128, _mm256_cmp_pd,
        _mm256_extractf128_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd,
        _mm256_permute4x64_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm_cvtsd_f64, _mm_unpackhi_pd,
        _CMP_LT_OQ,
    };

    use crate::core::comfort::{Moments, WkFilter};
    use crate::core::simulate::{Discrete, Trace, REST_BELOW, TINY};
    use crate::core::Output;

    const L: usize = 4;

    /// A discretised loop of order `N` in `G` lanes of rows: the state rows but the road's
    /// (0 … N−2), then the five outputs; column j holds every row's coefficient of x[j].
    struct SimLanes<const N: usize, const G: usize> {
        cols: [[[f64; L]; G]; N],
        /// Γ in the state rows, 0 in the outputs'.
        gamma: [[f64; L]; G],
        /// Per lane group, the state rows' lanes as the bits of a movemask.
        state_bits: [i32; G],
        inv_dt: f64,
    }

    impl<const N: usize, const G: usize> SimLanes<N, G> {
        fn new(d: &Discrete) -> Option<Self> {
            let sizes = d.phi.len() == N * N && d.gamma.len() == N && d.c.len() == 5 * N;
            if d.n != N || !sizes || N + 4 > G * L {
                return None;
            }
            let mut cols = [[[0.0; L]; G]; N];
            for (j, col) in cols.iter_mut().enumerate() {
                for r in 0..N + 4 {
                    col[r / L][r % L] = if r + 1 < N {
                        d.phi[r * N + j]
                    } else {
                        d.c[(r + 1 - N) * N + j]
                    };
                }
            }
            let mut gamma = [[0.0; L]; G];
            let mut state_bits = [0; G];
            for r in 0..N - 1 {
                gamma[r / L][r % L] = d.gamma[r];
                state_bits[r / L] |= 1 << (r % L);
            }
            Some(SimLanes {
                cols,
                gamma,
                state_bits,
                inv_dt: 1.0 / d.dt,
            })
        }
    }

    /// The Wk cascade (8 states and the input state) in two lanes of rows; column 8 is the input
    /// state's.
    struct WkLanes {
        cols: [[[f64; L]; 2]; 9],
        gamma: [[f64; L]; 2],
        /// The output row's coefficients of rows 4–7 (rows 0–3 have none), and of the input state.
        c_hi: [f64; L],
        c_input: f64,
        inv_dt: f64,
    }

    impl WkLanes {
        fn new(wk: &WkFilter) -> Option<WkLanes> {
            let (phi, gamma, c) = wk.cascade()?;
            let mut lanes = WkLanes {
                cols: [[[0.0; L]; 2]; 9],
                gamma: [[0.0; L]; 2],
                c_hi: [0.0; L],
                c_input: c[8],
                inv_dt: 1.0 / wk.dt(),
            };
            for (j, col) in lanes.cols.iter_mut().enumerate() {
                for r in 0..8 {
                    col[r / L][r % L] = phi[r * 9 + j];
                }
            }
            for (r, g) in gamma[..8].iter().enumerate() {
                lanes.gamma[r / L][r % L] = *g;
            }
            lanes.c_hi.copy_from_slice(&c[4..8]);
            Some(lanes)
        }
    }

    /// The lanes of `a` whose magnitude is below `limit`, as a mask.
    #[inline(always)]
    unsafe fn below(a: __m256d, limit: __m256d) -> __m256d {
        let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
        _mm256_cmp_pd::<_CMP_LT_OQ>(abs, limit)
    }

    /// Lane `l` of `v` in every lane.
    #[inline(always)]
    unsafe fn spread(v: __m256d, l: usize) -> __m256d {
        match l {
            0 => _mm256_permute4x64_pd::<0x00>(v),
            1 => _mm256_permute4x64_pd::<0x55>(v),
            2 => _mm256_permute4x64_pd::<0xAA>(v),
            _ => _mm256_permute4x64_pd::<0xFF>(v),
        }
    }

    /// Lane `l` of `v`.
    #[inline(always)]
    unsafe fn get(v: __m256d, l: usize) -> f64 {
        let half = if l < 2 {
            _mm256_castpd256_pd128(v)
        } else {
            _mm256_extractf128_pd::<1>(v)
        };
        if l % 2 == 0 {
            _mm_cvtsd_f64(half)
        } else {
            _mm_cvtsd_f64(_mm_unpackhi_pd(half, half))
        }
    }

    #[inline(always)]
    unsafe fn load(p: &[f64; L]) -> __m256d {
        _mm256_loadu_pd(p.as_ptr())
    }

    /// The filter's state: rows 0–3 and 4–7, and the input state.
    struct WkState {
        lo: __m256d,
        hi: __m256d,
        input: f64,
    }

    impl WkState {
        /// The weighted output: Σ c[j]·w[j] over j = 4 … 7 from 0.0, then the input's term (as
        /// `WkFilter::each`).
        #[inline(always)]
        unsafe fn output(&self, f: &WkLanes) -> f64 {
            let terms = _mm256_mul_pd(load(&f.c_hi), self.hi);
            let mut y = 0.0;
            for l in 0..L {
                y += get(terms, l);
            }
            y + f.c_input * self.input
        }

        /// One step from input `u0` to `u1`. Each row sums its terms from 0.0 over the columns in
        /// order, then the input state's and the slope's, and a value below 1e-285 is flushed (as
        /// `WkFilter::each`). Rows 0–3 end by column 4, and the columns they would skip hold exact
        /// zeros, whose terms (zeros) change no bit of a finite sum.
        #[inline(always)]
        unsafe fn step(&mut self, f: &WkLanes, u0: f64, u1: f64) {
            let v = _mm256_set1_pd((u1 - u0) * f.inv_dt);
            let mut lo = _mm256_setzero_pd();
            let mut hi = _mm256_setzero_pd();
            for j in 0..4 {
                let b = spread(self.lo, j);
                lo = _mm256_add_pd(lo, _mm256_mul_pd(load(&f.cols[j][0]), b));
                hi = _mm256_add_pd(hi, _mm256_mul_pd(load(&f.cols[j][1]), b));
            }
            for j in 4..8 {
                let b = spread(self.hi, j - 4);
                hi = _mm256_add_pd(hi, _mm256_mul_pd(load(&f.cols[j][1]), b));
            }
            let b = _mm256_set1_pd(self.input);
            let tiny = _mm256_set1_pd(TINY);
            let mut rows = [lo, hi];
            for (g, a) in rows.iter_mut().enumerate() {
                let with_input = _mm256_add_pd(*a, _mm256_mul_pd(load(&f.cols[8][g]), b));
                let value = _mm256_add_pd(with_input, _mm256_mul_pd(load(&f.gamma[g]), v));
                *a = _mm256_andnot_pd(below(value, tiny), value);
            }
            [self.lo, self.hi] = rows;
            self.input = u1;
        }
    }

    /// The pass itself (see the module docs), compiled for AVX2; `wk` is `Some` when `WK`.
    ///
    /// Safety: the CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    unsafe fn pass<const N: usize, const G: usize, const WK: bool>(
        sim: &SimLanes<N, G>,
        wk: Option<&WkLanes>,
        zr: &[f64],
        from: usize,
        out: &mut [Vec<f64>; 5],
    ) -> Option<Moments> {
        let len = zr.len();
        for signal in out.iter_mut() {
            signal.clear();
            signal.reserve(len);
        }
        let mut moments = Moments::default();
        // The state rows but the road's, in lanes; the road state is the road sample itself.
        let mut x = [_mm256_setzero_pd(); G];
        let mut filter = WkState {
            lo: _mm256_setzero_pd(),
            hi: _mm256_setzero_pd(),
            input: 0.0,
        };
        let mut u_prev = 0.0;
        let accel = N - 1 + Output::BodyAccel.index();
        let (tiny, rest_below) = (_mm256_set1_pd(TINY), _mm256_set1_pd(REST_BELOW));
        for k in 0..len {
            // -0.0 is the identity of addition, as in `Iterator::sum`.
            let mut acc = [_mm256_set1_pd(-0.0); G];
            for j in 0..N {
                let b = if j + 1 < N {
                    spread(x[j / L], j % L)
                } else {
                    _mm256_set1_pd(zr[k])
                };
                for (a, p) in acc.iter_mut().zip(&sim.cols[j]) {
                    *a = _mm256_add_pd(*a, _mm256_mul_pd(load(p), b));
                }
            }
            for (o, signal) in out.iter_mut().enumerate() {
                let r = N - 1 + o;
                signal.spare_capacity_mut()[k].write(get(acc[r / L], r % L));
            }
            if let (true, Some(f)) = (WK, wk) {
                let u = get(acc[accel / L], accel % L);
                if k == 0 {
                    filter.input = u;
                } else {
                    filter.step(f, u_prev, u);
                }
                u_prev = u;
                if k >= from {
                    moments.add(filter.output(f));
                }
            }
            let Some(&z_next) = zr.get(k + 1) else {
                break;
            };
            // At rest (see `Discrete::run`): the road flat at zero and every state row below
            // REST_BELOW.
            let mut rest = zr[k] == 0.0 && z_next == 0.0;
            if rest {
                for (xg, bits) in x.iter().zip(&sim.state_bits) {
                    rest &= _mm256_movemask_pd(below(*xg, rest_below)) & bits == *bits;
                }
            }
            let v = _mm256_set1_pd((z_next - zr[k]) * sim.inv_dt);
            for ((xg, a), gamma) in x.iter_mut().zip(&acc).zip(&sim.gamma) {
                let next = _mm256_add_pd(*a, _mm256_mul_pd(load(gamma), v));
                *xg = if rest {
                    _mm256_setzero_pd()
                } else {
                    _mm256_andnot_pd(below(next, tiny), next)
                };
            }
        }
        for signal in out.iter_mut() {
            // Every sample 0 … len−1 was written above (the loop breaks after writing the last).
            signal.set_len(len);
        }
        WK.then_some(moments)
    }

    /// The pass for order `N` in `G` lane groups, if `d` and `wk` fit it.
    ///
    /// Safety: the CPU must have AVX2.
    unsafe fn go<const N: usize, const G: usize>(
        d: &Discrete,
        wk: Option<&WkFilter>,
        zr: &[f64],
        from: usize,
        trace: &mut Trace,
    ) -> Option<Option<Moments>> {
        let sim = SimLanes::<N, G>::new(d)?;
        let lanes = match wk {
            Some(f) => Some(WkLanes::new(f)?),
            None => None,
        };
        let out = &mut trace.signals;
        // SAFETY: the caller guarantees AVX2, the one feature `pass` enables.
        Some(unsafe {
            match &lanes {
                Some(f) => pass::<N, G, true>(&sim, Some(f), zr, from, out),
                None => pass::<N, G, false>(&sim, None, zr, from, out),
            }
        })
    }

    pub(super) fn run(
        d: &Discrete,
        wk: Option<&WkFilter>,
        zr: &[f64],
        from: usize,
        trace: &mut Trace,
    ) -> Option<Option<Moments>> {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return None;
        }
        // SAFETY: AVX2 was detected above.
        unsafe {
            match d.n {
                5 => go::<5, 3>(d, wk, zr, from, trace),
                6 => go::<6, 3>(d, wk, zr, from, trace),
                7 => go::<7, 3>(d, wk, zr, from, trace),
                8 => go::<8, 3>(d, wk, zr, from, trace),
                9 => go::<9, 4>(d, wk, zr, from, trace),
                _ => None,
            }
        }
    }
}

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
        }
    }

    #[test]
    fn any_body_acceleration_gives_the_comfort_figures_of_the_trace() {
        use crate::core::comfort::{assess, assess_with};
        use crate::core::scenario::Vehicle;
        // An order-5 loop whose body acceleration is the road itself, so that the filter sees any
        // input: huge values, ±∞, NaN, a tail of zeros.
        let mut c = vec![0.0; 25];
        c[Output::BodyAccel.index() * 5 + 4] = 1.0;
        c[Output::Travel.index() * 5 + 4] = 0.5;
        let mut phi = vec![0.0; 25];
        for i in 0..5 {
            phi[i * 5 + i] = 0.9;
        }
        let dt = 1e-3;
        let d = Discrete {
            n: 5,
            phi,
            gamma: vec![0.0; 5],
            c,
            dt,
        };
        let wk = WkFilter::new(dt).expect("dt");
        let plant = Vehicle::default();
        let mut rng = crate::numeric::rng::Rng::new(11);
        for case in 0..60 {
            let len = [1, 2, 5, 40, 333][case % 5];
            let zr: Vec<f64> = (0..len)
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
                .collect();
            let t: Vec<f64> = (0..len).map(|k| k as f64 * dt).collect();
            for start in [0.0, 0.0105, 1.0] {
                let from = crate::core::metrics::index_before(&t, start);
                let (trace, moments) = run(&d, Some(&wk), &zr, from).expect("the pass applies");
                let got = assess_with(&t, &trace, &plant, start, &wk, moments);
                let want = assess(&t, &d.run_scalar(&zr), &plant, start, &wk);
                assert_eq!(format!("{got:?}"), format!("{want:?}"), "case {case}");
            }
        }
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
