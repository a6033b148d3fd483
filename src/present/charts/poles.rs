//! The pole-zero map: poles (×) and zeros (○) of the three suspensions on a symmetric-log or zoomed
//! linear s-plane.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{ChartLayout, Scale, TickAxis};
use super::error::ChartError;
use super::frame::{clear, frame_kept, polyline, vline, Plot};
use super::legend::{legend, LegendEntry, Swatch};
use super::range::{hull, join, pad};
use super::style::{colour, Style, RHP_ALPHA, RHP_COLOUR};
use crate::core::analysis::Analysis;
use crate::core::poles::Stability;
use crate::core::{Output, Suspension};
use crate::present::chart_key::Fingerprint;

/// The scale s0 of the symmetric-log pole-zero view, rad/s: the axis is asinh(x / s0).
pub const SYMLOG_S0: f64 = 1.0;

/// The axes of the pole-zero map.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PzView {
    /// Both axes asinh(x / [`SYMLOG_S0`]), fitted to every pole and zero: far poles stay visible.
    #[default]
    SymLog,
    /// Linear axes over the given box (rad/s); poles and zeros outside it are counted in the legend.
    Linear { re: (f64, f64), im: (f64, f64) },
}

/// One branch of a locus: a pole of one suspension over the values, (re, im) or `None` (a gap).
pub type LocusBranch = (Suspension, Vec<Option<(f64, f64)>>);

/// A pole locus drawn over the map: how the closed-loop poles move as one parameter goes over a range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LocusOverlay {
    /// What the locus is of (shown in the legend).
    pub label: String,
    /// Each branch (one pole of one suspension) over the values in increasing order, in data units
    /// (re, im); `None` where the value has no poles (a gap).
    pub branches: Vec<LocusBranch>,
    /// The poles at the current value, per suspension: ringed.
    pub current: Vec<(Suspension, Vec<(f64, f64)>)>,
}

/// Values between two chevrons of a branch.
const CHEVRON_EVERY: usize = 16;

/// A linear range from a user box: ordered, finite, not degenerate.
fn box_range(r: (f64, f64), what: &str) -> Result<(f64, f64), ChartError> {
    if !(r.0.is_finite() && r.1.is_finite()) {
        return Err(ChartError::Input(format!(
            "{what} range must be finite, got {} … {}",
            r.0, r.1
        )));
    }
    Ok(pad(Some((r.0.min(r.1), r.0.max(r.1))), 0.0))
}

/// Draws the poles (×) of the three suspensions and their zeros (○) for output `o`, each in its
/// suspension's colour, as the paper's Figs. 4–6: the imaginary axis, the right half-plane shaded, a
/// legend. A zero that cancels a pole is drawn as a larger, faint ring around the pole.
///
/// Markers are single polylines of 5 points (×) and circles (○), so they can be counted in an SVG.
pub fn draw_pole_zero<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &Analysis,
    o: Output,
    style: &Style,
    view: PzView,
) -> Result<ChartLayout, ChartError> {
    draw_pole_zero_with(area, a, o, style, view, None)
}

