//! The trade-off map: one dot per LQR design on log–log axes (road holding x, comfort y), coloured
//! by a third figure with its colour bar, the Pareto front as a line, a few marked designs (passive,
//! PID, the current LQR) and horizontal comfort bands behind everything.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{ChartLayout, Scale, TickAxis};
use super::error::ChartError;
use super::frame::{clear, frame, polyline, Plot};
use super::legend::{legend, LegendEntry, Swatch};
use super::range::{hull, pad};
use super::style::Style;
use super::ticks::linear_ticks;

/// One design of the map: x and y in data units, `value` the figure that colours it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScatterPoint {
    pub x: f64,
    pub y: f64,
    pub value: f64,
}

/// How a marked design is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkShape {
    Square,
    Triangle,
    Diamond,
}

/// A marked design (passive, PID, the current LQR).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkedPoint {
    pub label: String,
    pub colour: RGBColor,
    pub shape: MarkShape,
    pub x: f64,
    pub y: f64,
}

/// A horizontal band of y values, shaded behind the points and labelled at the plot's right edge.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub lo: f64,
    pub hi: f64,
    pub label: String,
    pub colour: RGBColor,
}

/// The trade-off map (both axes log10).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TradeoffChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// What colours the points, with its unit (the colour bar's title).
    pub value_label: String,
    /// The colour bar shows `value × value_scale` (e.g. 1000 for metres shown in mm).
    pub value_scale: f64,
    pub points: Vec<ScatterPoint>,
    /// The Pareto front, sorted by x.
    pub front: Vec<(f64, f64)>,
    pub marked: Vec<MarkedPoint>,
    pub bands: Vec<Band>,
}

