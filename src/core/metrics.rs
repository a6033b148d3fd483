//! Time-response figures, exactly as the reference README defines them.
//!
//! Times are absolute; the disturbance starts at t0 (`road.start`). y0 is the sample just before t0 (the
//! first sample if t0 is at or before it) and yf the last sample. A response whose final value differs
//! from y0 by at least 10 % of its largest deviation is step-like (reference yf, scale |yf − y0|);
//! otherwise it is pulse-like (reference y0, scale the largest |y − y0|).
//! - peak: the signed value y at the sample of largest |y − y0|, and its time;
//! - rise time: the first time |y − y0| ≥ 0.9·scale;
//! - settling time: the first sample after the last one with |y − reference| > band·scale; `None` if that
//!   is the last sample (the response has not settled in the window).
//!
//! Samples before y0's are not looked at, so noise before the disturbance does not count.

use serde::Serialize;

use crate::core::simulate::Trace;
use crate::core::Output;

/// Rise, peak and settling of one response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepMetrics {
    pub peak: f64,
    pub peak_time: Option<f64>,
    pub rise_time: Option<f64>,
    pub settling_time: Option<f64>,
    /// True when the response is step-like (it ends away from where it started).
    pub step_like: bool,
}

/// Index of the sample just before t0 (0 if none is before it). A sample within rounding of t0 counts as
/// at t0, not before it.
pub fn index_before(t: &[f64], t0: f64) -> usize {
    index_before_by(t.len(), |k| t[k], t0)
}

/// [`index_before`] of the `len` times `time(0) … time(len − 1)` (ascending), without a slice of them.
pub fn index_before_by(len: usize, time: impl Fn(usize) -> f64, t0: f64) -> usize {
    let dt = if len > 1 { time(1) - time(0) } else { 1.0 };
    let before = |k: usize| time(k) < t0 - 1e-9 * dt;
    // The first k at which `before` fails (it holds for a prefix: the times ascend), by bisection.
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if before(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo.saturating_sub(1)
}

/// The figures of one signal `y` on times `t`.
pub fn step_metrics(t: &[f64], y: &[f64], t0: f64, band: f64) -> StepMetrics {
    let none = StepMetrics {
        peak: 0.0,
        peak_time: None,
        rise_time: None,
        settling_time: None,
        step_like: false,
    };
    if y.is_empty() || t.len() != y.len() {
        return none;
    }
    let i0 = index_before(t, t0);
    let y0 = y[i0];
    let yf = y[y.len() - 1];
    let tail = &y[i0..];
    let max_dev = largest_deviation(tail, y0);
    if max_dev.is_nan() || max_dev <= 0.0 || !max_dev.is_finite() {
        return StepMetrics { peak: y0, ..none };
    }
    // The first sample at the largest deviation (one is: `max_dev` is one of the deviations).
    let i_peak = i0 + first(tail, |v| (v - y0).abs() == max_dev).unwrap_or(0);
    let step_like = (yf - y0).abs() >= 0.1 * max_dev;
    let (reference, scale) = if step_like {
        (yf, (yf - y0).abs())
    } else {
        (y0, max_dev)
    };
    let rise_time = first(tail, |v| (v - y0).abs() >= 0.9 * scale).map(|k| t[i0 + k]);
    let last_out = last(tail, |v| (v - reference).abs() > band * scale).map(|k| i0 + k);
    let settling_time = match last_out {
        Some(k) if k + 1 < y.len() => Some(t[k + 1]),
        Some(_) => None,
        None => Some(t[i0]),
    };
    StepMetrics {
        peak: y[i_peak],
        peak_time: Some(t[i_peak]),
        rise_time,
        settling_time,
        step_like,
    }
}

/// Lanes of the scans below: four independent comparisons a step, which the compiler can vectorise.
/// The wasm build, whose size is budgeted, scans one element at a time (the same results).
const LANES: usize = 4;
const IN_LANES: bool = cfg!(not(target_arch = "wasm32"));

/// The largest |v − y0| over `y`, at least 0; a NaN deviation never counts (as a running maximum
/// from 0 with a strict comparison). Four running maxima, one per lane: the maximum of exact values
/// does not depend on the order they are taken in.
pub(crate) fn largest_deviation(y: &[f64], y0: f64) -> f64 {
    // The page's wasm: simd128's pseudo-maximum, `m < d ? d : m` in each lane, is the running
    // maximum's step, in two vectors of two lanes.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::{f64x2, f64x2_abs, f64x2_extract_lane, f64x2_pmax, f64x2_splat};
        let c = f64x2_splat(y0);
        let (mut m0, mut m1) = (f64x2_splat(0.0), f64x2_splat(0.0));
        let quads = y.len() / 4;
        for i in 0..quads {
            let k = 4 * i;
            let d0 = f64x2_abs(core::arch::wasm32::f64x2_sub(f64x2(y[k], y[k + 1]), c));
            let d1 = f64x2_abs(core::arch::wasm32::f64x2_sub(f64x2(y[k + 2], y[k + 3]), c));
            m0 = f64x2_pmax(m0, d0);
            m1 = f64x2_pmax(m1, d1);
        }
        let lanes = [
            f64x2_extract_lane::<0>(m0),
            f64x2_extract_lane::<1>(m0),
            f64x2_extract_lane::<0>(m1),
            f64x2_extract_lane::<1>(m1),
        ];
        return y[4 * quads..]
            .iter()
            .map(|v| (v - y0).abs())
            .chain(lanes)
            .fold(0.0, |m, d| if d > m { d } else { m });
    }
    #[allow(unreachable_code)]
    if !IN_LANES {
        return y.iter().fold(0.0, |m, v| {
            let d = (v - y0).abs();
            if d > m {
                d
            } else {
                m
            }
        });
    }
    let mut lanes = [0.0f64; LANES];
    let mut chunks = y.chunks_exact(LANES);
    for c in &mut chunks {
        for (m, v) in lanes.iter_mut().zip(c) {
            let d = (v - y0).abs();
            *m = if d > *m { d } else { *m };
        }
    }
    for v in chunks.remainder() {
        let d = (v - y0).abs();
        lanes[0] = if d > lanes[0] { d } else { lanes[0] };
    }
    lanes.iter().fold(0.0, |m, &d| if d > m { d } else { m })
}

