//! The pass compiled for AVX2 (see the parent module).

use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_andnot_pd, _mm256_castpd256_pd128, _mm256_cmp_pd,
    _mm256_extractf128_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd,
    _mm256_permute4x64_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd, _mm_cvtsd_f64,
    _mm_unpackhi_pd, _CMP_LT_OQ,
};

use crate::core::comfort::{Moments, WkFilter};
use crate::core::simulate::{Discrete, Trace, REST_BELOW, TINY};
use crate::core::Output;

const L: usize = 4;

/// A discretised loop of order `N` in `G` lanes of rows: the state rows but the road's
/// (0 … N−2), then the outputs (five, or the first four in a run without traces); column j holds
/// every row's coefficient of x[j].
struct SimLanes<const N: usize, const G: usize> {
    cols: [[[f64; L]; G]; N],
    /// Γ in the state rows, 0 in the outputs'.
    gamma: [[f64; L]; G],
    /// Per lane group, the state rows' lanes as the bits of a movemask.
    state_bits: [i32; G],
    inv_dt: f64,
}

/// The outputs a run without traces takes: all but the force (the last).
const LEAN_OUTPUTS: usize = 4;

/// The lane groups that hold the state rows (0 … N−2); those after hold outputs only.
const fn state_groups<const N: usize>() -> usize {
    (N - 2) / L + 1
}

