//! The trade-off map of the **Trade-off** tab, pure and tested natively (the page only wires it to
//! the DOM):
//! - which two LQR weights it sweeps: [`keys`] (the LQR group's log sliders that the weighting uses),
//!   [`default_axes`], [`axes_for`] and [`pick`] (the two selects never name the same key);
//! - its 24 × 24 grid ([`GRID_N`]), log-spaced over the two sliders' ranges ([`grid_axis`]), computed
//!   a time-boxed slice per animation frame ([`IncrementalTradeoff`]) and restarted when anything
//!   but the two swept weights changes ([`IncrementalTradeoff::is_for`]);
//! - the chart ([`chart`]): aw against the tyre load, coloured by RMS travel, the Pareto front, the
//!   passive car, the PID (when stable) and the current LQR, and the ISO 2631-1 comfort bands
//!   ([`COMFORT_BANDS`]);
//! - hovering and clicking a design: [`nearest`], [`tooltip`], [`IncrementalTradeoff::scenario_at`].

use plotters::style::RGBColor;

use crate::core::analysis::Analysis;
use crate::core::comfort::ComfortLabel;
use crate::core::scenario::{Scenario, Weighting};
use crate::core::tradeoff::{pareto_front, GridAxis, Run};
use crate::core::Suspension;
use crate::error::{Error, Result};
use crate::present::charts::{
    colour, Band, ChartLayout, MarkShape, MarkedPoint, ScatterPoint, TradeoffChart,
};
use crate::present::controls;
use crate::present::format::{html_escape, sig};

/// Designs per axis of the grid.
pub const GRID_N: usize = 24;

/// Milliseconds of grid computation per animation frame.
pub const SLICE_MS: f64 = 6.0;

/// The weights the map can sweep under weighting `w` (see [`controls::lqr_log_keys`]).
pub fn keys(w: Weighting) -> Vec<&'static str> {
    controls::lqr_log_keys(w)
}

/// The map's default axes: the limits on body acceleration (x) and tyre deflection (y) for output
/// weighting, q1 and q2 for state weighting.
pub fn default_axes(w: Weighting) -> (&'static str, &'static str) {
    match w {
        Weighting::State => ("lqr.q.0", "lqr.q.1"),
        Weighting::Output => ("lqr.limits.body_accel", "lqr.limits.tyre_defl"),
    }
}

/// The axes to use under weighting `w`: `current` if both are keys of `w` and differ, else the
/// defaults.
pub fn axes_for(w: Weighting, current: Option<(&str, &str)>) -> (String, String) {
    let ks = keys(w);
    match current {
        Some((x, y)) if x != y && ks.contains(&x) && ks.contains(&y) => (x.into(), y.into()),
        _ => {
            let (x, y) = default_axes(w);
            (x.into(), y.into())
        }
    }
}

/// The axes after the user chose `key` for the x axis (`x_changed`) or the y axis: choosing the
/// other axis's key swaps the two.
pub fn pick(axes: (&str, &str), x_changed: bool, key: &str) -> (String, String) {
    let (x, y) = axes;
    match (x_changed, key == y, key == x) {
        (true, true, _) => (y.into(), x.into()),
        (true, false, _) => (key.into(), y.into()),
        (false, _, true) => (y.into(), x.into()),
        (false, _, false) => (x.into(), key.into()),
    }
}

/// The label of a weight: its control's label and unit ("max body accel. (m/s²)").
pub fn key_label(key: &str) -> String {
    match controls::spec(key) {
        Some(s) if s.unit.is_empty() => s.label.to_string(),
        Some(s) => format!("{} ({})", s.label, s.unit),
        None => key.to_string(),
    }
}

/// The `<option>`s of an axis select: every key of `w`, `selected` selected.
pub fn key_options(w: Weighting, selected: &str) -> String {
    keys(w)
        .into_iter()
        .map(|k| {
            format!(
                "<option value=\"{k}\"{}>{}</option>",
                if k == selected { " selected" } else { "" },
                html_escape(&key_label(k))
            )
        })
        .collect()
}

/// The grid axis of a weight: its slider's whole range (a log slider's "0" stop left out).
pub fn grid_axis(key: &str) -> Result<GridAxis> {
    match controls::slider_range(key) {
        Some((lo, hi, true)) => Ok(GridAxis {
            key: key.into(),
            lo,
            hi,
        }),
        _ => Err(Error::Parse {
            field: key.into(),
            message: "is not a log-slider weight of the LQR".into(),
        }),
    }
}

