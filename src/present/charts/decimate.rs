//! Decimation of a series to the pixel columns it covers: per column, the first, lowest, highest and
//! last point, so that a line through the result draws the same envelope as a line through them all.

/// Below this many points per column a series is drawn whole: decimating would save little.
pub const PASS_THROUGH_PER_COLUMN: usize = 4;

/// Decimates a series to the `columns` pixel columns (equal bins of `x_range`) it covers.
///
/// Of the points with finite x and y and x in `x_range` (others are dropped), it keeps, in their
/// original order, for each run of consecutive points in one column: the first, the one of least y,
/// the one of greatest y and the last (at most four; fewer where they coincide). Within a column a
/// line through these spans exactly the same y interval as a line through all the run's points, and
/// the segments between columns are the original ones, so the drawn envelope is unchanged at one bin
/// per pixel column; every extreme and both ends are kept exactly.
///
/// When there are at most [`PASS_THROUGH_PER_COLUMN`] points per column, all of them are returned.
/// A reversed range is put in order; a non-finite range gives nothing; zero columns count as one.
pub fn decimate(xs: &[f64], ys: &[f64], x_range: (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let (x0, x1) = if x_range.0 <= x_range.1 {
        x_range
    } else {
        (x_range.1, x_range.0)
    };
    if !(x0.is_finite() && x1.is_finite()) {
        return Vec::new();
    }
    let n = xs.len().min(ys.len());
    let (xs, ys) = (&xs[..n], &ys[..n]);
    let valid = |i: usize| {
        let (x, y) = (xs[i], ys[i]);
        x.is_finite() && y.is_finite() && x >= x0 && x <= x1
    };
    let cols = columns.max(1);
    let count = (0..n).filter(|&i| valid(i)).count();
    if count <= PASS_THROUGH_PER_COLUMN.saturating_mul(cols) {
        return (0..n)
            .filter(|&i| valid(i))
            .map(|i| (xs[i], ys[i]))
            .collect();
    }
    let width = x1 - x0;
    let last_col = (cols - 1) as f64;
    // Column k covers [x0 + k·w/cols, x0 + (k+1)·w/cols); NaN (from a width too large for f64) goes
    // to column 0 through `as`.
    let column = |x: f64| {
        if width > 0.0 {
            ((x - x0) / width * cols as f64)
                .floor()
                .clamp(0.0, last_col) as usize
        } else {
            0
        }
    };
    let mut out = Vec::with_capacity(4 * cols);
    let mut run: Option<Run> = None;
    for i in (0..n).filter(|&i| valid(i)) {
        let c = column(xs[i]);
        match &mut run {
            Some(r) if r.column == c => {
                if ys[i] < ys[r.min] {
                    r.min = i;
                }
                if ys[i] > ys[r.max] {
                    r.max = i;
                }
                r.last = i;
            }
            _ => {
                if let Some(r) = run.take() {
                    r.push(xs, ys, &mut out);
                }
                run = Some(Run {
                    column: c,
                    first: i,
                    min: i,
                    max: i,
                    last: i,
                });
            }
        }
    }
    if let Some(r) = run {
        r.push(xs, ys, &mut out);
    }
    out
}

/// A run of consecutive points in one column: the indices of its first, lowest, highest and last.
struct Run {
    column: usize,
    first: usize,
    min: usize,
    max: usize,
    last: usize,
}

impl Run {
    /// Appends the run's kept points, in their original order, each once.
    fn push(&self, xs: &[f64], ys: &[f64], out: &mut Vec<(f64, f64)>) {
        let (lo, hi) = if self.min <= self.max {
            (self.min, self.max)
        } else {
            (self.max, self.min)
        };
        let mut prev = None;
        for i in [self.first, lo, hi, self.last] {
            if prev != Some(i) {
                out.push((xs[i], ys[i]));
                prev = Some(i);
            }
        }
    }
}