/// The index of the first element of `y` for which `hit` holds: a block of four is tested as a
/// whole, and the first block with a hit is searched in order.
fn first(y: &[f64], hit: impl Fn(f64) -> bool) -> Option<usize> {
    if !IN_LANES {
        return y.iter().position(|v| hit(*v));
    }
    let mut chunks = y.chunks_exact(LANES);
    for (b, c) in (&mut chunks).enumerate() {
        if c.iter().fold(false, |any, v| any | hit(*v)) {
            return c.iter().position(|v| hit(*v)).map(|l| b * LANES + l);
        }
    }
    let done = y.len() - chunks.remainder().len();
    chunks
        .remainder()
        .iter()
        .position(|v| hit(*v))
        .map(|l| done + l)
}

/// The index of the last element of `y` for which `hit` holds (as [`first`], from the end).
fn last(y: &[f64], hit: impl Fn(f64) -> bool) -> Option<usize> {
    if !IN_LANES {
        return y.iter().rposition(|v| hit(*v));
    }
    let mut chunks = y.rchunks_exact(LANES);
    for (b, c) in (&mut chunks).enumerate() {
        if c.iter().fold(false, |any, v| any | hit(*v)) {
            let start = y.len() - (b + 1) * LANES;
            return c.iter().rposition(|v| hit(*v)).map(|l| start + l);
        }
    }
    chunks.remainder().iter().rposition(|v| hit(*v))
}

/// Whole-window figures of one suspension.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extremes {
    /// RMS body acceleration over the window, m/s².
    pub rms_body_accel: f64,
    /// Largest |travel| (suspension working space), m.
    pub max_travel: f64,
    /// Largest |tyre deflection| (road holding), m.
    pub max_tyre_defl: f64,
    /// Largest |Fa|, N.
    pub max_force: f64,
}

/// The largest |x| over `v`, at least 0; a NaN never counts (as `f64::max` from 0).
pub(crate) fn max_abs(v: &[f64]) -> f64 {
    largest_deviation(v, 0.0)
}

/// The whole-window figures of a trace.
pub fn extremes(tr: &Trace) -> Extremes {
    let acc = tr.get(Output::BodyAccel);
    let rms = if acc.is_empty() {
        0.0
    } else {
        (acc.iter().map(|a| a * a).sum::<f64>() / acc.len() as f64).sqrt()
    };
    Extremes {
        rms_body_accel: rms,
        max_travel: max_abs(tr.get(Output::Travel)),
        max_tyre_defl: max_abs(tr.get(Output::TyreDefl)),
        max_force: max_abs(tr.get(Output::Force)),
    }
}

