//! Chart ranges: the finite hull of some values, the join of two hulls, and padding (with a limit on
//! magnitude so that spans stay finite).

/// Largest magnitude a chart range may have (keeps spans finite).
const RANGE_LIMIT: f64 = 1e150;

/// The finite hull of some values (a plain loop: a chart's series have thousands of samples, and at
/// the page's opt-level an iterator chain of filter and fold is not inlined).
pub(super) fn hull(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let mut acc: Option<(f64, f64)> = None;
    for v in values {
        if v.is_finite() {
            acc = Some(match acc {
                None => (v, v),
                Some((a, b)) => (a.min(v), b.max(v)),
            });
        }
    }
    acc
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
