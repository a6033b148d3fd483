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
    let cols = columns.max(1);
    let bins = Bins::new(x0, x1, cols);
    if n <= PASS_THROUGH_PER_COLUMN.saturating_mul(cols) {
        return xs
            .iter()
            .zip(ys)
            .filter(|(x, y)| bins.valid(**x, **y))
            .map(|(x, y)| (*x, *y))
            .collect();
    }
    runs(xs, ys, &bins, ascending(xs))
}

/// Whether `xs` ascend (each at most the next, none NaN), as most series do (time, frequency).
fn ascending(xs: &[f64]) -> bool {
    let mut previous = f64::NEG_INFINITY;
    for &x in xs {
        if x >= previous {
            previous = x;
        } else {
            return false;
        }
    }
    true
}

/// The equal pixel-column bins of `[x0, x1]`.
struct Bins {
    x0: f64,
    x1: f64,
    width: f64,
    cols: usize,
}

impl Bins {
    fn new(x0: f64, x1: f64, cols: usize) -> Bins {
        Bins {
            x0,
            x1,
            width: x1 - x0,
            cols,
        }
    }

    /// Whether a point is drawn: x in the range, y finite (NaN fails every comparison, and an x in
    /// the finite range is finite).
    fn valid(&self, x: f64, y: f64) -> bool {
        x >= self.x0 && x <= self.x1 && y.is_finite()
    }

    /// The column of `x` in the range: column k covers [x0 + k·w/cols, x0 + (k+1)·w/cols); NaN
    /// (from a width too large for f64) goes to column 0. Monotone in `x`: each step rounds
    /// monotonically.
    fn column(&self, x: f64) -> usize {
        let colsf = self.cols as f64;
        let u = if self.width > 0.0 {
            ((x - self.x0) / self.width * colsf).floor()
        } else {
            0.0
        };
        if u >= colsf {
            self.cols - 1
        } else if u > 0.0 {
            u as usize
        } else {
            0
        }
    }

    /// A value at most `c`'s column whose distance below that column's upper edge is only rounding
    /// (infinite for the last column, −∞ if the estimate fails the check): every `x` up to it is
    /// in column `c` or before, by monotonicity.
    fn inside(&self, c: usize) -> f64 {
        if c + 1 >= self.cols {
            return f64::INFINITY;
        }
        let scale = self.x0.abs().max(self.x1.abs());
        let e = self.x0 + self.width * ((c + 1) as f64 / self.cols as f64)
            - 16.0 * f64::EPSILON * scale;
        if self.column(e) <= c {
            e
        } else {
            f64::NEG_INFINITY
        }
    }
}

/// The kept points of each run of consecutive valid points in one column.
///
/// If the x values ascend (`sorted`), the points in range are one slice, and a point whose x is at
/// most the run's [`Bins::inside`] is in the run's column without dividing: only points within
/// rounding of a column edge are binned exactly. The same runs either way.
fn runs(xs: &[f64], ys: &[f64], bins: &Bins, sorted: bool) -> Vec<(f64, f64)> {
    let (from, to) = if sorted {
        let from = xs.partition_point(|x| *x < bins.x0);
        (from, xs.partition_point(|x| *x <= bins.x1).max(from))
    } else {
        (0, xs.len())
    };
    let (xs_in, ys_in) = (&xs[..to], &ys[..to]);
    let mut out = Vec::with_capacity(4 * bins.cols);
    // The run in progress: its column (usize::MAX before the first point), its first, lowest, highest
    // and last point's index, and its least and greatest y.
    let mut run = Run {
        column: usize::MAX,
        first: 0,
        min: 0,
        max: 0,
        last: 0,
    };
    let (mut lo, mut hi, mut inside) = (0.0, 0.0, f64::NEG_INFINITY);
    for i in from..to {
        let (x, y) = (xs_in[i], ys_in[i]);
        if !bins.valid(x, y) {
            continue;
        }
        let column = if x <= inside {
            run.column
        } else {
            bins.column(x)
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
            if sorted {
                inside = bins.inside(column);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift), so that the cases need no crate.
    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Both ways of finding the runs of an ascending series agree point for point.
    fn agree(xs: &[f64], ys: &[f64], range: (f64, f64), cols: usize) {
        assert!(ascending(xs));
        let bins = Bins::new(range.0, range.1, cols);
        let fast = runs(xs, ys, &bins, true);
        let slow = runs(xs, ys, &bins, false);
        assert_eq!(fast.len(), slow.len(), "range {range:?}, {cols} columns");
        for (a, b) in fast.iter().zip(&slow) {
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits())
            );
        }
    }

    #[test]
    fn the_sorted_path_keeps_the_points_of_the_general_one() {
        let mut r = rng(1);
        for case in 0..400 {
            let cols = 1 + (r() * 900.0) as usize;
            let n = 4 * cols + 1 + (r() * 6000.0) as usize;
            let (x0, span) = match case % 4 {
                0 => (0.0, 5.0),
                1 => (-1e6 * r(), 1e-3 + 1e7 * r()),
                2 => (1e300 * (r() - 0.5), 1e295),
                _ => (-3e-310, 5e-310),
            };
            // Ascending x with repeats; some at a column's exact estimated edge.
            let mut xs: Vec<f64> = (0..n).map(|_| x0 + span * r()).collect();
            for (k, x) in xs.iter_mut().take(cols.min(50)).enumerate() {
                *x = x0 + span * (k as f64 / cols as f64);
            }
            xs.sort_by(f64::total_cmp);
            for i in (0..n).step_by(11) {
                xs[i] = xs[i.saturating_sub(1)];
            }
            let mut ys: Vec<f64> = (0..n).map(|_| r() - 0.5).collect();
            for i in (0..n).step_by(13 + case % 5) {
                ys[i] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0][i % 5];
            }
            let (lo, hi) = (xs[0], xs[n - 1]);
            agree(&xs, &ys, (lo, hi), cols);
            // A range that cuts the series, and one wider than it.
            let cut = (lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo));
            if cut.1 > cut.0 {
                agree(&xs, &ys, cut, cols);
            }
            agree(&xs, &ys, (lo - 0.1 * (hi - lo), hi + 0.2 * (hi - lo)), cols);
            // A width too large for f64: every point in column 0.
            agree(&xs, &ys, (-f64::MAX, f64::MAX), cols);
        }
    }

    #[test]
    fn ascending_needs_every_x_at_most_the_next() {
        assert!(ascending(&[]) && ascending(&[f64::NEG_INFINITY, -1.0, -1.0, 0.0, f64::INFINITY]));
        assert!(!ascending(&[0.0, 0.2, 0.1]));
        assert!(!ascending(&[0.0, f64::NAN, 0.3]));
        assert!(!ascending(&[f64::NAN]));
    }
}
