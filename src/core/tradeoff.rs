//! The comfort / road-holding trade-off of the LQR: one design per point of a grid over two weights
//! (config key paths such as `lqr.limits.body_accel` or `lqr.q.0`), each with its random-road figures
//! ([`crate::core::random_road`]), and the Pareto front of aw against the tyre load.
//!
//! Every point is [`point`]: the scenario with the two keys set, the LQR designed on its nominal
//! vehicle, the LQR closed loop on its plant, and the stationary figures on its road. A design that
//! fails (no stabilising solution, an invalid weight) is a point without figures, shown as a gap.
//! [`Run`] computes the grid a few points at a time, so that a page can spread it over frames.

use crate::core::closed_loop;
use crate::core::lqr;
use crate::core::plant::Plant;
use crate::core::random_road::{self, CostWeights, RoadFigures, RoadModel};
use crate::core::scenario::{Scenario, Weighting};
use crate::core::Suspension;
use crate::error::{Error, Result};

/// Largest grid side.
pub const MAX_N: usize = 200;

/// One axis of the grid: `n` values of `key`, log-spaced from `lo` to `hi` (both included).
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

impl GridAxis {
    /// The axis's values, checked: 0 < lo ≤ hi, finite, 2 ≤ n ≤ [`MAX_N`].
    pub fn values(&self, n: usize) -> Result<Vec<f64>> {
        if !(self.lo.is_finite() && self.hi.is_finite() && self.lo > 0.0 && self.hi >= self.lo) {
            return Err(Error::OutOfRange {
                field: self.key.clone(),
                value: self.lo,
                range: format!(
                    "a range 0 < from ≤ to (finite) for a log-spaced grid, got {} … {}",
                    self.lo, self.hi
                ),
            });
        }
        if !(2..=MAX_N).contains(&n) {
            return Err(Error::OutOfRange {
                field: "--n".into(),
                value: n as f64,
                range: format!("between 2 and {MAX_N}"),
            });
        }
        let (a, b) = (self.lo.log10(), self.hi.log10());
        Ok((0..n)
            .map(|i| {
                if i == 0 {
                    self.lo
                } else if i == n - 1 {
                    self.hi
                } else {
                    crate::numeric::pow10(a + (b - a) * i as f64 / (n - 1) as f64)
                }
            })
            .collect())
    }
}

/// The LQR's random-road figures for `s` with `x_key = x` and `y_key = y`.
pub fn point(s: &Scenario, x_key: &str, x: f64, y_key: &str, y: f64) -> Result<RoadFigures> {
    let p = s.with_number(x_key, x)?.with_number(y_key, y)?;
    lqr_figures(&p)
}

/// The LQR's random-road figures of a scenario (designed on its nominal vehicle).
pub fn lqr_figures(s: &Scenario) -> Result<RoadFigures> {
    let design = lqr::design(&s.vehicle, &s.lqr)?;
    let cl = closed_loop::build(s, Suspension::Lqr, &design.k);
    random_road::figures(
        &cl,
        &s.plant_vehicle(),
        &RoadModel::of(&s.road),
        &CostWeights::of(&s.lqr),
        "lqr",
    )
}

/// One computed point of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub figures: std::result::Result<RoadFigures, Error>,
}

/// A grid computed a few points at a time (row by row: y outer, x inner).
#[derive(Debug, Clone)]
pub struct Run {
    pub base: Scenario,
    pub x: GridAxis,
    pub y: GridAxis,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// The points computed so far, in grid order.
    pub points: Vec<Point>,
}