/// [`draw_pole_zero`] with a pole locus over it: each branch a thin line in its suspension's colour
/// with a chevron every few values pointing toward increasing values, and the current poles ringed.
/// The symmetric-log view is fitted to the locus too.
#[inline(never)]
pub fn draw_pole_zero_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &Analysis,
    o: Output,
    style: &Style,
    view: PzView,
    locus: Option<&LocusOverlay>,
) -> Result<ChartLayout, ChartError> {
    if clear(area, style)? {
        return Ok(ChartLayout::default());
    }
    let finite = |re: f64, im: f64| re.is_finite() && im.is_finite();
    let points = a.suspensions.iter().flat_map(|s| {
        let p = s.pole_zero.poles.iter().map(|p| (p.re, p.im));
        let z = s.pole_zero.zeros_of(o).iter().map(|z| (z.re, z.im));
        p.chain(z).collect::<Vec<_>>()
    });
    let on_locus = locus.into_iter().flat_map(|l| {
        l.branches
            .iter()
            .flat_map(|(_, b)| b.iter().flatten().copied())
    });
    let points = points.chain(on_locus);
    let (scale, xr, yr) = match view {
        PzView::SymLog => {
            let sc = Scale::SymLog { s0: SYMLOG_S0 };
            let pts: Vec<(f64, f64)> = points
                .filter(|p| finite(p.0, p.1))
                .map(|(re, im)| (sc.forward(re), sc.forward(im.abs())))
                .collect();
            let (ulo, uhi) =
                join(hull(pts.iter().map(|p| p.0)).0, Some((0.0, 0.0))).unwrap_or((0.0, 0.0));
            let span = uhi - ulo;
            let padx = (0.06 * span).max(0.3);
            let xr = (ulo - padx, (uhi + padx).max(0.2 * span).max(0.5));
            let vmax = hull(pts.iter().map(|p| p.1)).0.map_or(0.0, |h| h.1);
            let ymax = (vmax * 1.08).max(vmax + 0.3).max(1.0);
            (sc, xr, (-ymax, ymax))
        }
        PzView::Linear { re, im } => (
            Scale::Linear,
            box_range(re, "real-part")?,
            box_range(im, "imaginary-part")?,
        ),
    };
    let desc = |s: &str| match scale {
        Scale::SymLog { .. } => format!("{s} (rad/s, symmetric log)"),
        _ => format!("{s} (rad/s)"),
    };
    let x_axis = TickAxis {
        desc: desc("Re"),
        ..TickAxis::new(scale, xr, "")
    };
    let y_axis = TickAxis {
        desc: desc("Im"),
        ..TickAxis::new(scale, yr, "")
    };
    let title = format!("Poles and zeros: {}", o.label());
    // With a locus, a front-end may keep the half-plane, the axes and the locus's branches (see
    // `frames`): they stay while the slider moves along the locus; its rings and the markers do not.
    let layers = || locus.map_or_else(Vec::new, |l| vec![branches_key(l)]);
    let Some((plot, layout, kept)) =
        frame_kept(area, &title, &x_axis, &y_axis, None, style, &layers)?
    else {
        return Ok(ChartLayout::default());
    };
    let (xlo, xhi, ylo, yhi) = (x_axis.lo, x_axis.hi, y_axis.lo, y_axis.hi);
    let inside = |re: f64, im: f64| {
        let (u, v) = (scale.forward(re), scale.forward(im));
        finite(u, v) && u >= xlo && u <= xhi && v >= ylo && v <= yhi
    };

    if !kept.has_layer(0) {
        // Right half-plane, then the axes.
        if xhi > 0.0 {
            plot.draw(&Rectangle::new(
                [(xlo.max(0.0), yhi), (xhi, ylo)],
                RHP_COLOUR.mix(RHP_ALPHA).filled(),
            ))?;
        }
        if ylo <= 0.0 && yhi >= 0.0 {
            polyline(
                &plot,
                vec![(xlo, 0.0), (xhi, 0.0)],
                style.axis().mix(0.5).stroke_width(1),
                None,
            )?;
        }
        vline(
            &plot,
            &x_axis,
            &y_axis,
            0.0,
            style.axis().stroke_width(style.stroke(1.0)),
            None,
        )?;
        if let Some(l) = locus {
            draw_branches(&plot, l, scale, &inside, style)?;
        }
        kept.drawn(Some(0));
    }
    if let Some(l) = locus {
        draw_rings(&plot, l, scale, &inside, style)?;
    }
    let r = style.px(4.5).round() as i32;
    let mut outside = 0usize;
    let mut any_cancel = false;
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    for s in &a.suspensions {
        let c = colour(s.which);
        for z in s.pole_zero.zeros_of(o) {
            if !inside(z.re, z.im) {
                outside += 1;
                continue;
            }
            let at = (scale.forward(z.re), scale.forward(z.im));
            drawn.push(at);
            let ring = if z.cancels_pole {
                any_cancel = true;
                Circle::new(
                    (0, 0),
                    (1.7 * r as f64) as u32,
                    c.mix(0.45).stroke_width(style.stroke(1.0)),
                )
            } else {
                Circle::new((0, 0), r.max(1) as u32, c.stroke_width(style.stroke(1.5)))
            };
            plot.draw(&(EmptyElement::at(at) + ring))?;
        }
        for p in &s.pole_zero.poles {
            if !inside(p.re, p.im) {
                outside += 1;
                continue;
            }
            let at = (scale.forward(p.re), scale.forward(p.im));
            drawn.push(at);
            let cross = PathElement::new(
                vec![(-r, -r), (r, r), (0, 0), (r, -r), (-r, r)],
                c.stroke_width(style.stroke(1.8)),
            );
            plot.draw(&(EmptyElement::at(at) + cross))?;
        }
    }
    // LQG (hardware mode): the estimator poles eig(A − LC), boxed in the LQR's colour, apart from
    // its regulator poles (separation).
    let mut boxed = false;
    let estimator = a.hardware.as_ref().and_then(|h| h.kalman.as_ref());
    for p in estimator.map_or(&[][..], |k| &k.poles[..]) {
        if !inside(p[0], p[1]) {
            continue;
        }
        let at = (scale.forward(p[0]), scale.forward(p[1]));
        let b = (1.6 * r as f64) as i32;
        let square = PathElement::new(
            vec![(-b, -b), (b, -b), (b, b), (-b, b), (-b, -b)],
            colour(crate::core::Suspension::Lqr).stroke_width(style.stroke(1.2)),
        );
        plot.draw(&(EmptyElement::at(at) + square))?;
        boxed = true;
    }

    let mut entries: Vec<LegendEntry> = a
        .suspensions
        .iter()
        .map(|s| LegendEntry {
            label: match s.pole_zero.stability {
                Stability::Stable => s.which.label().to_string(),
                Stability::Marginal => format!("{} (marginal)", s.which.label()),
                Stability::Unstable => format!("{} (unstable)", s.which.label()),
            },
            colour: colour(s.which),
            swatch: Swatch::Block,
        })
        .collect();
    entries.push(LegendEntry {
        label: "× poles  ○ zeros".into(),
        colour: style.fg(),
        swatch: Swatch::None,
    });
    if boxed {
        entries.push(LegendEntry {
            label: "□ LQR estimator poles".into(),
            colour: colour(crate::core::Suspension::Lqr),
            swatch: Swatch::None,
        });
    }
    if any_cancel {
        entries.push(LegendEntry {
            label: "faint ring: zero on a pole".into(),
            colour: style.fg(),
            swatch: Swatch::None,
        });
    }
    if let Some(l) = locus {
        entries.push(LegendEntry {
            label: l.label.clone(),
            colour: style.fg(),
            swatch: Swatch::Line { dashed: false },
        });
    }
    if outside > 0 {
        entries.push(LegendEntry {
            label: format!("{outside} outside the view"),
            colour: style.fg(),
            swatch: Swatch::None,
        });
    }
    legend(&plot, &entries, style, &drawn)?;
    Ok(layout)
}