/// The index of the best (smallest) of `values`; a missing or non-finite value never wins, and the first
/// of equal values does. The page's tables and `sprung report` both pick their "best" with it.
pub fn best_index<I: IntoIterator<Item = Option<f64>>>(values: I) -> Option<usize> {
    best_eligible_index(values, |_| true)
}

/// [`best_index`] among the values whose index is `eligible`: an unstable suspension's value is never
/// best (its figures describe a response that diverges), whatever its size.
pub fn best_eligible_index<I: IntoIterator<Item = Option<f64>>>(
    values: I,
    eligible: impl Fn(usize) -> bool,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, v) in values.into_iter().enumerate() {
        if !eligible(i) {
            continue;
        }
        if let Some(v) = v.filter(|v| v.is_finite()) {
            if best.is_none_or(|(_, b)| v < b) {
                best = Some((i, v));
            }
        }
    }
    best.map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::best_index;

    /// `step_metrics` as it was before the scans in lanes, kept verbatim as the reference.
    fn original(t: &[f64], y: &[f64], t0: f64, band: f64) -> super::StepMetrics {
        use super::{index_before, StepMetrics};
        let none = StepMetrics {
            peak: 0.0,
            peak_time: None,
            rise_time: None,
            settling_time: None,
            step_like: false,
        };
        if y.is_empty() || t.len() != y.len() {
            return none;
        }
        let i0 = index_before(t, t0);
        let y0 = y[i0];
        let yf = y[y.len() - 1];
        let mut i_peak = i0;
        let mut max_dev = 0.0;
        for (k, &v) in y.iter().enumerate().skip(i0) {
            let d = (v - y0).abs();
            if d > max_dev {
                max_dev = d;
                i_peak = k;
            }
        }
        if max_dev.is_nan() || max_dev <= 0.0 || !max_dev.is_finite() {
            return StepMetrics { peak: y0, ..none };
        }
        let step_like = (yf - y0).abs() >= 0.1 * max_dev;
        let (reference, scale) = if step_like {
            (yf, (yf - y0).abs())
        } else {
            (y0, max_dev)
        };
        let rise_time = y
            .iter()
            .enumerate()
            .skip(i0)
            .find(|(_, &v)| (v - y0).abs() >= 0.9 * scale)
            .map(|(k, _)| t[k]);
        let last_out = y
            .iter()
            .enumerate()
            .skip(i0)
            .rev()
            .find(|(_, &v)| (v - reference).abs() > band * scale)
            .map(|(k, _)| k);
        let settling_time = match last_out {
            Some(k) if k + 1 < y.len() => Some(t[k + 1]),
            Some(_) => None,
            None => Some(t[i0]),
        };
        StepMetrics {
            peak: y[i_peak],
            peak_time: Some(t[i_peak]),
            rise_time,
            settling_time,
            step_like,
        }
    }

    /// The index found by bisection, from the slice or from a time function, is the one its
    /// definition gives (a count of the samples before t0), for the grids the engine makes (k·dt),
    /// start times before, on, between and after the samples, within rounding of one, and NaN.
    #[test]
    fn the_index_from_a_time_function_is_that_of_the_slice() {
        for dt in [1e-4, 1e-3, 2e-3, 1.0 / 3.0, 0.1, 1e-2] {
            for len in [0, 1, 2, 3, 1001, 5001] {
                let t: Vec<f64> = (0..len)
                    .map(|k| crate::core::road::sample_time(k, dt))
                    .collect();
                let mut starts = vec![-1.0, 0.0, 1e-12, f64::NAN, f64::INFINITY, -f64::INFINITY];
                for k in [1, 2, len / 3, len / 2, len.saturating_sub(1), len + 4] {
                    let at = k as f64 * dt;
                    starts.extend([at, at * (1.0 + 1e-12), at * (1.0 - 1e-12), at + 0.4 * dt]);
                    starts.extend([at - 1e-9 * dt, at - 2e-9 * dt, at - 0.5e-9 * dt]);
                }
                for t0 in starts {
                    // The definition: the last of the samples before t0 − 1e-9·dt (0 if none).
                    let step = if len > 1 { t[1] - t[0] } else { 1.0 };
                    let before = t.iter().filter(|&&x| x < t0 - 1e-9 * step).count();
                    let want = before.saturating_sub(1);
                    let by =
                        super::index_before_by(len, |k| crate::core::road::sample_time(k, dt), t0);
                    assert_eq!(by, want, "dt {dt}, len {len}, t0 {t0}");
                    assert_eq!(
                        super::index_before(&t, t0),
                        want,
                        "dt {dt}, len {len}, t0 {t0}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_largest_magnitude_is_that_of_a_running_max() {
        let cases: [&[f64]; 6] = [
            &[],
            &[-0.0],
            &[1.0, -3.0, f64::NAN, 2.0, -3.0],
            &[f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN],
            &[0.5, f64::NEG_INFINITY, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
            &[1e-310, -2e-310, 0.0, -0.0, 3e-310, 1e-320],
        ];
        for v in cases {
            let want = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert_eq!(super::max_abs(v).to_bits(), want.to_bits(), "{v:?}");
        }
    }

    #[test]
    fn the_scans_in_lanes_give_the_figures_of_the_sequential_scans() {
        use crate::numeric::rng::Rng;
        let mut rng = Rng::new(7);
        let mut checked = 0;
        for len in [1, 2, 3, 4, 5, 7, 8, 9, 31, 64, 257, 1001] {
            let t: Vec<f64> = (0..len).map(|k| k as f64 * 1e-3).collect();
            for case in 0..40 {
                let y: Vec<f64> = (0..len)
                    .map(|k| {
                        let u = rng.uniform_open0();
                        match case % 8 {
                            // Ties: a few levels only, so that the largest deviation repeats.
                            0 => (u * 4.0).floor() - 1.0,
                            // NaN at y0 (t0 = 0.0105 is sample 10) with a long tail after it.
                            1 if case % 16 == 9 && k <= 11 => f64::NAN,
                            1 if k % 5 == 3 => f64::NAN,
                            2 if k == len / 2 => f64::INFINITY,
                            3 => 0.0,
                            // Deviations that overflow to ∞, −∞ itself, subnormal deviations.
                            6 if case % 16 == 6 => {
                                if k % 2 == 0 {
                                    f64::MAX
                                } else {
                                    -f64::MAX
                                }
                            }
                            6 if case % 16 == 14 && k == len / 3 => f64::NEG_INFINITY,
                            7 if case % 16 == 7 => u * 1e-310,
                            4 => {
                                if k as f64 > len as f64 * 0.3 {
                                    1.0
                                } else {
                                    -0.0
                                }
                            }
                            5 => (k as f64 * 0.05).sin() * (-(k as f64) * 0.01).exp(),
                            _ => u - 0.5,
                        }
                    })
                    .collect();
                for t0 in [0.0, 0.0105, t[len - 1], 5.0] {
                    for band in [0.0, 0.02, 0.5] {
                        let got = super::step_metrics(&t, &y, t0, band);
                        let want = original(&t, &y, t0, band);
                        assert_eq!(
                            format!("{got:?}"),
                            format!("{want:?}"),
                            "len {len}, case {case}, t0 {t0}, band {band}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 5000);
    }

    #[test]
    fn the_best_is_the_smallest_finite_value_and_the_first_of_ties() {
        assert_eq!(best_index([Some(3.0), None, Some(1.0), Some(1.0)]), Some(2));
        assert_eq!(
            best_index([None, Some(f64::NAN), Some(f64::INFINITY)]),
            None
        );
        assert_eq!(best_index([Some(-1.0), Some(f64::NEG_INFINITY)]), Some(0));
        assert_eq!(best_index(std::iter::empty()), None);
    }

    #[test]
    fn an_ineligible_value_is_never_best() {
        use super::best_eligible_index;
        // The smallest value belongs to an unstable suspension (index 1): the next one wins.
        assert_eq!(
            best_eligible_index([Some(3.0), Some(0.1), Some(2.0)], |i| i != 1),
            Some(2)
        );
        assert_eq!(best_eligible_index([Some(3.0), Some(0.1)], |_| false), None);
        assert_eq!(
            best_eligible_index([None, Some(0.1), Some(2.0)], |i| i == 1),
            Some(1)
        );
    }
}