/// The colour of `t` ∈ [0, 1] on a perceptually ordered map (viridis, 5 stops, linear between them);
/// out-of-range and NaN values are clamped (NaN to 0).
pub fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (0x44, 0x01, 0x54),
        (0x3B, 0x52, 0x8B),
        (0x21, 0x91, 0x8C),
        (0x5E, 0xC9, 0x62),
        (0xFD, 0xE7, 0x25),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let u = t * (STOPS.len() - 1) as f64;
    let i = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: u8, y: u8| (x as f64 + f * (y as f64 - x as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The range of the colour values (finite ones), widened when degenerate.
pub fn value_range(points: &[ScatterPoint]) -> (f64, f64) {
    let (lo, hi) = hull(points.iter().map(|p| p.value)).0.unwrap_or((0.0, 1.0));
    if hi > lo {
        (lo, hi)
    } else {
        (
            lo - 0.5 * lo.abs().max(1e-12),
            hi + 0.5 * hi.abs().max(1e-12),
        )
    }
}

fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = hull(values.filter(|v| *v > 0.0).map(f64::log10))
        .0
        .unwrap_or((-1.0, 0.0));
    let span = (hi - lo).max(0.2);
    let mid = 0.5 * (lo + hi);
    pad(Some((mid - 0.5 * span, mid + 0.5 * span)), 0.04)
}

/// The small marker shapes, in pixel offsets around the point.
fn marker<DB: DrawingBackend>(
    plot: &Plot<DB>,
    at: (f64, f64),
    m: &MarkedPoint,
    style: &Style,
) -> Result<(), ChartError> {
    // Outlines only (a thick one in the design's colour inside a thin dark one, the dots showing through): the same element
    // type as the pole markers, so no polygon filling code in the page.
    let r = style.px(6.5).round() as i32;
    let shape = |r: i32| -> Vec<(i32, i32)> {
        match m.shape {
            MarkShape::Square => vec![(-r, -r), (r, -r), (r, r), (-r, r), (-r, -r)],
            MarkShape::Triangle => vec![(0, -r - 1), (r + 1, r), (-r - 1, r), (0, -r - 1)],
            MarkShape::Diamond => vec![
                (0, -r - 2),
                (r + 2, 0),
                (0, r + 2),
                (-r - 2, 0),
                (0, -r - 2),
            ],
        }
    };
    let outer = style.fg().stroke_width(style.stroke(1.2));
    plot.draw(&(EmptyElement::at(at) + PathElement::new(shape(r + 2), outer)))?;
    let thick = m.colour.stroke_width(style.stroke(3.0));
    plot.draw(&(EmptyElement::at(at) + PathElement::new(shape(r), thick)))?;
    Ok(())
}

/// Draws the map: the bands, the points (each a filled circle of its colour), the Pareto front, the
/// marked designs, a legend and, right of the plot, the colour bar. The layout maps data (x, y) to
/// pixels (both axes [`Scale::Log10`]); values ≤ 0 or non-finite are not drawn.
#[inline(never)]
pub fn draw_tradeoff<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &TradeoffChart,
    style: &Style,
) -> Result<ChartLayout, ChartError> {
    if clear(area, style)? {
        return Ok(ChartLayout::default());
    }
    let ok = |x: f64, y: f64| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite();
    let xs = chart
        .points
        .iter()
        .map(|p| (p.x, p.y))
        .chain(chart.marked.iter().map(|m| (m.x, m.y)))
        .filter(|(x, y)| ok(*x, *y));
    let (xv, yv): (Vec<f64>, Vec<f64>) = xs.unzip();
    let xr = log_range(xv.into_iter());
    let yr = log_range(yv.into_iter());
    let (w, _) = area.dim_in_pixel();
    let bar_w = style.px(74.0).round() as u32;
    let (main, bar) = if w > 3 * bar_w {
        let (m, b) = area.split_horizontally(w - bar_w);
        (m, Some(b))
    } else {
        (area.clone(), None)
    };
    let x_axis = TickAxis::new(Scale::Log10, xr, chart.x_label.clone());
    let y_axis = TickAxis::new(Scale::Log10, yr, chart.y_label.clone());
    let Some((plot, layout)) = frame(&main, &chart.title, &x_axis, &y_axis, None, style)? else {
        return Ok(ChartLayout::default());
    };
    let (xlo, xhi, ylo, yhi) = (x_axis.lo, x_axis.hi, y_axis.lo, y_axis.hi);

    // Bands, with their labels at the right edge where there is room (the legend avoids them).
    let font = style.font_size(0.8);
    let mut labels: Vec<(f64, f64)> = Vec::new();
    for b in &chart.bands {
        let lo = if b.lo > 0.0 {
            b.lo.log10().max(ylo)
        } else {
            ylo
        };
        let hi = if b.hi.is_finite() {
            b.hi.log10().min(yhi)
        } else {
            yhi
        };
        if hi.is_nan() || lo.is_nan() || hi <= lo {
            continue;
        }
        plot.draw(&Rectangle::new(
            [(xlo, hi), (xhi, lo)],
            b.colour.mix(0.16).filled(),
        ))?;
        let px = layout.y.to_pixel(crate::numeric::pow10(lo))
            - layout.y.to_pixel(crate::numeric::pow10(hi));
        if px.abs() > 1.3 * font && !b.label.is_empty() {
            // The label's extent, as points for the legend to avoid (about 0.55 em a character).
            let width = b.label.chars().count() as f64 * 0.55 * font;
            let (x0, x1) = (
                layout.x.to_pixel(crate::numeric::pow10(xhi)) - width,
                layout.x.to_pixel(crate::numeric::pow10(xhi)),
            );
            for k in 0..=8 {
                let px = x0 + (x1 - x0) * k as f64 / 8.0;
                labels.push((layout.x.from_pixel(px).log10(), 0.5 * (lo + hi)));
            }
            plot.draw(&Text::new(
                b.label.clone(),
                (xhi, 0.5 * (lo + hi)),
                (FontFamily::SansSerif, font)
                    .into_font()
                    .color(&b.colour.mix(0.9))
                    .pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
    }

    // Points.
    let (vlo, vhi) = value_range(&chart.points);
    let r = style.px(3.2).round().max(1.0) as u32;
    let mut drawn: Vec<(f64, f64)> = Vec::with_capacity(chart.points.len());
    for p in &chart.points {
        if !ok(p.x, p.y) {
            continue;
        }
        let at = (p.x.log10(), p.y.log10());
        drawn.push(at);
        let c = colour_map((p.value - vlo) / (vhi - vlo));
        plot.draw(&Circle::new(at, r, c.filled()))?;
    }

    // The Pareto front.
    let front: Vec<(f64, f64)> = chart
        .front
        .iter()
        .filter(|(x, y)| ok(*x, *y))
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect();
    polyline(
        &plot,
        front.clone(),
        style.fg().stroke_width(style.stroke(1.8)),
        None,
    )?;

    // Marked designs.
    for m in &chart.marked {
        if ok(m.x, m.y) {
            let at = (m.x.log10(), m.y.log10());
            drawn.push(at);
            marker(&plot, at, m, style)?;
        }
    }

    let mut entries: Vec<LegendEntry> = chart
        .marked
        .iter()
        .map(|m| LegendEntry {
            label: m.label.clone(),
            colour: m.colour,
            swatch: Swatch::Block,
        })
        .collect();
    if front.len() >= 2 {
        entries.push(LegendEntry {
            label: "Pareto front".into(),
            colour: style.fg(),
            swatch: Swatch::Line { dashed: false },
        });
    }
    drawn.extend(front);
    drawn.extend(labels);
    legend(&plot, &entries, style, &drawn)?;

    if let Some(bar) = bar {
        colour_bar(&bar, &layout, chart, (vlo, vhi), style)?;
    }
    Ok(layout)
}

/// The colour bar in its own area, aligned with the plot's top and bottom (absolute pixels of
/// `layout`).
fn colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    layout: &ChartLayout,
    chart: &TradeoffChart,
    (vlo, vhi): (f64, f64),
    style: &Style,
) -> Result<(), ChartError> {
    let (_, by) = bar.get_base_pixel();
    let (_, top, _, bottom) = layout.plot;
    let (top, bottom) = (top - by, bottom - by);
    if bottom - top < 30 {
        return Ok(());
    }
    let x0 = style.ipx(8.0);
    let x1 = x0 + style.ipx(14.0);
    let steps = 48;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let t1 = (k + 1) as f64 / steps as f64;
        let y0 = bottom as f64 - t0 * (bottom - top) as f64;
        let y1 = bottom as f64 - t1 * (bottom - top) as f64;
        bar.draw(&Rectangle::new(
            [(x0, y1.floor() as i32), (x1, y0.ceil() as i32)],
            colour_map(0.5 * (t0 + t1)).filled(),
        ))?;
    }
    bar.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        style.axis().stroke_width(1),
    ))?;
    let scale = if chart.value_scale.is_finite() && chart.value_scale != 0.0 {
        chart.value_scale
    } else {
        1.0
    };
    let text = style.text(0.8).pos(Pos::new(HPos::Left, VPos::Center));
    for (v, label) in linear_ticks(vlo * scale, vhi * scale, 5) {
        let t = (v / scale - vlo) / (vhi - vlo);
        let y = bottom as f64 - t * (bottom - top) as f64;
        bar.draw(&PathElement::new(
            vec![
                (x1, y.round() as i32),
                (x1 + style.ipx(3.0), y.round() as i32),
            ],
            style.axis().stroke_width(1),
        ))?;
        bar.draw(&Text::new(
            label,
            (x1 + style.ipx(5.0), y.round() as i32),
            text.clone(),
        ))?;
    }
    bar.draw(&Text::new(
        chart.value_label.clone(),
        (x0, top - style.ipx(4.0)),
        style.text(0.8).pos(Pos::new(HPos::Left, VPos::Bottom)),
    ))?;
    Ok(())
}
