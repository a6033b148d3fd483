//! The pass's run without traces ([`super::super::JobState::figures`]): the summaries it keeps of
//! each step, and the figures found in them.

use std::arch::x86_64::{
    __m256d, _mm256_andnot_pd, _mm256_max_pd, _mm256_min_pd, _mm256_set1_pd, _mm256_setzero_pd,
};

use super::super::blocks::{self, Summary};
use super::super::huge::Buffer;
use super::{get, lanes_of, load, pass, SimLanes, Sink, WkLanes, L, LEAN_OUTPUTS};
use crate::core::comfort::{spring_force, Moments, WkFilter};
use crate::core::metrics::StepMetrics;
use crate::core::simulate::Discrete;
use crate::core::Output;

/// What a run without traces keeps of one suspension ([`super::super::JobState::figures`]).
#[derive(Debug, Clone)]
pub(crate) struct Lean {
    /// The step figures of [`Output::PAPER`], in its order.
    pub metrics: [StepMetrics; 3],
    /// The weighted moments from sample `from` on.
    pub moments: Moments,
    /// The largest |travel| over every sample (as `metrics::max_abs`).
    pub working_space: f64,
    /// The sum of `comfort::spring_force` over the samples from `from` on, in order from
    /// `Iterator::sum`'s first value (the tyre load's first pass).
    pub force_sum: f64,
}

/// The buffers of a run without traces, kept from one suspension to the next (first-touch page
/// faults are a large part of its time).
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    /// The tyre deflection at every sample of the last suspension (the tyre load's variance needs
    /// it after the mean); a long run's in huge pages where the kernel gives them.
    pub tyre_defl: Buffer,
    /// Per block: the least and the largest value, per output.
    blocks: Vec<[[f64; 3]; 2]>,
    /// Per block, the state at its start: its groups of state rows.
    starts: Vec<[[f64; L]; STATE_GROUPS]>,
}

/// The most lane groups of state rows (order 9's 8 state rows; see `state_groups`).
const STATE_GROUPS: usize = 2;

/// The lane groups that hold the rows of [`Output::PAPER`] (rows N−1 … N+1): `groups::<N>()` of
/// them from `first_group::<N>()`, at most two.
const fn first_group<const N: usize>() -> usize {
    (N - 1) / L
}
const fn groups<const N: usize>() -> usize {
    (N + 1) / L - (N - 1) / L + 1
}

/// The summaries of a run without traces: every sample's tyre deflection, the largest |travel|, and
/// from sample `from` on the spring force's sum and, per block of [`blocks::block_size`] samples,
/// the state at the block's start and the least and the largest y of each output of
/// [`Output::PAPER`] (NaN never counts, as in `metrics`).
struct Summaries<'a, const N: usize, const G: usize> {
    from: usize,
    last: usize,
    /// The block size less one (a power of two less one).
    mask: usize,
    travel: __m256d,
    tyre_defl: &'a mut Buffer,
    /// The tyre's stiffness and damping, and the sum of the spring force from `from` on.
    tyre: (f64, f64),
    force_sum: f64,
    y0: [__m256d; 2],
    yf: [__m256d; 2],
    lo: [__m256d; 2],
    hi: [__m256d; 2],
    blocks: &'a mut Vec<[[f64; 3]; 2]>,
    starts: &'a mut Vec<[[f64; L]; STATE_GROUPS]>,
}

/// Lanes `r0 … r0+2` of the groups `v` (row r in group r / L, lane r % L).
#[inline(always)]
unsafe fn paper_lanes<const N: usize>(v: &[__m256d; 2]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (o, value) in out.iter_mut().enumerate() {
        let r = N - 1 + o - first_group::<N>() * L;
        *value = get(v[r / L], r % L);
    }
    out
}