impl<const N: usize, const G: usize> SimLanes<N, G> {
    /// The loop `d` with its first `outputs` outputs (5, or [`LEAN_OUTPUTS`] for a run without
    /// traces, which then fits in fewer lane groups).
    fn new(d: &Discrete, outputs: usize) -> Option<Self> {
        let sizes = d.phi.len() == N * N && d.gamma.len() == N && d.c.len() == 5 * N;
        if d.n != N || !sizes || outputs > 5 || N - 1 + outputs > G * L {
            return None;
        }
        let mut cols = [[[0.0; L]; G]; N];
        for (j, col) in cols.iter_mut().enumerate() {
            for r in 0..N - 1 + outputs {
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

/// The lanes of `v`.
#[inline(always)]
unsafe fn lanes_of(v: __m256d) -> [f64; L] {
    let mut out = [0.0; L];
    _mm256_storeu_pd(out.as_mut_ptr(), v);
    out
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
    /// The weighted output: Σ c[j]·w[j] over j = 4 … 7, then the input's term (as
    /// `WkFilter::each`, but from the first term rather than from 0.0: see [`WkState::step`]). It
    /// can differ from `each`'s only in the sign of a zero, which the moments never see (they take
    /// y², y⁴ and |y|).
    #[inline(always)]
    unsafe fn output(&self, f: &WkLanes) -> f64 {
        let terms = _mm256_mul_pd(load(&f.c_hi), self.hi);
        let mut y = get(terms, 0);
        for l in 1..L {
            y += get(terms, l);
        }
        y + f.c_input * self.input
    }

    /// One step from input `u0` to `u1`. Each row sums its terms over the columns in order, then
    /// the input state's and the slope's, and a value below 1e-285 is flushed (as
    /// `WkFilter::each`). Rows 0–3 end by column 4, and the columns they would skip hold exact
    /// zeros, whose terms (zeros) change no bit of a finite sum.
    ///
    /// `each` starts each sum from 0.0; here it starts from the first term, one addition fewer on
    /// the filter's loop-carried chain. 0.0 + t is t but for t = −0.0, so the two partial sums
    /// differ only in the sign of a zero, and only while every term so far is a zero. A row's value
    /// can then differ only as ±0, which the flush makes +0.0 in both: the state has the same bits.
    #[inline(always)]
    unsafe fn step(&mut self, f: &WkLanes, u0: f64, u1: f64) {
        let v = _mm256_set1_pd((u1 - u0) * f.inv_dt);
        let b = spread(self.lo, 0);
        let mut lo = _mm256_mul_pd(load(&f.cols[0][0]), b);
        let mut hi = _mm256_mul_pd(load(&f.cols[0][1]), b);
        for j in 1..4 {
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

/// What the pass does with each step: it is given the state at step k (before the step's rows are
/// formed) and the rows, the next state's before Γ and the outputs'.
trait Sink<const G: usize> {
    /// Safety: the CPU must have AVX2, and k must be below the number of samples the sink was
    /// made for.
    unsafe fn step(&mut self, k: usize, x: &[__m256d; G], rows: &[__m256d; G]);
}

/// The five outputs into the signals of a trace.
struct Signals<'a, const N: usize> {
    out: &'a mut [Vec<f64>; 5],
}

impl<'a, const N: usize> Signals<'a, N> {
    fn new(out: &'a mut [Vec<f64>; 5], len: usize) -> Self {
        for signal in out.iter_mut() {
            signal.clear();
            signal.reserve(len);
        }
        Signals { out }
    }

    /// Safety: every sample 0 … len−1 must have been written by `step`.
    unsafe fn finish(self, len: usize) {
        for signal in self.out.iter_mut() {
            signal.set_len(len);
        }
    }
}

impl<const N: usize, const G: usize> Sink<G> for Signals<'_, N> {
    #[inline(always)]
    unsafe fn step(&mut self, k: usize, _: &[__m256d; G], rows: &[__m256d; G]) {
        for (o, signal) in self.out.iter_mut().enumerate() {
            let r = N - 1 + o;
            signal.spare_capacity_mut()[k].write(get(rows[r / L], r % L));
        }
    }
}

/// The state of a pass: the loop's, the filter's and the moments so far.
struct Run<const G: usize> {
    x: [__m256d; G],
    filter: WkState,
    u_prev: f64,
    moments: Moments,
}

impl<const G: usize> Run<G> {
    /// Step k: its rows to the sink (and, with `WK`, the filter), then the next state. Returns the
    /// rows, and whether a next step exists.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    unsafe fn advance<const N: usize, const WK: bool, const FLAT: bool, S: Sink<G>>(
        &mut self,
        sim: &SimLanes<N, G>,
        wk: Option<&WkLanes>,
        zr: &[f64],
        from: usize,
        k: usize,
        sink: &mut S,
    ) -> ([__m256d; G], bool) {
        // `FLAT`: the road is +0.0 at k and after, and its samples are not read.
        let z = |i: usize| if FLAT { 0.0 } else { zr[i] };
        let x = &mut self.x;
        // -0.0 is the identity of addition, as in `Iterator::sum`.
        let mut acc = [_mm256_set1_pd(-0.0); G];
        for j in 0..N {
            let b = if j + 1 < N {
                spread(x[j / L], j % L)
            } else {
                _mm256_set1_pd(z(k))
            };
            for (a, p) in acc.iter_mut().zip(&sim.cols[j]) {
                *a = _mm256_add_pd(*a, _mm256_mul_pd(load(p), b));
            }
        }
        sink.step(k, x, &acc);
        if let (true, Some(f)) = (WK, wk) {
            let accel = N - 1 + Output::BodyAccel.index();
            let u = get(acc[accel / L], accel % L);
            if k == 0 {
                self.filter.input = u;
            } else {
                self.filter.step(f, self.u_prev, u);
            }
            self.u_prev = u;
            if k >= from {
                self.moments.add(self.filter.output(f));
            }
        }
        if k + 1 >= zr.len() {
            return (acc, false);
        }
        let (z_now, z_next) = (z(k), z(k + 1));
        // At rest (see `Discrete::run`): the road flat at zero and every state row below
        // REST_BELOW.
        let mut rest = z_now == 0.0 && z_next == 0.0;
        if rest {
            let rest_below = _mm256_set1_pd(REST_BELOW);
            for (xg, bits) in x.iter().zip(&sim.state_bits).take(state_groups::<N>()) {
                rest &= _mm256_movemask_pd(below(*xg, rest_below)) & bits == *bits;
            }
        }
        let v = _mm256_set1_pd((z_next - z_now) * sim.inv_dt);
        let tiny = _mm256_set1_pd(TINY);
        // The groups of outputs alone are left as they were: no state is read from them.
        let state = x.iter_mut().zip(&acc).zip(&sim.gamma);
        for ((xg, a), gamma) in state.take(state_groups::<N>()) {
            let next = _mm256_add_pd(*a, _mm256_mul_pd(load(gamma), v));
            *xg = if rest {
                _mm256_setzero_pd()
            } else {
                _mm256_andnot_pd(below(next, tiny), next)
            };
        }
        (acc, true)
    }

    /// Steps `steps` in order (see [`Run::advance`]); false once the last sample's is done.
    #[inline(always)]
    unsafe fn steps<const N: usize, const WK: bool, const FLAT: bool, S: Sink<G>>(
        &mut self,
        sim: &SimLanes<N, G>,
        wk: Option<&WkLanes>,
        zr: &[f64],
        from: usize,
        steps: std::ops::Range<usize>,
        sink: &mut S,
    ) -> bool {
        for k in steps {
            if !self.advance::<N, WK, FLAT, S>(sim, wk, zr, from, k, sink).1 {
                return false;
            }
        }
        true
    }
}

/// The pass itself (see the module docs) over the steps `steps`, from the state `x`; `wk` is `Some`
/// when `WK` (and then `steps` starts at 0). Every sample of `zr` from `flat_from` on is +0.0, and
/// is not read.
///
/// Safety: the CPU must have AVX2.
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn pass<const N: usize, const G: usize, const WK: bool, S: Sink<G>>(
    sim: &SimLanes<N, G>,
    wk: Option<&WkLanes>,
    zr: &[f64],
    flat_from: usize,
    from: usize,
    steps: std::ops::Range<usize>,
    x: [__m256d; G],
    sink: &mut S,
) -> Option<Moments> {
    let mut run = Run {
        x,
        filter: WkState {
            lo: _mm256_setzero_pd(),
            hi: _mm256_setzero_pd(),
            input: 0.0,
        },
        u_prev: 0.0,
        moments: Moments::default(),
    };
    let mut k = steps.start;
    // The quiet steps below need it.
    debug_assert!(
        k > 0 || x.iter().all(|g| lanes_of(*g).map(f64::to_bits) == [0; L]),
        "a pass from step 0 starts at rest (+0.0)"
    );
    // Quiet steps: from rest (a pass from step 0 starts there), while the road is +0.0 at a step and
    // at the next, the state stays +0.0 and the rows are those of step 0, bit for bit (every term
    // is a coefficient times +0.0, so every row is ±0 and the same each step). So is the filter:
    // its input is the body acceleration of step 0, ±0; its state stays +0.0 (every term of a row
    // is ±0, and the flush makes the row +0.0); and its output is ±0, which adds to the moments as
    // 0.0 does (y², y⁴ and |y| are +0.0). Steps 1 … quiet − 1 repeat step 0's rows.
    let quiet = match k {
        0 => zr[..flat_from.min(zr.len())]
            .iter()
            .position(|z| z.to_bits() != 0)
            .unwrap_or(zr.len()),
        _ => 0,
    }
    .saturating_sub(1)
    .min(steps.end);
    if quiet > 1 {
        let (rows, _) = run.advance::<N, WK, false, S>(sim, wk, zr, from, 0, sink);
        for q in 1..quiet {
            sink.step(q, &run.x, &rows);
            if WK && q >= from {
                run.moments.add(0.0);
            }
        }
        k = quiet;
    }
    // The road read up to `flat_from`, then taken as +0.0.
    let split = steps.end.min(flat_from).max(k);
    if run.steps::<N, WK, false, S>(sim, wk, zr, from, k..split, sink) {
        run.steps::<N, WK, true, S>(sim, wk, zr, from, split..steps.end, sink);
    }
    WK.then_some(run.moments)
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
    let sim = SimLanes::<N, G>::new(d, 5)?;
    let lanes = match wk {
        Some(f) => Some(WkLanes::new(f)?),
        None => None,
    };
    let len = zr.len();
    let mut out = Signals::<N>::new(&mut trace.signals, len);
    let x = [_mm256_setzero_pd(); G];
    // SAFETY: the caller guarantees AVX2, the one feature `pass` enables.
    let moments = unsafe {
        match &lanes {
            Some(f) => pass::<N, G, true, _>(&sim, Some(f), zr, len, from, 0..len, x, &mut out),
            None => pass::<N, G, false, _>(&sim, None, zr, len, from, 0..len, x, &mut out),
        }
    };
    // SAFETY: the pass wrote every sample 0 … len−1 (it breaks after writing the last).
    unsafe { out.finish(len) };
    Some(moments)
}

/// Whether the CPU has AVX and AVX2 and the OS saves the YMM state (what `is_x86_feature_detected!`
/// says of "avx2" on any CPU that has AVX2, all of which have AVX), found once per process from
/// three CPUID leaves and XCR0. std's detection reads every feature's leaves, about eight CPUID
/// instructions, and in a virtual machine each one traps to the hypervisor (about 1.25 µs on the
/// benchmark guest): there std's first call took 11.6–13.2 µs, this one 5.7–6.7 µs (BENCHMARKS.md,
/// "Tenth pass").
// CPUID's intrinsics are safe in newer Rust, and unsafe in 1.85 (the crate's MSRV).
#[allow(unused_unsafe)]
pub(crate) fn has_avx2() -> bool {
    // In an SGX enclave CPUID faults (std's detection reports nothing there either).
    if cfg!(target_env = "sgx") {
        return false;
    }
    static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *AVX2.get_or_init(|| {
        use std::arch::x86_64::{__cpuid, __cpuid_count};
        // SAFETY: every x86-64 CPU has CPUID, and leaf 0 gives the highest leaf.
        if unsafe { __cpuid(0) }.eax < 7 {
            return false;
        }
        // SAFETY: leaf 1 exists (below 7). ECX bit 27: the OS enabled XSAVE (and XGETBV); bit 28: AVX.
        let ecx = unsafe { __cpuid(1) }.ecx;
        if ecx & (3 << 27) != 3 << 27 {
            return false;
        }
        /// XCR0. Safety: CPUID.1:ECX.OSXSAVE must be set.
        #[target_feature(enable = "xsave")]
        unsafe fn xcr0() -> u64 {
            std::arch::x86_64::_xgetbv(0)
        }
        // SAFETY: OSXSAVE is set (above). Bits 1 and 2: the OS saves the XMM and YMM state.
        if unsafe { xcr0() } & 0b110 != 0b110 {
            return false;
        }
        // SAFETY: leaf 7 exists (checked above). EBX bit 5: AVX2.
        unsafe { __cpuid_count(7, 0) }.ebx & (1 << 5) != 0
    })
}

/// Runs `f` with the pass's order and lane groups for `d`, when the CPU has AVX2 and the pass
/// specialises that order; `lean:` for a run without traces, whose rows (N − 1 state rows and
/// [`LEAN_OUTPUTS`] outputs) fit in fewer groups.
macro_rules! by_order {
    (lean: $d:expr, $f:ident ( $($arg:expr),* )) => {
        by_order!(@groups [2, 3, 3, 3, 3] $d, $f($($arg),*))
    };
    ($d:expr, $f:ident ( $($arg:expr),* )) => {
        by_order!(@groups [3, 3, 3, 3, 4] $d, $f($($arg),*))
    };
    (@groups [$g5:literal, $g6:literal, $g7:literal, $g8:literal, $g9:literal]
        $d:expr, $f:ident ( $($arg:expr),* )) => {{
        if !crate::core::lanes::avx::has_avx2() {
            return None;
        }
        // SAFETY: AVX2 was detected above.
        unsafe {
            match $d.n {
                5 => $f::<5, $g5>($($arg),*),
                6 => $f::<6, $g6>($($arg),*),
                7 => $f::<7, $g7>($($arg),*),
                8 => $f::<8, $g8>($($arg),*),
                9 => $f::<9, $g9>($($arg),*),
                _ => None,
            }
        }
    }};
}

mod lean;
pub(crate) use lean::{figures, Scratch, Window};

pub(super) fn run(
    d: &Discrete,
    wk: Option<&WkFilter>,
    zr: &[f64],
    from: usize,
    trace: &mut Trace,
) -> Option<Option<Moments>> {
    by_order!(d, go(d, wk, zr, from, trace))
}

#[cfg(test)]
mod tests {
    use super::lean::Block;
    use super::*;
    use crate::core::road;
    use crate::core::scenario::Scenario;
    use crate::core::simulate::tests::discretes;

    /// The pass's own detection of AVX2 says what std's does.
    #[test]
    fn avx2_is_detected_as_std_detects_it() {
        assert_eq!(has_avx2(), std::arch::is_x86_feature_detected!("avx2"));
    }

    /// `WkState::step` and `WkState::output`, whose sums start from their first term, against the
    /// same step with every sum from 0.0 (as `WkFilter::each` sums), written here lane by lane:
    /// the same state bits, and the same output but for the sign of a zero. States and inputs are
    /// drawn from zeros of both signs, subnormals, values about the flush's 1e-285, and ordinary
    /// and large ones; some cases do give outputs of opposite zero signs.
    #[test]
    fn the_filter_step_from_the_first_term_gives_the_bits_of_the_step_from_zero() {
        if !has_avx2() {
            return;
        }
        let wk = WkFilter::new(1e-3).expect("dt");
        let f = WkLanes::new(&wk).expect("the cascade");
        let values = [
            -0.0, 0.0, 5e-324, -5e-324, 2e-285, -3e-286, 1e-300, 0.3, -2.0, 1e5,
        ];
        let mut rng = crate::numeric::rng::Rng::new(17);
        let mut pick = || values[(rng.uniform_open0() * 10.0) as usize % 10];
        let mut zero_signs = 0;
        for _ in 0..20_000 {
            let w: [f64; 8] = std::array::from_fn(|_| pick());
            let (input, u0, u1) = (pick(), pick(), pick());
            // SAFETY: AVX2 is there (checked above).
            let (got, got_y) = unsafe {
                let mut state = WkState {
                    lo: _mm256_loadu_pd(w[..4].as_ptr()),
                    hi: _mm256_loadu_pd(w[4..].as_ptr()),
                    input,
                };
                let y = state.output(&f);
                state.step(&f, u0, u1);
                ([lanes_of(state.lo), lanes_of(state.hi)].concat(), y)
            };
            let mut want_y = 0.0;
            for (c, x) in f.c_hi.iter().zip(&w[4..]) {
                want_y += c * x;
            }
            let want_y = want_y + f.c_input * input;
            let v = (u1 - u0) * f.inv_dt;
            let want: Vec<f64> = (0..8)
                .map(|r| {
                    let (g, l) = (r / L, r % L);
                    let mut acc = 0.0;
                    for (j, x) in w.iter().enumerate().take(if r < 4 { 4 } else { 8 }) {
                        acc += f.cols[j][g][l] * x;
                    }
                    let value = acc + f.cols[8][g][l] * input + f.gamma[g][l] * v;
                    if value.abs() < TINY {
                        0.0
                    } else {
                        value
                    }
                })
                .collect();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "{w:?}, {input}, {u0} → {u1}");
            if got_y.is_nan() {
                assert!(want_y.is_nan());
            } else {
                assert_eq!(got_y, want_y, "{w:?}, {input}");
            }
            if got_y == 0.0 && got_y.to_bits() != want_y.to_bits() {
                zero_signs += 1;
            }
        }
        assert!(zero_signs > 0, "no output of the other zero sign");
    }

    /// The paper's outputs of steps `steps` from rest, in a pass over those steps alone (as a block
    /// is re-simulated), against the same steps of a pass over the whole road.
    unsafe fn first_steps<const N: usize, const G: usize>(
        d: &Discrete,
        zr: &[f64],
        steps: std::ops::Range<usize>,
    ) -> Option<()> {
        let sim = SimLanes::<N, G>::new(d, 5)?;
        let mut whole = Trace::default();
        let mut out = Signals::<N>::new(&mut whole.signals, zr.len());
        let rest = [_mm256_setzero_pd(); G];
        let len = zr.len();
        pass::<N, G, false, _>(&sim, None, zr, len, 0, 0..len, rest, &mut out);
        out.finish(zr.len());
        let mut block = Block::<N> {
            values: Default::default(),
        };
        pass::<N, G, false, _>(&sim, None, zr, zr.len(), 0, steps.clone(), rest, &mut block);
        for (o, values) in block.values.iter().enumerate() {
            let want = &whole.signals[o][steps.clone()];
            assert_eq!(values.len(), want.len());
            for (a, b) in values.iter().zip(want) {
                assert_eq!(a.to_bits(), b.to_bits(), "order {N}, output {o}, {steps:?}");
            }
        }
        Some(())
    }

    fn check(d: &Discrete, zr: &[f64], steps: std::ops::Range<usize>) -> Option<()> {
        by_order!(d, first_steps(d, zr, steps))
    }

    /// A pass that ends inside the quiet stretch (the road +0.0 from rest for 1 s here), or just
    /// after it, gives the steps of the whole pass.
    #[test]
    fn a_pass_over_the_first_steps_of_a_quiet_stretch_gives_those_of_the_whole_pass() {
        let s = Scenario::default();
        let zr = road::samples(&s);
        let quiet = zr.iter().position(|z| z.to_bits() != 0).expect("a bump");
        assert!(quiet > 64);
        let mut seen = 0;
        for d in discretes(&s) {
            for steps in [0..1, 0..2, 0..32, 0..quiet - 1, 0..quiet + 40] {
                seen += check(&d, &zr, steps).map_or(0, |_| 1);
            }
        }
        assert!(seen > 0 || !std::arch::is_x86_feature_detected!("avx2"));
    }
}