/// What a grid depends on: the scenario with the two swept keys set to fixed values (their ranges'
/// lower ends), so that moving those two weights does not make the map stale.
pub fn grid_key(s: &Scenario, x: &str, y: &str) -> Scenario {
    let fixed = |s: &Scenario, k: &str| {
        controls::slider_range(k)
            .and_then(|(lo, _, _)| s.with_number(k, lo).ok())
            .unwrap_or_else(|| s.clone())
    };
    fixed(&fixed(s, x), y)
}

/// The map's grid, computed a slice at a time ([`crate::core::tradeoff::Run`] underneath: every point
/// is [`crate::core::tradeoff::point`]).
#[derive(Debug, Clone)]
pub struct IncrementalTradeoff {
    key: Scenario,
    pub run: Run,
    /// Milliseconds spent computing so far.
    pub compute_ms: f64,
}

impl IncrementalTradeoff {
    /// The grid of `s` over weights `x` and `y` (each over its slider's range); nothing computed yet.
    pub fn new(s: &Scenario, x: &str, y: &str) -> Result<IncrementalTradeoff> {
        if x == y {
            return Err(Error::Parse {
                field: y.into(),
                message: "the two axes of the trade-off map must be different weights".into(),
            });
        }
        let run = Run::new(s, grid_axis(x)?, grid_axis(y)?, GRID_N)?;
        Ok(IncrementalTradeoff {
            key: grid_key(s, x, y),
            run,
            compute_ms: 0.0,
        })
    }

    /// Whether this grid is the one of `s` over `x` and `y` (whatever the values of `x` and `y`).
    pub fn is_for(&self, s: &Scenario, x: &str, y: &str) -> bool {
        self.run.x.key == x && self.run.y.key == y && self.key == grid_key(s, x, y)
    }

    pub fn done(&self) -> usize {
        self.run.points.len()
    }

    pub fn total(&self) -> usize {
        self.run.total()
    }

    pub fn is_complete(&self) -> bool {
        self.run.is_complete()
    }

    /// Designs that failed (no stabilising solution, no stationary figures): gaps in the map.
    pub fn failed(&self) -> usize {
        self.run
            .points
            .iter()
            .filter(|p| p.figures.is_err())
            .count()
    }

    /// Computes at least one more point, then more until `budget_ms` has passed by the clock `now`
    /// (milliseconds); returns how many it computed.
    pub fn step_for(&mut self, now: &mut dyn FnMut() -> f64, budget_ms: f64) -> usize {
        let start = now();
        let mut n = 0;
        while !self.is_complete() {
            n += self.run.step(1);
            if now() - start >= budget_ms {
                break;
            }
        }
        self.compute_ms += now() - start;
        n
    }

    /// The scenario of design `i`: the grid's base with the two weights of that point.
    pub fn scenario_at(&self, i: usize) -> Result<Scenario> {
        let p = self.run.points.get(i).ok_or_else(|| Error::Parse {
            field: self.run.x.key.clone(),
            message: format!("no design {i} in the trade-off map"),
        })?;
        self.run
            .base
            .with_number(&self.run.x.key, p.x)?
            .with_number(&self.run.y.key, p.y)
    }
}

/// The comfort bands of ISO 2631-1 Annex C, shaded at the boundaries of
/// [`ComfortLabel::from_aw`] (0.315, 0.5, 0.8, 1.25, 2 m/s²; the standard's bands overlap) and
/// labelled with the standard's own ranges.
pub const COMFORT_BANDS: [(f64, f64, ComfortLabel, &str); 6] = [
    (0.0, 0.315, ComfortLabel::NotUncomfortable, "< 0.315"),
    (0.315, 0.5, ComfortLabel::ALittleUncomfortable, "0.315–0.63"),
    (0.5, 0.8, ComfortLabel::FairlyUncomfortable, "0.5–1"),
    (0.8, 1.25, ComfortLabel::Uncomfortable, "0.8–1.6"),
    (1.25, 2.0, ComfortLabel::VeryUncomfortable, "1.25–2.5"),
    (
        2.0,
        f64::INFINITY,
        ComfortLabel::ExtremelyUncomfortable,
        "> 2",
    ),
];

