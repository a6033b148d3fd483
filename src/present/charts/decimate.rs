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
/// A series of at most [`PASS_THROUGH_PER_COLUMN`] samples per column (counting every sample) is
/// returned whole, less its invalid points.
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
    // NaN fails every comparison; x within the finite range is finite.
    let valid = |x: f64, y: f64| x >= x0 && x <= x1 && y.is_finite();
    let cols = columns.max(1);
    if n <= PASS_THROUGH_PER_COLUMN.saturating_mul(cols) {
        return xs
            .iter()
            .zip(ys)
            .filter(|(x, y)| valid(**x, **y))
            .map(|(x, y)| (*x, *y))
            .collect();
    }
    let width = x1 - x0;
    let (colsf, last_col) = (cols as f64, cols - 1);
    let mut out = Vec::with_capacity(4 * cols);
    // The run in progress: its column (usize::MAX before the first point), its first, lowest, highest
    // and last point's index, and its least and greatest y.
    let mut run = Run {
        column: usize::MAX,
        first: 0,
        min: 0,
        max: 0,
        last: 0,
    };
    let (mut lo, mut hi) = (0.0, 0.0);
    for (i, (&x, &y)) in xs.iter().zip(ys).enumerate() {
        if !valid(x, y) {
            continue;
        }
        // Column k covers [x0 + k·w/cols, x0 + (k+1)·w/cols); NaN (from a width too large for f64)
        // goes to column 0.
        let u = if width > 0.0 {
            ((x - x0) / width * colsf).floor()
        } else {
            0.0
        };
        let column = if u >= colsf {
            last_col
        } else if u > 0.0 {
            u as usize
        } else {
            0
        };
        if column == run.column {
            if y < lo {
                (run.min, lo) = (i, y);
            }
            if y > hi {
                (run.max, hi) = (i, y);
            }
            run.last = i;
        } else {
            if run.column != usize::MAX {
                run.push(xs, ys, &mut out);
            }
            run = Run {
                column,
                first: i,
                min: i,
                max: i,
                last: i,
            };
            (lo, hi) = (y, y);
        }
    }
    if run.column != usize::MAX {
        run.push(xs, ys, &mut out);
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