impl<'a, const N: usize, const G: usize> Summaries<'a, N, G> {
    unsafe fn new(len: usize, from: usize, tyre: (f64, f64), scratch: &'a mut Scratch) -> Self {
        let size = blocks::block_size(len.saturating_sub(from));
        let blocks = len.saturating_sub(from).div_ceil(size);
        let Scratch {
            tyre_defl,
            blocks: summaries,
            starts,
        } = scratch;
        tyre_defl.clear_with_room(len);
        summaries.clear();
        summaries.reserve(blocks);
        starts.clear();
        starts.reserve(blocks);
        Summaries {
            from,
            last: len.saturating_sub(1),
            mask: size - 1,
            travel: _mm256_setzero_pd(),
            tyre_defl,
            tyre,
            force_sum: std::iter::empty::<f64>().sum(),
            y0: [_mm256_setzero_pd(); 2],
            yf: [_mm256_setzero_pd(); 2],
            lo: [_mm256_set1_pd(f64::INFINITY); 2],
            hi: [_mm256_set1_pd(f64::NEG_INFINITY); 2],
            blocks: summaries,
            starts,
        }
    }
}

impl<const N: usize, const G: usize> Sink<G> for Summaries<'_, N, G> {
    #[inline(always)]
    unsafe fn step(&mut self, k: usize, x: &[__m256d; G], rows: &[__m256d; G]) {
        let t = N - 1 + Output::Travel.index();
        let abs = |v: __m256d| _mm256_andnot_pd(_mm256_set1_pd(-0.0), v);
        // As `if d > m { d } else { m }`: MAXPD returns its second operand unless the first is larger.
        self.travel = _mm256_max_pd(abs(rows[t / L]), self.travel);
        let r = N - 1 + Output::TyreDefl.index();
        let x3 = get(rows[r / L], r % L);
        // SAFETY: `new` made room for every sample (`clear_with_room`), and k is one (the trait's
        // contract).
        unsafe { self.tyre_defl.as_mut_ptr().add(k).write(x3) };
        if k < self.from {
            return;
        }
        self.force_sum += spring_force(self.tyre, x3);
        let g0 = first_group::<N>();
        if k == self.from {
            self.y0[..groups::<N>()].copy_from_slice(&rows[g0..g0 + groups::<N>()]);
        }
        if (k - self.from) & self.mask == 0 {
            let mut start = [[0.0; L]; STATE_GROUPS];
            for (s, v) in start.iter_mut().zip(x) {
                *s = lanes_of(*v);
            }
            self.starts.push(start);
        }
        for g in 0..groups::<N>() {
            let y = rows[g0 + g];
            // MINPD returns its second operand unless the first is smaller, MAXPD unless it is
            // larger: a NaN never counts.
            self.lo[g] = _mm256_min_pd(y, self.lo[g]);
            self.hi[g] = _mm256_max_pd(y, self.hi[g]);
        }
        if k == self.last {
            self.yf[..groups::<N>()].copy_from_slice(&rows[g0..g0 + groups::<N>()]);
        }
        if (k - self.from) & self.mask == self.mask || k == self.last {
            self.blocks
                .push([paper_lanes::<N>(&self.lo), paper_lanes::<N>(&self.hi)]);
            self.lo = [_mm256_set1_pd(f64::INFINITY); 2];
            self.hi = [_mm256_set1_pd(f64::NEG_INFINITY); 2];
        }
    }
}

/// The outputs of [`Output::PAPER`] over one block, re-simulated from the state at its start.
pub(super) struct Block<const N: usize> {
    pub(super) values: [Vec<f64>; 3],
}

impl<const N: usize, const G: usize> Sink<G> for Block<N> {
    #[inline(always)]
    unsafe fn step(&mut self, _: usize, _: &[__m256d; G], rows: &[__m256d; G]) {
        for (o, values) in self.values.iter_mut().enumerate() {
            let r = N - 1 + o;
            values.push(get(rows[r / L], r % L));
        }
    }
}