/// The locus's branches (split where a value has no poles or leaves the view) and its chevrons.
fn draw_branches<DB: DrawingBackend>(
    plot: &Plot<DB>,
    l: &LocusOverlay,
    scale: Scale,
    inside: &dyn Fn(f64, f64) -> bool,
    style: &Style,
) -> Result<(), ChartError> {
    let at = |(re, im): (f64, f64)| (scale.forward(re), scale.forward(im));
    let k = style.px(4.0);
    for (which, branch) in &l.branches {
        let c = colour(*which);
        let line = c.mix(0.75).stroke_width(style.stroke(1.4));
        let mut run: Vec<(f64, f64)> = Vec::new();
        for p in branch {
            match p {
                Some(p) if inside(p.0, p.1) => run.push(at(*p)),
                _ => polyline(plot, std::mem::take(&mut run), line, None)?,
            }
        }
        polyline(plot, run, line, None)?;
        // Chevrons toward increasing values, in pixel space.
        for i in (CHEVRON_EVERY / 2..branch.len().saturating_sub(1)).step_by(CHEVRON_EVERY) {
            let (Some(p), Some(q)) = (branch[i], branch[i + 1]) else {
                continue;
            };
            if !(inside(p.0, p.1) && inside(q.0, q.1)) {
                continue;
            }
            let (pu, qu) = (at(p), at(q));
            let (px, py) = plot.map_coordinate(&pu);
            let (qx, qy) = plot.map_coordinate(&qu);
            let (dx, dy) = ((qx - px) as f64, (qy - py) as f64);
            let len = crate::numeric::hypot(dx, dy);
            if len.is_nan() || len <= 0.5 {
                continue;
            }
            let (ux, uy) = (dx / len, dy / len);
            let tip = (ux * k, uy * k);
            let back = |side: f64| {
                (
                    (-ux * k + side * uy * k).round() as i32,
                    (-uy * k - side * ux * k).round() as i32,
                )
            };
            let mid = ((pu.0 + qu.0) / 2.0, (pu.1 + qu.1) / 2.0);
            let shape = vec![
                back(1.0),
                (tip.0.round() as i32, tip.1.round() as i32),
                back(-1.0),
            ];
            plot.draw(
                &(EmptyElement::at(mid)
                    + PathElement::new(shape, c.stroke_width(style.stroke(1.6)))),
            )?;
        }
    }
    Ok(())
}

/// The fingerprint of a locus's branches (the layer of the pole-zero map that a front-end may keep).
fn branches_key(l: &LocusOverlay) -> u64 {
    let mut f = Fingerprint::default();
    f.word(l.branches.len() as u64);
    for (which, branch) in &l.branches {
        f.word(which.index() as u64).word(branch.len() as u64);
        for p in branch {
            match p {
                Some((re, im)) => f.word(1).number(*re).number(*im),
                None => f.word(0),
            };
        }
    }
    f.finish()
}

/// The rings around the current poles of a locus.
fn draw_rings<DB: DrawingBackend>(
    plot: &Plot<DB>,
    l: &LocusOverlay,
    scale: Scale,
    inside: &dyn Fn(f64, f64) -> bool,
    style: &Style,
) -> Result<(), ChartError> {
    let at = |(re, im): (f64, f64)| (scale.forward(re), scale.forward(im));
    let ring = style.px(8.0).round() as u32;
    for (which, poles) in &l.current {
        for p in poles {
            if inside(p.0, p.1) {
                let ring =
                    Circle::new((0, 0), ring, colour(*which).stroke_width(style.stroke(2.0)));
                plot.draw(&(EmptyElement::at(at(*p)) + ring))?;
            }
        }
    }
    Ok(())
}
