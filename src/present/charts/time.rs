//! The time chart: one output of the three suspensions over time, with the road, a legend and a
//! cursor, and the y range rule that keeps a diverging suspension from dominating the axes.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{ChartLayout, Scale, TickAxis};
use super::decimate::decimate;
use super::error::ChartError;
use super::frame::{clear, frame_kept, polyline, vline};
use super::legend::{legend, LegendEntry, Swatch};
use super::range::{self, hull, join, pad};
use super::style::{colour, Style, ROAD_COLOUR};
use crate::core::analysis::Analysis;
use crate::core::poles::Stability;
use crate::core::{Output, Suspension};
use crate::present::chart_key;

/// One suspension's trace in a time chart.
struct TimeLine<'a> {
    which: Suspension,
    y: &'a [f64],
    /// Hull of the finite samples.
    hull: Option<(f64, f64)>,
    /// Some sample is NaN or infinite.
    nonfinite: bool,
    /// Non-finite samples or an unstable closed loop.
    diverges: bool,
}

/// How a trace relates to the y range of a time chart (see [`draw_time`]).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fit {
    /// Does not diverge.
    Shown,
    /// Diverges but fits the range: shown whole.
    Within,
    /// Diverges: drawn clipped at the frame.
    OffScale,
}

/// The y range of a time chart and how each line fits it (the rule of [`draw_time`]).
fn time_range(lines: &[TimeLine<'_>], road: Option<(f64, f64)>) -> (Option<(f64, f64)>, Vec<Fit>) {
    let steady = lines
        .iter()
        .filter(|l| !l.diverges)
        .fold(None, |acc, l| join(acc, l.hull));
    let all = lines.iter().fold(None, |acc, l| join(acc, l.hull));
    let Some((lo, hi)) = join(steady, road).or(join(all, road)) else {
        return (None, vec![Fit::Shown; lines.len()]);
    };
    let every_diverges = lines.iter().all(|l| l.diverges);
    let span = hi - lo;
    let mut range = Some((lo, hi));
    let fits = lines
        .iter()
        .map(|l| match l.hull {
            _ if !l.diverges => Fit::Shown,
            _ if every_diverges => Fit::Within,
            Some((a, b)) if a >= lo - 2.0 * span && b <= hi + 2.0 * span => {
                range = join(range, l.hull);
                Fit::Within
            }
            _ => Fit::OffScale,
        })
        .collect();
    (range, fits)
}

/// Draws output `o` of the three suspensions against time, with the road, a legend and an optional
/// cursor line at time `cursor`.
///
/// The road is on the same axis for body displacement (both in m) and on a secondary, right-hand axis
/// (labelled "Road zr (m)") for every other output.
///
/// **Y range rule.** A suspension *diverges* if its trace has a non-finite sample or its closed loop is
/// unstable. The y range is the hull of the finite samples of the suspensions that do not diverge (and of
/// the road when it shares the axis), padded by 5 %. A diverging suspension whose samples stay within
/// two spans of that hull widens the range to include it (legend: "unstable", or "diverges" if it has
/// non-finite samples); otherwise it is drawn clipped at the frame and its legend entry says "diverges,
/// off scale". If every suspension diverges, the range is the hull of all finite samples (limited to
/// ±1e150). (The paper's PID is slightly unstable, a pole pair at +0.007 ± 48j, but stays in range.)
pub fn draw_time<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &Analysis,
    o: Output,
    style: &Style,
    cursor: Option<f64>,
) -> Result<ChartLayout, ChartError> {
    draw_time_keyed(area, a, o, style, cursor, None)
}