/// What the figures of a run without traces are taken for.
pub(crate) struct Window<'a> {
    /// The first sample of the disturbance (y0's).
    pub from: usize,
    /// Every road sample from this one on is +0.0 (`road::RoadSamples::flat_from`).
    pub flat_from: usize,
    /// Sample k's time.
    pub time: &'a dyn Fn(usize) -> f64,
    /// The settling band.
    pub band: f64,
    /// The tyre's stiffness and damping (`comfort::spring_force`).
    pub tyre: (f64, f64),
}

/// The figures of a run without traces for order `N` (see [`Lean`]).
///
/// Safety: the CPU must have AVX2.
unsafe fn lean<const N: usize, const G: usize>(
    d: &Discrete,
    wk: &WkFilter,
    zr: &[f64],
    w: &Window,
    scratch: &mut Scratch,
) -> Option<Lean> {
    const {
        assert!(
            super::state_groups::<N>() <= STATE_GROUPS,
            "a block's start state"
        )
    };
    let Window {
        from,
        flat_from,
        time,
        band,
        tyre,
    } = *w;
    let sim = SimLanes::<N, G>::new(d, LEAN_OUTPUTS)?;
    let filter = WkLanes::new(wk)?;
    let len = zr.len();
    if from >= len {
        return None;
    }
    let mut sums = Summaries::<N, G>::new(len, from, tyre, scratch);
    let x = [_mm256_setzero_pd(); G];
    // SAFETY: the caller guarantees AVX2.
    let flat_from = flat_from.min(len);
    debug_assert!(
        zr[flat_from..].iter().all(|z| z.to_bits() == 0),
        "+0.0 from flat_from"
    );
    let moments = unsafe {
        pass::<N, G, true, _>(
            &sim,
            Some(&filter),
            zr,
            flat_from,
            from,
            0..len,
            x,
            &mut sums,
        )?
    };
    // SAFETY: the pass wrote every sample 0 … len−1.
    unsafe { sums.tyre_defl.set_len(len) };
    let (y0, yf) = (paper_lanes::<N>(&sums.y0), paper_lanes::<N>(&sums.yf));
    // Blocks re-simulated so far (the peak, rise and settling of the three outputs are mostly in
    // the same few).
    let mut done: Vec<(usize, [Vec<f64>; 3])> = Vec::new();
    let metrics = std::array::from_fn(|o| {
        let column = |i: usize| -> Vec<f64> { sums.blocks.iter().map(|b| b[i][o]).collect() };
        let size = sums.mask + 1;
        let summary = Summary {
            from,
            len,
            size,
            y0: y0[o],
            yf: yf[o],
            lo: &column(0),
            hi: &column(1),
        };
        let mut samples = |b: usize| -> Vec<f64> {
            if let Some((_, v)) = done.iter().find(|(i, _)| *i == b) {
                return v[o].clone();
            }
            let start = from + b * size;
            let end = (start + size).min(len);
            let mut x = [_mm256_setzero_pd(); G];
            for (v, s) in x.iter_mut().zip(&sums.starts[b]) {
                *v = load(s);
            }
            let mut block = Block::<N> {
                values: std::array::from_fn(|_| Vec::with_capacity(end - start)),
            };
            // SAFETY: the caller guarantees AVX2.
            let steps = start..end;
            unsafe {
                pass::<N, G, false, _>(&sim, None, zr, flat_from, from, steps, x, &mut block)
            };
            debug_assert_eq!(block.values[o].len(), end - start);
            let v = block.values[o].clone();
            done.push((b, block.values));
            v
        };
        blocks::step_metrics(&summary, time, band, &mut samples)
    });
    Some(Lean {
        metrics,
        moments,
        working_space: get(sums.travel, (N - 1 + Output::Travel.index()) % L),
        force_sum: sums.force_sum,
    })
}

pub(crate) fn figures(
    d: &Discrete,
    wk: &WkFilter,
    zr: &[f64],
    w: &Window,
    scratch: &mut Scratch,
) -> Option<Lean> {
    by_order!(lean: d, lean(d, wk, zr, w, scratch))
}
