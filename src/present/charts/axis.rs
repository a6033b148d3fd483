//! Axes and the data ↔ pixel mapping: the public [`Scale`], [`Axis`] and [`ChartLayout`], and the
//! plotters coordinate `TickAxis` that carries our own ticks and labels.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

use super::ticks::{linear_ticks, log_ticks, symlog_ticks, MAX_TICKS};

/// The scale of one axis. Charts are drawn in the transformed coordinate u = forward(v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    Linear,
    /// u = log10 v (v > 0 only).
    Log10,
    /// u = asinh(v / s0): linear near 0, logarithmic for |v| ≫ s0, defined for every real v.
    SymLog {
        s0: f64,
    },
}

impl Scale {
    /// Data value → plotted coordinate (NaN where undefined, e.g. log of v ≤ 0).
    pub fn forward(self, v: f64) -> f64 {
        match self {
            Scale::Linear => v,
            Scale::Log10 => {
                if v > 0.0 {
                    v.log10()
                } else {
                    f64::NAN
                }
            }
            Scale::SymLog { s0 } => (v / s0).asinh(),
        }
    }

    /// Plotted coordinate → data value.
    pub fn inverse(self, u: f64) -> f64 {
        match self {
            Scale::Linear => u,
            Scale::Log10 => crate::numeric::pow10(u),
            Scale::SymLog { s0 } => s0 * u.sinh(),
        }
    }
}

/// One axis of a drawn chart: its scale, its data range and the device pixels of the range's ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub scale: Scale,
    /// Data range (start, end), in data units.
    pub range: (f64, f64),
    /// Pixels of `range.0` and `range.1` (for a y axis the first is the bottom).
    pub pixels: (i32, i32),
}

impl Axis {
    fn u_range(&self) -> (f64, f64) {
        (
            self.scale.forward(self.range.0),
            self.scale.forward(self.range.1),
        )
    }

    /// The (unrounded) pixel of data value `v`; NaN where the scale is undefined.
    pub fn to_pixel(&self, v: f64) -> f64 {
        let (a, b) = self.u_range();
        if b == a {
            return self.pixels.0 as f64;
        }
        let t = (self.scale.forward(v) - a) / (b - a);
        self.pixels.0 as f64 + t * (self.pixels.1 - self.pixels.0) as f64
    }

    /// The data value at pixel `p`.
    pub fn from_pixel(&self, p: f64) -> f64 {
        let (a, b) = self.u_range();
        let len = (self.pixels.1 - self.pixels.0) as f64;
        if len == 0.0 {
            return self.range.0;
        }
        self.scale
            .inverse(a + (p - self.pixels.0 as f64) / len * (b - a))
    }
}

impl Default for Axis {
    fn default() -> Self {
        Axis {
            scale: Scale::Linear,
            range: (0.0, 1.0),
            pixels: (0, 0),
        }
    }
}

/// Where a chart put its data, in device pixels of the backend (absolute, not relative to the area).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChartLayout {
    pub x: Axis,
    pub y: Axis,
    /// The secondary (right) y axis, if any (the road in [`draw_time`](super::draw_time)).
    pub y2: Option<Axis>,
    /// The plotting rectangle: left, top, right, bottom (inclusive). All zero when nothing was drawn.
    pub plot: (i32, i32, i32, i32),
}

impl ChartLayout {
    /// Data (x, y) → pixel (unrounded).
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (self.x.to_pixel(x), self.y.to_pixel(y))
    }

    /// Pixel → data (x, y).
    pub fn from_pixel(&self, px: f64, py: f64) -> (f64, f64) {
        (self.x.from_pixel(px), self.y.from_pixel(py))
    }

    /// Whether the pixel lies in the plotting rectangle.
    pub fn contains(&self, px: f64, py: f64) -> bool {
        let (l, t, r, b) = self.plot;
        r > l && px >= l as f64 && px <= r as f64 && py >= t as f64 && py <= b as f64
    }
}

/// A plotters coordinate over the transformed range [lo, hi] with our own ticks and labels.
#[derive(Debug, Clone)]
pub(super) struct TickAxis {
    pub(super) scale: Scale,
    pub(super) lo: f64,
    pub(super) hi: f64,
    /// (u, label).
    pub(super) ticks: Vec<(f64, String)>,
    pub(super) desc: String,
}

impl TickAxis {
    pub(super) fn new(scale: Scale, (lo, hi): (f64, f64), desc: impl Into<String>) -> TickAxis {
        let ticks = match scale {
            Scale::Linear => linear_ticks(lo, hi, MAX_TICKS),
            Scale::Log10 => log_ticks(lo, hi, MAX_TICKS),
            Scale::SymLog { s0 } => symlog_ticks(lo, hi, s0, MAX_TICKS),
        };
        TickAxis {
            scale,
            lo,
            hi,
            ticks,
            desc: desc.into(),
        }
    }

    /// An axis with no ticks (the schematic).
    pub(super) fn bare(lo: f64, hi: f64) -> TickAxis {
        TickAxis {
            scale: Scale::Linear,
            lo,
            hi,
            ticks: Vec::new(),
            desc: String::new(),
        }
    }

    pub(super) fn axis(&self, pixels: (i32, i32)) -> Axis {
        Axis {
            scale: self.scale,
            range: (self.scale.inverse(self.lo), self.scale.inverse(self.hi)),
            pixels,
        }
    }

    /// Widest tick label, in characters.
    pub(super) fn label_chars(&self) -> usize {
        self.ticks
            .iter()
            .map(|(_, s)| s.chars().count())
            .max()
            .unwrap_or(1)
    }
}

impl Ranged for TickAxis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let len = (limit.1 - limit.0) as f64;
        if self.hi == self.lo || !v.is_finite() {
            return limit.0;
        }
        let p = limit.0 as f64 + (v - self.lo) / (self.hi - self.lo) * len;
        p.clamp(-1.0e7, 1.0e7).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.iter().map(|(u, _)| *u).collect()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for TickAxis {
    fn format(v: &f64) -> String {
        format!("{v}")
    }

    fn format_ext(&self, v: &f64) -> String {
        self.ticks
            .iter()
            .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
            .map(|(_, s)| s.clone())
            .unwrap_or_default()
    }
}
