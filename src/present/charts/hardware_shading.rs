//! The hardware mode's shading on the time charts (issue 12): per suspension, in its colour, a band
//! along the top of the plot where it is beyond the stroke and one along the bottom where its tyre is
//! off the road (three thin bands each, one per suspension, so they never hide one another).

use plotters::prelude::*;

use super::axis::TickAxis;
use super::error::ChartError;
use super::frame::Plot;
use super::style::colour;
use crate::core::analysis::Analysis;
use crate::core::sampled::Flag;

/// Each band's height, as a fraction of the plot's.
const BAND: f64 = 0.035;

/// Shades the spans of every suspension of `a`; returns whether anything was shaded.
pub(super) fn shade<DB: DrawingBackend>(
    plot: &Plot<DB>,
    a: &Analysis,
    x: &TickAxis,
    y: &TickAxis,
) -> Result<bool, ChartError> {
    let span = y.hi - y.lo;
    let mut any = false;
    for (i, s) in a.suspensions.iter().enumerate() {
        let Some(h) = &s.hardware else { continue };
        for sp in &h.spans {
            let (from, to) = (sp.from.max(x.lo), sp.to.min(x.hi));
            if to.is_nan() || from.is_nan() || to <= from {
                continue;
            }
            let (top, bottom) = match sp.flag {
                Flag::BeyondStroke => {
                    let top = y.hi - i as f64 * BAND * span;
                    (top, top - BAND * span)
                }
                Flag::OffRoad => {
                    let bottom = y.lo + i as f64 * BAND * span;
                    (bottom + BAND * span, bottom)
                }
            };
            plot.draw(&Rectangle::new(
                [(from, top), (to, bottom)],
                colour(s.which).mix(0.45).filled(),
            ))?;
            any = true;
        }
    }
    Ok(any)
}