const BAND_COLOURS: [RGBColor; 6] = [
    RGBColor(0x1B, 0x7F, 0x3B),
    RGBColor(0x6A, 0x9F, 0x1F),
    RGBColor(0xB0, 0x8A, 0x00),
    RGBColor(0xD0, 0x6A, 0x00),
    RGBColor(0xC6, 0x28, 0x28),
    RGBColor(0x8E, 0x24, 0xAA),
];

/// The bands of the chart.
pub fn bands() -> Vec<Band> {
    COMFORT_BANDS
        .iter()
        .zip(BAND_COLOURS)
        .map(|((lo, hi, label, range), c)| Band {
            lo: *lo,
            hi: *hi,
            label: format!("{} ({range}) ", label.text()),
            colour: c,
        })
        .collect()
}

/// The chart of a grid (what is computed so far) and the analysis of the current scenario: its
/// passive car, its PID (only when stable: an unstable loop has no stationary figures) and its LQR.
pub fn chart(t: &IncrementalTradeoff, a: &Analysis) -> TradeoffChart {
    let run = &t.run;
    let points: Vec<ScatterPoint> = run
        .points
        .iter()
        .filter_map(|p| p.figures.as_ref().ok())
        .map(|f| ScatterPoint {
            x: f.tyre_load,
            y: f.aw,
            value: f.travel,
        })
        .collect();
    let front = pareto_front(&run.points)
        .into_iter()
        .filter_map(|i| run.points[i].figures.as_ref().ok())
        .map(|f| (f.tyre_load, f.aw))
        .collect();
    let shapes = [MarkShape::Square, MarkShape::Triangle, MarkShape::Diamond];
    let marked = Suspension::ALL
        .iter()
        .filter_map(|s| {
            let f = a.get(*s).random_road.as_ref().ok()?;
            let label = match s {
                Suspension::Lqr => "this LQR".to_string(),
                _ => s.label().to_string(),
            };
            Some(MarkedPoint {
                label,
                colour: colour(*s),
                shape: shapes[s.index()],
                x: f.tyre_load,
                y: f.aw,
            })
        })
        .collect();
    let progress = if t.is_complete() {
        String::new()
    } else {
        format!(" (computing {}/{})", t.done(), t.total())
    };
    let road = &a.scenario.road;
    TradeoffChart {
        title: format!(
            "LQR designs over {} × {}, class {} at {} km/h{progress}",
            short_label(&run.x.key),
            short_label(&run.y.key),
            road.class.key(),
            crate::present::format::round_trip(road.speed_kmh)
        ),
        x_label: "dynamic tyre load (RMS / static load)".into(),
        y_label: "aw (m/s², ISO 2631-1)".into(),
        value_label: "travel (mm)".into(),
        value_scale: 1000.0,
        points,
        front,
        marked,
        bands: bands(),
    }
}

fn short_label(key: &str) -> &str {
    controls::spec(key).map_or(key, |s| s.label)
}

