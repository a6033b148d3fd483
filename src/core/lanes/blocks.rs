//! The step figures of [`crate::core::metrics::step_metrics`] from summaries of blocks of samples,
//! so that a run without traces stores none: per block, the least and the largest y (a NaN never
//! counts), and any block's samples again on request (the pass re-simulates a block from the state
//! at its start, to the bit).
//!
//! Each figure is found as `step_metrics` finds it, sample by sample, but only in the blocks whose
//! summary allows a hit. Rounding is monotonic, so y − r over a block lies between its values at the
//! least and the largest y, and |y − r| is largest at one of them: a block's largest |y − y0| is
//! exact, and a block whose largest |y − r| is within a threshold has no sample beyond it. A block
//! that passes the test but holds no hit is passed over, so the result is the same whatever the
//! summaries let through.

use crate::core::metrics::{largest_deviation, max_abs, StepMetrics};

/// Samples per block for a run of `samples` samples from the disturbance on, a power of two: a block's
/// summary costs its memory's first touch, and a block looked at again its re-simulation, and 32
/// balances them for a short run, 64 for a long one.
pub(crate) fn block_size(samples: usize) -> usize {
    if samples <= 1 << 14 {
        32
    } else {
        64
    }
}

/// One output's summaries, from sample `from` (y0's) to `len − 1` (yf's).
pub(crate) struct Summary<'a> {
    pub from: usize,
    pub len: usize,
    /// Samples per block ([`block_size`]).
    pub size: usize,
    pub y0: f64,
    pub yf: f64,
    /// Per block of `size` samples from `from` on: the least y (+∞ for none) and the largest (−∞
    /// for none).
    pub lo: &'a [f64],
    pub hi: &'a [f64],
}

