//! Chart ranges: the finite hull of some values, the join of two hulls, and padding (with a limit on
//! magnitude so that spans stay finite).

/// Largest magnitude a chart range may have (keeps spans finite).
const RANGE_LIMIT: f64 = 1e150;

/// The finite hull of some values, and whether some value is NaN or infinite, in one pass (a plain
/// loop of comparisons: a chart's series have thousands of samples, and on wasm32 `f64::min` and
/// `max` are calls to `fmin` and `fmax`, which the page's opt-level does not inline). The comparisons
/// are those two functions' (a tie keeps the lower bound met last and the upper bound met first), so
/// the bounds are theirs to the sign of a zero.
pub(super) fn hull(values: impl IntoIterator<Item = f64>) -> (Option<(f64, f64)>, bool) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut nonfinite = false;
    for v in values {
        if v.is_finite() {
            lo = if lo < v { lo } else { v };
            hi = if hi < v { v } else { hi };
        } else {
            nonfinite = true;
        }
    }
    ((lo <= hi).then_some((lo, hi)), nonfinite)
}

pub(super) fn join(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, None) => a,
        (None, b) => b,
    }
}

/// Pads a range by `frac` of its span each side, widens a degenerate one and limits its magnitude.
pub(super) fn pad(r: Option<(f64, f64)>, frac: f64) -> (f64, f64) {
    let (lo, hi) = r.unwrap_or((0.0, 1.0));
    let (lo, hi) = (
        lo.clamp(-RANGE_LIMIT, RANGE_LIMIT),
        hi.clamp(-RANGE_LIMIT, RANGE_LIMIT),
    );
    let span = hi - lo;
    let m = lo.abs().max(hi.abs());
    if span <= 1e-12 * m || span == 0.0 {
        let half = if m > 0.0 { 0.1 * m } else { 1.0 };
        return (lo - half, hi + half);
    }
    (lo - frac * span, hi + frac * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hull by `f64::min` and `max` over the finite values, as it was computed before.
    fn by_min_max(values: &[f64]) -> Option<(f64, f64)> {
        values
            .iter()
            .filter(|v| v.is_finite())
            .fold(None, |acc, &v| match acc {
                None => Some((v, v)),
                Some((a, b)) => Some((a.min(v), b.max(v))),
            })
    }

    #[test]
    fn the_hull_is_that_of_the_finite_values() {
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        let cases: [&[f64]; 7] = [
            &[],
            &[nan, inf, -inf],
            &[3.5],
            &[nan, 2.0, -inf, -7.25, 1e300, inf],
            &[-1e-310, 5e-324, 0.0, 4.0, -4.0, 4.0],
            &[1.0, 1.0, 1.0],
            &[0.1, -0.2, 0.30000000000000004, -1e150, 2e150],
        ];
        for values in cases {
            let want = by_min_max(values);
            let (got, nonfinite) = hull(values.iter().copied());
            assert_eq!(got, want, "{values:?}");
            assert_eq!(
                nonfinite,
                values.iter().any(|v| !v.is_finite()),
                "{values:?}"
            );
        }
        // A seeded walk of 10,000 values, some of them NaN or infinite.
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let values: Vec<f64> = (0..10_000)
            .map(|i| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                match i % 997 {
                    0 => nan,
                    500 => -inf,
                    _ => (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0,
                }
            })
            .collect();
        assert_eq!(hull(values.iter().copied()), (by_min_max(&values), true));
    }

    #[test]
    fn a_tie_of_zeros_keeps_the_bounds_of_fmin_and_fmax() {
        // The lower bound is the zero met last, the upper one the zero met first, as wasm's `fmin`
        // and `fmax` give them (those are the bounds the page drew before).
        let h = hull([0.0, -0.0]).0.unwrap();
        assert!(h.0.is_sign_negative() && h.1.is_sign_positive());
        let h = hull([-0.0, 0.0]).0.unwrap();
        assert!(h.0.is_sign_positive() && h.1.is_sign_negative());
    }
}