/// [`draw_time`], given its layers' keys if they are known ([`chart_key::time_layers`], which the
/// page finds for the chart's own key); else they are found only if a front-end's store asks.
#[inline(never)]
pub fn draw_time_keyed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &Analysis,
    o: Output,
    style: &Style,
    cursor: Option<f64>,
    layers: Option<&[u64; 4]>,
) -> Result<ChartLayout, ChartError> {
    if clear(area, style)? {
        return Ok(ChartLayout::default());
    }
    let t = &a.t;
    let road_shared = o == Output::BodyDisp;
    let road = &a.road[..a.road.len().min(t.len())];

    let lines: Vec<TimeLine<'_>> = a
        .suspensions
        .iter()
        .map(|s| {
            let y = s.trace.get(o);
            let y = &y[..y.len().min(t.len())];
            let (hull, nonfinite) = range::hull(y.iter().copied());
            TimeLine {
                which: s.which,
                y,
                hull,
                nonfinite,
                diverges: nonfinite || s.pole_zero.stability == Stability::Unstable,
            }
        })
        .collect();
    let road_hull = hull(road.iter().copied()).0;
    let (range, fits) = time_range(&lines, road_hull.filter(|_| road_shared));
    let y_axis = TickAxis::new(
        Scale::Linear,
        pad(range, 0.05),
        format!("{} ({})", o.label(), o.unit()),
    );
    let x_axis = TickAxis::new(
        Scale::Linear,
        pad(hull(t.iter().copied()).0, 0.0),
        "Time (s)",
    );
    let y2_axis =
        (!road_shared).then(|| TickAxis::new(Scale::Linear, pad(road_hull, 0.05), "Road zr (m)"));

    // The layers a front-end may keep (see `frames`): the road with the hardware mode's shading, then
    // each line. Not with the legend, which is placed clear of every point drawn.
    let layers = || match (style.legend, layers) {
        (true, _) => Vec::new(),
        (false, Some(keys)) => keys.to_vec(),
        (false, None) => chart_key::time_layers(a, o).to_vec(),
    };
    let Some((plot, layout, kept)) = frame_kept(
        area,
        o.label(),
        &x_axis,
        &y_axis,
        y2_axis.as_ref(),
        style,
        &layers,
    )?
    else {
        return Ok(ChartLayout::default());
    };
    let columns = (layout.plot.2 - layout.plot.0).max(1) as usize;
    let xr = (x_axis.lo, x_axis.hi);
    // Keeps clipped points within a plot height of the frame (plotters pins them to the edge).
    let (ylo, yhi) = (y_axis.lo, y_axis.hi);
    let yspan = yhi - ylo;
    let clip = |v: f64| v.clamp(ylo - yspan, yhi + yspan);

    // Road first, underneath (not read at all when it is kept: the legend, which places itself clear
    // of the points drawn, is never drawn with kept layers).
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    let mut shaded = false;
    if !kept.has_layer(0) {
        drawn = match &y2_axis {
            None => decimate(t, road, xr, columns),
            Some(y2) => decimate(t, road, xr, columns)
                .into_iter()
                .map(|(x, r)| (x, ylo + (r - y2.lo) / (y2.hi - y2.lo) * yspan))
                .collect(),
        };
        for p in &mut drawn {
            p.1 = clip(p.1);
        }
        polyline(
            &plot,
            drawn.clone(),
            ROAD_COLOUR.stroke_width(style.stroke(1.5)),
            None,
        )?;
        // The hardware mode's flags, under the lines.
        shaded = super::hardware_shading::shade(&plot, a, &x_axis, &y_axis)?;
        kept.drawn(Some(0));
    }
    for (i, l) in lines.iter().enumerate() {
        if kept.has_layer(i + 1) {
            continue;
        }
        let pts: Vec<(f64, f64)> = decimate(t, l.y, xr, columns)
            .into_iter()
            .map(|(x, y)| (x, clip(y)))
            .collect();
        drawn.extend_from_slice(&pts);
        polyline(
            &plot,
            pts,
            colour(l.which).stroke_width(style.stroke(2.0)),
            None,
        )?;
        kept.drawn(Some(i + 1));
    }
    if let Some(c) = cursor {
        vline(
            &plot,
            &x_axis,
            &y_axis,
            c,
            style.fg().mix(0.6).stroke_width(style.stroke(1.0)),
            None,
        )?;
    }

    let mut entries: Vec<LegendEntry> = lines
        .iter()
        .zip(&fits)
        .map(|(l, fit)| {
            let name = l.which.label();
            LegendEntry {
                label: match fit {
                    Fit::Shown => name.to_string(),
                    Fit::Within if l.nonfinite => format!("{name} (diverges)"),
                    Fit::Within => format!("{name} (unstable)"),
                    Fit::OffScale => format!("{name} (diverges, off scale)"),
                },
                colour: colour(l.which),
                swatch: Swatch::Line { dashed: false },
            }
        })
        .collect();
    entries.push(LegendEntry {
        label: if road_shared {
            "Road zr".into()
        } else {
            "Road zr (right axis)".into()
        },
        colour: ROAD_COLOUR,
        swatch: Swatch::Line { dashed: false },
    });
    if shaded {
        entries.push(LegendEntry {
            label: "bands: beyond stroke (top), off road (bottom)".into(),
            colour: ROAD_COLOUR,
            swatch: Swatch::Line { dashed: true },
        });
    }
    if style.legend {
        legend(&plot, &entries, style, &drawn)?;
    }
    Ok(layout)
}