/// The step figures of the signal that `s` summarises, at the times `time(k)`, with the settling
/// band `band`; `samples(b)` gives block b's samples.
pub(crate) fn step_metrics(
    s: &Summary,
    time: &dyn Fn(usize) -> f64,
    band: f64,
    samples: &mut dyn FnMut(usize) -> Vec<f64>,
) -> StepMetrics {
    let y0 = s.y0;
    let none = StepMetrics {
        peak: y0,
        peak_time: None,
        rise_time: None,
        settling_time: None,
        step_like: false,
    };
    // The largest |y − y0| of each block, at its least or largest y (0 for a block of NaNs), as
    // `step_metrics` takes it over the samples.
    let dev: Vec<f64> = (0..s.lo.len())
        .map(|b| match s.lo[b] <= s.hi[b] {
            true => largest_deviation(&[s.lo[b], s.hi[b]], y0),
            false => 0.0,
        })
        .collect();
    // The deviations are 0 or more, and NaN never: their largest |d − 0| is their largest.
    let max_dev = max_abs(&dev);
    if max_dev.is_nan() || max_dev <= 0.0 || !max_dev.is_finite() {
        return none;
    }
    let start = |b: usize| s.from + b * s.size;
    // The first sample at the largest deviation, and its value.
    let mut peak = None;
    for b in (0..dev.len()).filter(|&b| dev[b] == max_dev) {
        let y = samples(b);
        if let Some(l) = y.iter().position(|v| (v - y0).abs() == max_dev) {
            peak = Some((start(b) + l, y[l]));
            break;
        }
    }
    // One is found: `max_dev` is one of the deviations.
    let Some((i_peak, peak)) = peak else {
        return none;
    };
    let yf = s.yf;
    let step_like = (yf - y0).abs() >= 0.1 * max_dev;
    let (reference, scale) = if step_like {
        (yf, (yf - y0).abs())
    } else {
        (y0, max_dev)
    };
    let mut rise_time = None;
    for b in (0..dev.len()).filter(|&b| dev[b] >= 0.9 * scale) {
        if let Some(l) = samples(b)
            .iter()
            .position(|v| (v - y0).abs() >= 0.9 * scale)
        {
            rise_time = Some(time(start(b) + l));
            break;
        }
    }
    let out = |v: f64| (v - reference).abs() > band * scale;
    let mut last_out = None;
    for b in (0..dev.len())
        .rev()
        .filter(|&b| out(s.lo[b]) || out(s.hi[b]))
    {
        if let Some(l) = samples(b).iter().rposition(|v| out(*v)) {
            last_out = Some(start(b) + l);
            break;
        }
    }
    let settling_time = match last_out {
        Some(k) if k + 1 < s.len => Some(time(k + 1)),
        Some(_) => None,
        None => Some(time(s.from)),
    };
    StepMetrics {
        peak,
        peak_time: Some(time(i_peak)),
        rise_time,
        settling_time,
        step_like,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::metrics;
    use crate::numeric::rng::Rng;

    /// The summaries of `y` from `from` on, as the pass takes them (NaN never counts).
    fn summarise(y: &[f64], from: usize, size: usize) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for block in y[from..].chunks(size) {
            let (mut l, mut h) = (f64::INFINITY, f64::NEG_INFINITY);
            for &v in block {
                l = if v < l { v } else { l };
                h = if v > h { v } else { h };
            }
            lo.push(l);
            hi.push(h);
        }
        (lo, hi)
    }

    fn signal(rng: &mut Rng, case: usize) -> Vec<f64> {
        let len = [1, 2, 3, 63, 64, 65, 200, 1001][case % 8];
        let kind = (case / 8) % 10;
        let final_value = [0.0, 1.0, -0.3, 1e-310][case % 4];
        (0..len)
            .map(|k| {
                let u = rng.uniform_open0() - 0.5;
                let decay = (-(k as f64) / 40.0).exp();
                let v = final_value * (1.0 - decay) + u * decay;
                match kind {
                    0 => v,
                    1 => (v * 8.0).round() / 8.0,
                    2 if k % 17 == 3 => f64::NAN,
                    3 if k == len / 2 => f64::INFINITY,
                    4 => v * 1e-310,
                    5 if k % 5 == 0 => -0.0,
                    6 => v * 1e300,
                    7 if k > len / 3 => final_value,
                    8 if k % 2 == 0 => f64::NAN,
                    9 if k % 11 == 1 => [f64::INFINITY, f64::NEG_INFINITY][k % 2],
                    _ => v,
                }
            })
            .collect()
    }

    fn bits(m: &StepMetrics) -> [u64; 5] {
        let opt = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
        [
            m.peak.to_bits(),
            opt(m.peak_time),
            opt(m.rise_time),
            opt(m.settling_time),
            m.step_like as u64,
        ]
    }

    /// The figures from the summaries are those of `metrics::step_metrics` on the whole signal, to
    /// the bit, for smooth, quantised (ties), NaN, infinite, subnormal, huge and settled signals,
    /// several start samples and bands.
    #[test]
    fn the_blocks_give_the_figures_of_the_whole_signal() {
        let mut rng = Rng::new(5);
        let mut looked = 0;
        for case in 0..800 {
            let y = signal(&mut rng, case);
            let dt = [1e-3, 0.1, 1.0 / 3.0][case % 3];
            let t: Vec<f64> = (0..y.len()).map(|k| k as f64 * dt).collect();
            for start in [0.0, 0.05, 0.5, 1e9] {
                let from = metrics::index_before(&t, start);
                for size in [1, 4, 32, 64] {
                    let (lo, hi) = summarise(&y, from, size);
                    let s = Summary {
                        from,
                        len: y.len(),
                        size,
                        y0: y[from],
                        yf: y[y.len() - 1],
                        lo: &lo,
                        hi: &hi,
                    };
                    for band in [0.02, 0.0, 0.5] {
                        let mut samples = |b: usize| {
                            looked += 1;
                            let a = from + b * size;
                            y[a..(a + size).min(y.len())].to_vec()
                        };
                        let got = step_metrics(&s, &|k| t[k], band, &mut samples);
                        let want = metrics::step_metrics(&t, &y, start, band);
                        assert_eq!(
                            bits(&got),
                            bits(&want),
                            "case {case}, start {start}, band {band}: {y:?}"
                        );
                    }
                }
            }
        }
        assert!(looked > 0);
    }
}
