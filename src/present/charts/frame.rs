//! The shared chart frame (background, caption, axes, ticks and grid) and the series helpers drawn in
//! it: polylines and vertical lines in plotted coordinates.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::axis::{ChartLayout, TickAxis};
use super::error::ChartError;
use super::frames::{self, Kept};
use super::style::Style;
use super::ticks::MAX_TICKS;

pub(super) type Plot<DB> = DrawingArea<DB, Cartesian2d<TickAxis, TickAxis>>;

/// Fills the background; true if the area is too small to hold a chart.
pub(super) fn clear<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &Style,
) -> Result<bool, ChartError> {
    let (w, h) = area.dim_in_pixel();
    if w == 0 || h == 0 {
        return Ok(true);
    }
    area.fill(&style.bg())?;
    Ok(w < 16 || h < 16)
}

pub(super) fn layout_of<DB: DrawingBackend>(
    plot: &Plot<DB>,
    x: &TickAxis,
    y: &TickAxis,
    y2: Option<&TickAxis>,
) -> ChartLayout {
    let (xr, yr) = plot.get_pixel_range();
    let xp = (xr.start, xr.end - 1);
    let yp = (yr.end - 1, yr.start);
    ChartLayout {
        x: x.axis(xp),
        y: y.axis(yp),
        y2: y2.map(|a| a.axis(yp)),
        plot: (xr.start, yr.start, xr.end - 1, yr.end - 1),
    }
}

/// Builds a titled chart with axes, ticks and grid; `None` if the area is too small for one.
pub(super) fn frame<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x: &TickAxis,
    y: &TickAxis,
    y2: Option<&TickAxis>,
    style: &Style,
) -> Result<Option<(Plot<DB>, ChartLayout)>, ChartError> {
    Ok(frame_kept(area, title, x, y, y2, style, &Vec::new)?.map(|(p, l, _)| (p, l)))
}

/// [`frame`], with the fingerprints of the layers to be drawn over it (see [`frames`], computed only
/// if the store may have some): it may put back the frame and some of the layers, which [`Kept`]
/// tells.
#[inline(never)]
pub(super) fn frame_kept<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x: &TickAxis,
    y: &TickAxis,
    y2: Option<&TickAxis>,
    style: &Style,
    layers: &dyn Fn() -> Vec<u64>,
) -> Result<Option<(Plot<DB>, ChartLayout, Kept)>, ChartError> {
    let (w, h) = area.dim_in_pixel();
    let f = style.font_size(0.85);
    let margin = style.px(8.0);
    let tick = style.px(4.0);
    let caption = style.font_size(1.1) * 1.6;
    let x_area = f * 1.3 + style.font_size(0.9) * 1.5 + tick;
    let y_width =
        |a: &TickAxis| a.label_chars() as f64 * 0.6 * f + style.font_size(0.9) * 1.6 + tick;
    let y_area = y_width(y);
    let y2_area = y2.map_or(0.0, y_width);
    let plot_w = w as f64 - 2.0 * margin - y_area - y2_area;
    let plot_h = h as f64 - 2.0 * margin - caption - x_area;
    if plot_w < 8.0 || plot_h < 8.0 {
        return Ok(None);
    }
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(title, style.text(1.1))
        .margin(margin.round() as i32)
        .x_label_area_size(x_area.round() as i32)
        .y_label_area_size(y_area.round() as i32);
    if y2.is_some() {
        builder.right_y_label_area_size(y2_area.round() as i32);
    }
    let chart = builder.build_cartesian_2d(x.clone(), y.clone())?;
    // The caption is drawn; a frame kept from an earlier draw covers it and stands for the rest.
    let store = frames::store();
    let (x0, y0) = area.get_base_pixel();
    let rect = [x0, y0, w as i32, h as i32];
    let key = store.map_or(0, |_| {
        frames::key(rect, title, [Some(x), Some(y), y2], style)
    });
    let held = Kept::new(store, key, layers, rect);
    let kept = held.has_frame();
    let mesh = |chart: &mut ChartContext<'_, DB, Cartesian2d<TickAxis, TickAxis>>| {
        if kept {
            return Ok(());
        }
        chart
            .configure_mesh()
            .bold_line_style(style.grid().stroke_width(1))
            .axis_style(style.axis().stroke_width(style.stroke(1.0)))
            .label_style(style.text(0.85))
            .axis_desc_style(style.text(0.9))
            .set_all_tick_mark_size(tick)
            .x_labels(MAX_TICKS)
            .y_labels(MAX_TICKS)
            .x_desc(x.desc.clone())
            .y_desc(y.desc.clone())
            .draw()
    };
    let plot = match y2 {
        None => {
            let mut chart = chart;
            mesh(&mut chart)?;
            chart.plotting_area().clone()
        }
        Some(y2) => {
            let mut dual = chart.set_secondary_coord(x.clone(), y2.clone());
            mesh(&mut dual)?;
            if !kept {
                dual.configure_secondary_axes()
                    .axis_style(style.axis().stroke_width(style.stroke(1.0)))
                    .label_style(style.text(0.85))
                    .axis_desc_style(style.text(0.9))
                    .set_all_tick_mark_size(tick)
                    .y_labels(MAX_TICKS)
                    .y_desc(y2.desc.clone())
                    .draw()?;
            }
            dual.plotting_area().clone()
        }
    };
    if !kept {
        held.drawn(None);
    }
    let layout = layout_of(&plot, x, y, y2);
    Ok(Some((plot, layout, held)))
}

/// Draws a polyline given in plotted coordinates, solid or dashed.
pub(super) fn polyline<DB: DrawingBackend>(
    plot: &Plot<DB>,
    pts: Vec<(f64, f64)>,
    style: ShapeStyle,
    dashed: Option<(i32, i32)>,
) -> Result<(), ChartError> {
    if pts.len() < 2 {
        if let Some(&p) = pts.first() {
            plot.draw(&Circle::new(p, style.stroke_width.max(1), style.filled()))?;
        }
        return Ok(());
    }
    match dashed {
        None => plot.draw(&PathElement::new(pts, style))?,
        Some((on, off)) => plot.draw(&DashedPathElement::new(pts, on, off, style))?,
    }
    Ok(())
}

/// A vertical line over the whole plot at plotted x = `u`, if inside.
pub(super) fn vline<DB: DrawingBackend>(
    plot: &Plot<DB>,
    x: &TickAxis,
    y: &TickAxis,
    u: f64,
    style: ShapeStyle,
    dashed: Option<(i32, i32)>,
) -> Result<bool, ChartError> {
    if !(u.is_finite() && u >= x.lo && u <= x.hi) {
        return Ok(false);
    }
    polyline(plot, vec![(u, y.lo), (u, y.hi)], style, dashed)?;
    Ok(true)
}