impl Run {
    /// A run over an `n` × `n` grid; nothing is computed yet.
    pub fn new(base: &Scenario, x: GridAxis, y: GridAxis, n: usize) -> Result<Run> {
        base.validate()?;
        let xs = x.values(n)?;
        let ys = y.values(n)?;
        // Both keys must be numeric keys of the scenario, and two different ones (the y value would
        // overwrite the x value: a grid whose x axis does nothing).
        base.with_number(&x.key, xs[0])?;
        base.with_number(&y.key, ys[0])?;
        if x.key == y.key {
            return Err(Error::Parse {
                field: y.key.clone(),
                message: "is on both axes of the grid; the two axes need two different keys".into(),
            });
        }
        // An output limit that no axis sets must have a usable weight, or every design fails.
        let first = base
            .with_number(&x.key, xs[0])?
            .with_number(&y.key, ys[0])?;
        if first.lqr.weighting == Weighting::Output {
            lqr::output_weights(&Plant::new(&first.vehicle), &first.lqr)?;
        }
        Ok(Run {
            base: base.clone(),
            x,
            y,
            xs,
            ys,
            points: Vec::with_capacity(n * n),
        })
    }

    /// Grid points in all.
    pub fn total(&self) -> usize {
        self.xs.len() * self.ys.len()
    }

    pub fn is_complete(&self) -> bool {
        self.points.len() >= self.total()
    }

    /// The x and y values of the grid.
    pub fn axes(&self) -> (&[f64], &[f64]) {
        (&self.xs, &self.ys)
    }

    /// Computes up to `k` more points; returns how many it computed.
    pub fn step(&mut self, k: usize) -> usize {
        let mut done = 0;
        while done < k && !self.is_complete() {
            let i = self.points.len();
            let (x, y) = (self.xs[i % self.xs.len()], self.ys[i / self.xs.len()]);
            let figures = point(&self.base, &self.x.key, x, &self.y.key, y);
            self.points.push(Point { x, y, figures });
            done += 1;
        }
        done
    }

    /// Computes the whole grid.
    pub fn run_all(mut self) -> Run {
        while !self.is_complete() {
            self.step(usize::MAX);
        }
        self
    }
}

/// The indices of the points on the Pareto front of (tyre load, aw), both to be small: the points
/// that no other point beats on both. Sorted by increasing tyre load. Points without figures are
/// left out.
pub fn pareto_front(points: &[Point]) -> Vec<usize> {
    let mut ok: Vec<(usize, f64, f64)> = points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.figures.as_ref().ok().map(|f| (i, f.tyre_load, f.aw)))
        .collect();
    // A stable insertion sort by (tyre load, aw): a few hundred points, and no sort code in the page's
    // wasm.
    for k in 1..ok.len() {
        let mut j = k;
        while j > 0
            && ok[j]
                .1
                .total_cmp(&ok[j - 1].1)
                .then(ok[j].2.total_cmp(&ok[j - 1].2))
                .is_lt()
        {
            ok.swap(j, j - 1);
            j -= 1;
        }
    }
    let mut front = Vec::new();
    let mut best_aw = f64::INFINITY;
    for (i, _, aw) in ok {
        if aw < best_aw {
            front.push(i);
            best_aw = aw;
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(tyre: f64, aw: f64) -> Point {
        Point {
            x: 0.0,
            y: 0.0,
            figures: Ok(RoadFigures {
                aw,
                travel: 0.0,
                tyre_load: tyre,
                force: 0.0,
                lqr_cost: 0.0,
            }),
        }
    }

    #[test]
    fn the_front_keeps_only_undominated_points() {
        let pts = vec![
            pt(1.0, 5.0),
            pt(2.0, 3.0),
            pt(2.5, 4.0),
            pt(3.0, 1.0),
            pt(0.5, 9.0),
        ];
        assert_eq!(pareto_front(&pts), vec![4, 0, 1, 3]);
    }

    #[test]
    fn log_axis_has_its_ends_exactly() {
        let a = GridAxis {
            key: "lqr.q.0".into(),
            lo: 1e2,
            hi: 1e12,
        };
        let v = a.values(11).unwrap();
        assert_eq!(v[0], 1e2);
        assert_eq!(v[10], 1e12);
        assert!((v[5] / 1e7 - 1.0).abs() < 1e-14);
        assert!(a.values(1).is_err());
        let bad = GridAxis { lo: 0.0, ..a };
        assert!(bad.values(4).is_err());
    }
}