/// The computed design nearest to pixel (`px`, `py`) of the drawn map, within `radius` pixels.
pub fn nearest(
    t: &IncrementalTradeoff,
    layout: &ChartLayout,
    px: f64,
    py: f64,
    radius: f64,
) -> Option<usize> {
    if !layout.contains(px, py) {
        return None;
    }
    t.run
        .points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let f = p.figures.as_ref().ok()?;
            let (x, y) = layout.to_pixel(f.tyre_load, f.aw);
            let d = crate::numeric::hypot(x - px, y - py);
            (d.is_finite() && d <= radius).then_some((i, d))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// The tooltip of design `i`: its two weights and its figures (plain text, one item a line).
pub fn tooltip(t: &IncrementalTradeoff, i: usize) -> String {
    let Some(p) = t.run.points.get(i) else {
        return String::new();
    };
    let mut lines = vec![
        format!("{} = {}", key_label(&t.run.x.key), sig(p.x, 3)),
        format!("{} = {}", key_label(&t.run.y.key), sig(p.y, 3)),
    ];
    match &p.figures {
        Ok(f) => {
            lines.push(format!(
                "aw {:.3} m/s² ({})",
                f.aw,
                ComfortLabel::from_aw(f.aw).text()
            ));
            lines.push(format!("tyre load {:.3}", f.tyre_load));
            lines.push(format!("RMS travel {:.2} mm", 1000.0 * f.travel));
            lines.push(format!("RMS force {:.0} N", f.force));
            lines.push(format!("cost J {}", sig(f.lqr_cost, 3)));
        }
        Err(e) => lines.push(format!("no design: {e}")),
    }
    lines.push("click to use these weights".into());
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::tradeoff::point;

    fn output() -> Scenario {
        let mut s = Scenario::default();
        s.lqr.weighting = Weighting::Output;
        s
    }

    #[test]
    fn the_axes_follow_the_weighting_and_never_coincide() {
        assert_eq!(
            axes_for(Weighting::State, None),
            ("lqr.q.0".to_string(), "lqr.q.1".to_string())
        );
        assert_eq!(
            axes_for(Weighting::Output, Some(("lqr.q.0", "lqr.q.1"))),
            (
                "lqr.limits.body_accel".to_string(),
                "lqr.limits.tyre_defl".to_string()
            )
        );
        assert_eq!(
            axes_for(Weighting::State, Some(("lqr.r", "lqr.q.2"))),
            ("lqr.r".to_string(), "lqr.q.2".to_string())
        );
        assert_eq!(
            axes_for(Weighting::State, Some(("lqr.r", "lqr.r"))).0,
            "lqr.q.0"
        );
        for w in [Weighting::State, Weighting::Output] {
            let (x, y) = default_axes(w);
            assert!(keys(w).contains(&x) && keys(w).contains(&y) && x != y);
            let o = key_options(w, y);
            assert_eq!(o.matches("<option ").count(), keys(w).len());
            assert_eq!(o.matches(" selected").count(), 1);
            assert!(o.contains(&format!("<option value=\"{y}\" selected>")));
        }
        let a = ("lqr.q.0", "lqr.q.1");
        assert_eq!(pick(a, true, "lqr.r"), ("lqr.r".into(), "lqr.q.1".into()));
        assert_eq!(
            pick(a, true, "lqr.q.1"),
            ("lqr.q.1".into(), "lqr.q.0".into())
        );
        assert_eq!(
            pick(a, false, "lqr.q.0"),
            ("lqr.q.1".into(), "lqr.q.0".into())
        );
        assert_eq!(
            pick(a, false, "lqr.q.3"),
            ("lqr.q.0".into(), "lqr.q.3".into())
        );
        assert_eq!(key_label("lqr.limits.body_accel"), "max body accel. (m/s²)");
        assert_eq!(key_label("lqr.q.0"), "q1 (travel)");
        assert!(grid_axis("vehicle.sprung_mass").is_err());
        assert!(IncrementalTradeoff::new(&output(), "lqr.q.0", "lqr.q.0").is_err());
    }

    #[test]
    fn the_grid_equals_the_core_points_and_goes_stale_on_other_keys_only() {
        let s = output();
        let (x, y) = default_axes(Weighting::Output);
        let mut t = IncrementalTradeoff::new(&s, x, y).unwrap();
        assert_eq!((t.done(), t.total()), (0, GRID_N * GRID_N));
        // A clock that advances 1 ms per reading: a 4 ms budget computes a few points per slice.
        let mut ms = 0.0;
        let mut clock = || {
            ms += 1.0;
            ms
        };
        let mut slices = 0;
        while !t.is_complete() {
            let n = t.step_for(&mut clock, SLICE_MS);
            assert!((1..=6).contains(&n), "{n}");
            slices += 1;
        }
        assert!(slices >= GRID_N * GRID_N / 6);
        assert_eq!(t.step_for(&mut clock, SLICE_MS), 0);
        assert!(t.compute_ms > 0.0);
        // The axes are the sliders' whole ranges, log-spaced, ends included.
        let (xs, ys) = t.run.axes();
        assert_eq!((xs[0], xs[GRID_N - 1]), (1e-2, 1e2));
        assert_eq!((ys[0], ys[GRID_N - 1]), (1e-4, 1e-1));
        for i in [0, 37, 300, 575] {
            let p = &t.run.points[i];
            assert_eq!(p.figures, point(&s, x, p.x, y, p.y), "{i}");
            let at = t.scenario_at(i).unwrap();
            assert_eq!(at.lqr.limits.body_accel, p.x);
            assert_eq!(at.lqr.limits.tyre_defl, p.y);
            let lqr = Analysis::run(&at)
                .unwrap()
                .get(Suspension::Lqr)
                .random_road
                .clone();
            assert_eq!(lqr, p.figures, "{i}");
        }
        assert!(t.scenario_at(9999).is_err());
        // Moving the swept weights keeps the grid; anything else makes it stale.
        let moved = s.with_number(x, 0.3).unwrap().with_number(y, 0.01).unwrap();
        assert!(t.is_for(&moved, x, y));
        assert!(!t.is_for(&moved, y, x));
        let mut other = s.clone();
        other.road.speed_kmh = 90.0;
        assert!(!t.is_for(&other, x, y));
        let mut other = s.clone();
        other.lqr.limits.force = 500.0;
        assert!(!t.is_for(&other, x, y));

        // The chart: every good design a point, the front, the marked designs and the bands.
        let a = Analysis::run(&s).unwrap();
        let c = chart(&t, &a);
        assert_eq!(c.points.len(), t.done() - t.failed());
        assert!(
            c.front.len() >= 2
                && c.front
                    .windows(2)
                    .all(|w| w[0].0 <= w[1].0 && w[0].1 > w[1].1)
        );
        // The paper's PID is unstable: passive and LQR only.
        let labels: Vec<&str> = c.marked.iter().map(|m| m.label.as_str()).collect();
        assert_eq!(labels, ["Passive", "this LQR"]);
        let lqr = a.get(Suspension::Lqr).random_road.as_ref().unwrap();
        assert_eq!((c.marked[1].x, c.marked[1].y), (lqr.tyre_load, lqr.aw));
        assert!(!c.title.contains("computing"));
        assert!(c.title.contains("class C at 72 km/h"), "{}", c.title);
        assert_eq!(c.bands.len(), 6);

        // Hovering: the nearest design within the radius, and its tooltip.
        let layout = ChartLayout {
            x: crate::present::charts::Axis {
                scale: crate::present::charts::Scale::Log10,
                range: (0.01, 10.0),
                pixels: (0, 600),
            },
            y: crate::present::charts::Axis {
                scale: crate::present::charts::Scale::Log10,
                range: (0.01, 10.0),
                pixels: (600, 0),
            },
            y2: None,
            plot: (0, 0, 600, 600),
        };
        let i = 300;
        let f = t.run.points[i].figures.as_ref().unwrap();
        let (px, py) = layout.to_pixel(f.tyre_load, f.aw);
        let got = nearest(&t, &layout, px, py, 6.0).unwrap();
        let g = t.run.points[got].figures.as_ref().unwrap();
        let (gx, gy) = layout.to_pixel(g.tyre_load, g.aw);
        assert!(
            crate::numeric::hypot(gx - px, gy - py) <= 1e-9,
            "{got} is not at the pixel of {i}"
        );
        assert_eq!(nearest(&t, &layout, -5.0, 5.0, 6.0), None);
        let tip = tooltip(&t, i);
        assert!(
            tip.starts_with(&format!(
                "max body accel. (m/s²) = {}",
                sig(t.run.points[i].x, 3)
            )),
            "{tip}"
        );
        assert!(tip.contains(&format!("aw {:.3} m/s²", f.aw)), "{tip}");
        assert!(tip.contains("tyre load") && tip.contains("RMS travel") && tip.contains("cost J"));
        assert_eq!(tooltip(&t, 99_999), "");
    }

    #[test]
    fn the_bands_are_the_comfort_labels() {
        for (lo, hi, label, _) in COMFORT_BANDS {
            let mid = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * lo
            };
            assert_eq!(ComfortLabel::from_aw(mid), label);
            assert_eq!(ComfortLabel::from_aw(lo.max(1e-9)), label);
        }
        for w in COMFORT_BANDS.windows(2) {
            assert_eq!(w[0].1, w[1].0);
        }
        let b = bands();
        assert!(b[1]
            .label
            .starts_with("a little uncomfortable (0.315–0.63)"));
    }

    #[test]
    fn a_stable_pid_is_marked_and_a_grid_of_failures_draws_gaps() {
        let mut s = output();
        // Tame PID gains: a stable loop, so it has stationary figures and a mark.
        s.pid.body.kp = 1000.0;
        s.pid.body.ki = 0.0;
        s.pid.body.kd = 0.0;
        s.pid.travel.enabled = false;
        let a = Analysis::run(&s).unwrap();
        assert!(a.get(Suspension::Pid).random_road.is_ok());
        let mut t = IncrementalTradeoff::new(&s, "lqr.limits.travel", "lqr.limits.force").unwrap();
        let mut ms = 0.0;
        t.step_for(
            &mut || {
                ms += 0.5;
                ms
            },
            3.0,
        );
        let c = chart(&t, &a);
        assert_eq!(c.marked.len(), 3);
        assert!(c.title.contains("(computing"), "{}", c.title);
        assert_eq!(c.points.len(), t.done() - t.failed());
    }
}
