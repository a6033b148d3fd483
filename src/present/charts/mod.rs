//! All drawing for the page, on any plotters
//! [`DrawingBackend`](plotters::prelude::DrawingBackend): the canvas on the page, an SVG string in the
//! tests and for export ([`to_svg`]).
//!
//! One function per chart, each taking a `&DrawingArea<DB, Shift>` and returning the chart's
//! [`ChartLayout`] (its data ↔ pixel mapping, so that the page can map mouse positions and the tests can
//! check what was drawn):
//! - [`draw_time`]: one output of the three suspensions over time, with the road and a cursor;
//! - [`draw_pole_zero`]: poles (×) and zeros (○) on a symmetric-log or zoomed linear s-plane;
//! - [`draw_lines`]: a generic [`LineChart`] (frequency responses on log–log axes, sweeps);
//! - [`draw_quarter_car`]: the animated quarter-car schematic;
//! - [`draw_tradeoff`]: the trade-off map of LQR designs (comfort against road holding).
//!
//! Every series is decimated to the pixel columns it covers, at most four points per column (first,
//! lowest, highest, last: [`decimate`](fn@decimate)), so a chart costs a few polylines whatever the
//! number of samples, every peak is kept exactly and the drawn envelope is the same.
//! Axes are built from our own tick lists (at most six labels per axis: on the canvas each label costs a
//! text measurement). Non-finite values are never drawn; see [`draw_time`] for the rule that keeps a
//! diverging suspension from dominating the axes.
//!
//! One job per file: `style` colours and looks, `error` the error type, `axis` the data ↔
//! pixel mapping and the plotters coordinate, `ticks` tick lists and labels, `range` hulls and padding,
//! `decimate` the per-column envelope, `pixel_path` a polyline's needless vertices, `frame` the shared frame and series helpers, `frames` the pictures a front-end may keep between draws, `legend` the legend and
//! its placement, then one file per chart (`time`, `poles`, `lines`, `quarter_car`, `tradeoff`) and
//! `svg`.

mod axis;
mod decimate;
mod error;
mod frame;
pub mod frames;
mod hardware_shading;
mod legend;
mod lines;
mod pixel_path;
mod poles;
mod quarter_car;
mod range;
mod style;
mod svg;
mod ticks;
mod time;
mod tradeoff;

pub use axis::{Axis, ChartLayout, Scale};
pub use decimate::{decimate, PASS_THROUGH_PER_COLUMN};
pub use error::ChartError;
pub use lines::{draw_lines, LineChart, Series};
pub use pixel_path::simplify_into;
pub use poles::{draw_pole_zero, draw_pole_zero_with, LocusOverlay, PzView, SYMLOG_S0};
pub use quarter_car::{draw_quarter_car, CarFrame};
pub use style::{colour, Style, COLOURS, COLOUR_HEX, RHP_ALPHA, RHP_COLOUR, ROAD_COLOUR, ROAD_HEX};
pub use svg::to_svg;
pub use time::{draw_time, draw_time_keyed};
pub use tradeoff::{
    colour_map, draw_tradeoff, value_range, Band, MarkShape, MarkedPoint, ScatterPoint,
    TradeoffChart,
};
