//! The generic line chart ([`LineChart`]): frequency responses on log–log axes, robustness sweeps.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{ChartLayout, Scale, TickAxis};
use super::decimate::decimate;
use super::error::ChartError;
use super::frame::{clear, frame, polyline, vline};
use super::legend::{legend, LegendEntry, Swatch};
use super::range::{hull, join, pad};
use super::style::Style;

/// One line of a [`LineChart`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    pub label: String,
    pub colour: RGBColor,
    /// (x, y) in data units; non-finite points (and, on a log axis, values ≤ 0) break the line.
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
}

/// A generic chart of lines (frequency responses, sweeps).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
    /// Marked x values with a label (e.g. the invariant frequency), drawn dashed.
    pub vlines: Vec<(f64, String)>,
    /// A horizontal reference line (e.g. y = 0, the stability boundary), included in the y range.
    pub hline: Option<f64>,
    /// A cursor line at this x.
    pub cursor: Option<f64>,
}

/// Splits `points` into runs of drawable points, transformed to plotted coordinates.
fn runs(points: &[(f64, f64)], sx: Scale, sy: Scale) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(x, y) in points {
        let (u, v) = (sx.forward(x), sy.forward(y));
        if u.is_finite() && v.is_finite() {
            cur.push((u, v));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Draws a [`LineChart`]: each series decimated and drawn as a line, a legend, the marked x values, the
/// reference line and the cursor. Empty or all-invalid charts draw empty axes.
#[inline(never)]
pub fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    style: &Style,
) -> Result<ChartLayout, ChartError> {
    if clear(area, style)? {
        return Ok(ChartLayout::default());
    }
    let sx = if chart.x_log {
        Scale::Log10
    } else {
        Scale::Linear
    };
    let sy = if chart.y_log {
        Scale::Log10
    } else {
        Scale::Linear
    };
    let lines: Vec<Vec<Vec<(f64, f64)>>> = chart
        .series
        .iter()
        .map(|s| runs(&s.points, sx, sy))
        .collect();
    let all = || lines.iter().flatten().flatten();
    let xr = pad(hull(all().map(|p| p.0)).0, 0.0);
    let hline = chart.hline.map(|h| sy.forward(h)).filter(|v| v.is_finite());
    let yr = pad(
        join(hull(all().map(|p| p.1)).0, hline.map(|h| (h, h))),
        0.05,
    );
    let x_axis = TickAxis::new(sx, xr, chart.x_label.clone());
    let y_axis = TickAxis::new(sy, yr, chart.y_label.clone());
    let Some((plot, layout)) = frame(area, &chart.title, &x_axis, &y_axis, None, style)? else {
        return Ok(ChartLayout::default());
    };
    let columns = (layout.plot.2 - layout.plot.0).max(1) as usize;
    let dash = Some((style.ipx(5.0).max(1), style.ipx(4.0).max(1)));

    if let Some(h) = hline {
        polyline(
            &plot,
            vec![(x_axis.lo, h), (x_axis.hi, h)],
            style.fg().mix(0.6).stroke_width(style.stroke(1.0)),
            None,
        )?;
    }
    for (x, label) in &chart.vlines {
        let u = sx.forward(*x);
        if vline(
            &plot,
            &x_axis,
            &y_axis,
            u,
            style.fg().mix(0.5).stroke_width(1),
            dash,
        )? && !label.is_empty()
        {
            plot.draw(&Text::new(
                label.clone(),
                (u, y_axis.hi),
                style.text(0.8).pos(Pos::new(HPos::Left, VPos::Top)),
            ))?;
        }
    }
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    for (s, runs) in chart.series.iter().zip(&lines) {
        for run in runs {
            let xs: Vec<f64> = run.iter().map(|p| p.0).collect();
            let ys: Vec<f64> = run.iter().map(|p| p.1).collect();
            let pts = decimate(&xs, &ys, (x_axis.lo, x_axis.hi), columns);
            drawn.extend_from_slice(&pts);
            polyline(
                &plot,
                pts,
                s.colour.stroke_width(style.stroke(2.0)),
                if s.dashed { dash } else { None },
            )?;
        }
    }
    if let Some(c) = chart.cursor {
        vline(
            &plot,
            &x_axis,
            &y_axis,
            sx.forward(c),
            style.fg().mix(0.6).stroke_width(style.stroke(1.0)),
            None,
        )?;
    }
    let entries: Vec<LegendEntry> = chart
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| LegendEntry {
            label: s.label.clone(),
            colour: s.colour,
            swatch: Swatch::Line { dashed: s.dashed },
        })
        .collect();
    legend(&plot, &entries, style, &drawn)?;
    Ok(layout)
}
