//! The trade-off view: its grid computed a time-boxed slice per frame while the tab is shown, the map
//! drawn after each slice, the axis selects kept to the weighting, the tooltip of the hovered design
//! and a click that loads the design's weights. The logic is in [`crate::present::tradeoff_map`].

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlElement};

use super::canvas::canvas;
use super::dom::{self, as_select, query};
use super::views::draw_on;
use crate::core::analysis::Analysis;
use crate::core::scenario::{Scenario, Weighting};
use crate::present::chart_ids::CanvasId;
use crate::present::charts::{self, ChartLayout};
use crate::present::element_ids::ElementId;
use crate::present::format::round_trip;
use crate::present::tradeoff_map::{self as map, IncrementalTradeoff};

/// Pixels (CSS) within which the pointer picks a design.
const PICK_RADIUS_PX: f64 = 9.0;

/// The state of the trade-off view.
#[derive(Debug)]
pub struct TradeoffView {
    /// The swept weights (x, y).
    pub axes: (String, String),
    /// The weighting the axis selects were built for.
    weighting: Weighting,
    pub grid: Option<IncrementalTradeoff>,
    error: Option<String>,
    /// When the current grid was started and, once complete, how long it took (wall clock, ms).
    started_ms: f64,
    wall_ms: Option<f64>,
    pub layout: Option<ChartLayout>,
}

impl Default for TradeoffView {
    fn default() -> Self {
        let (x, y) = map::default_axes(Weighting::default());
        TradeoffView {
            axes: (x.into(), y.into()),
            weighting: Weighting::default(),
            grid: None,
            error: None,
            started_ms: 0.0,
            wall_ms: None,
            layout: None,
        }
    }
}

impl TradeoffView {
    /// Whether the grid still has points to compute.
    pub fn computing(&self) -> bool {
        self.error.is_none() && self.grid.as_ref().is_none_or(|g| !g.is_complete())
    }
}

/// Keeps the selects to the weighting of `s`, and starts a new grid when the current one is not for
/// `s` (anything but the two swept weights changed) or for other axes.
fn ensure(root: &Element, t: &mut TradeoffView, s: &Scenario) {
    let w = s.lqr.weighting;
    let axes = map::axes_for(w, Some((&t.axes.0, &t.axes.1)));
    if w != t.weighting || axes != t.axes {
        t.weighting = w;
        t.axes = axes;
        for (id, key) in [
            (ElementId::TradeoffX, &t.axes.0),
            (ElementId::TradeoffY, &t.axes.1),
        ] {
            if let Some(sel) = query(root, &id.selector()) {
                sel.set_inner_html(&map::key_options(w, key));
            }
        }
    }
    let (x, y) = (&t.axes.0, &t.axes.1);
    if t.grid.as_ref().is_some_and(|g| g.is_for(s, x, y)) {
        return;
    }
    t.started_ms = dom::now_ms();
    t.wall_ms = None;
    match IncrementalTradeoff::new(s, x, y) {
        Ok(g) => {
            t.grid = Some(g);
            t.error = None;
        }
        Err(e) => {
            t.grid = None;
            t.error = Some(e.to_string());
        }
    }
}

/// Handles the axis selects. Returns whether the event was theirs.
pub fn on_input(t: &mut TradeoffView, target: &Element) -> bool {
    let x_changed = match ElementId::from_id(&target.id()) {
        Some(ElementId::TradeoffX) => true,
        Some(ElementId::TradeoffY) => false,
        _ => return false,
    };
    if let Some(sel) = as_select(target) {
        t.axes = map::pick((&t.axes.0, &t.axes.1), x_changed, &sel.value());
    }
    true
}

/// Computes one slice of the grid (only while the view is shown, in frames without an update).
/// Returns whether it computed anything.
pub fn step(t: &mut TradeoffView) -> bool {
    let Some(g) = t.grid.as_mut().filter(|g| !g.is_complete()) else {
        return false;
    };
    let n = g.step_for(&mut dom::now_ms, map::SLICE_MS);
    if g.is_complete() {
        t.wall_ms = Some(dom::now_ms() - t.started_ms);
    }
    n > 0
}

/// Draws the map of `a`'s scenario (starting its grid if needed), its progress and its data
/// attributes.
pub fn draw(root: &Element, t: &mut TradeoffView, a: &Analysis) {
    ensure(root, t, &a.scenario);
    for (id, key) in [
        (ElementId::TradeoffX, &t.axes.0),
        (ElementId::TradeoffY, &t.axes.1),
    ] {
        if let Some(sel) = query(root, &id.selector()).and_then(|e| as_select(&e)) {
            if sel.value() != *key {
                sel.set_value(key);
            }
        }
    }
    let progress = match (&t.grid, &t.error) {
        (_, Some(e)) => format!("no map: {e}"),
        (Some(g), None) if g.is_complete() => format!(
            "{} designs{} · {:.0} ms",
            g.total(),
            match g.failed() {
                0 => String::new(),
                n => format!(", {n} failed (gaps)"),
            },
            t.wall_ms.unwrap_or(g.compute_ms)
        ),
        (Some(g), None) => format!("computing {}/{}…", g.done(), g.total()),
        (None, None) => String::new(),
    };
    dom::set_text(root, &ElementId::TradeoffProgress.selector(), &progress);
    let Some(g) = &t.grid else {
        return;
    };
    let t0 = dom::now_ms();
    let chart = map::chart(g, a);
    t.layout = draw_on(root, CanvasId::Tradeoff, |area, st| {
        charts::draw_tradeoff(area, &chart, st)
    });
    let draw_ms = dom::now_ms() - t0;
    let Some(c) = canvas(root, CanvasId::Tradeoff) else {
        return;
    };
    let mut attrs = vec![
        ("data-done", g.done().to_string()),
        ("data-total", g.total().to_string()),
        ("data-failed", g.failed().to_string()),
        ("data-x-key", g.run.x.key.clone()),
        ("data-y-key", g.run.y.key.clone()),
        ("data-front", chart.front.len().to_string()),
        ("data-compute-ms", format!("{:.1}", g.compute_ms)),
        ("data-draw-ms", format!("{draw_ms:.2}")),
    ];
    if let Some(w) = t.wall_ms {
        attrs.push(("data-wall-ms", format!("{w:.1}")));
    }
    for (k, v) in attrs {
        let _ = c.set_attribute(k, &v);
    }
    if let Some(l) = &t.layout {
        layout_attributes(&c, l);
    }
}

/// Writes a drawn chart's layout on its canvas (for tools and tests): `data-plot` (left top right
/// bottom, device pixels) and `data-x-range`, `data-y-range` (data units, round-trip).
pub fn layout_attributes(c: &web_sys::HtmlCanvasElement, l: &ChartLayout) {
    let (left, top, right, bottom) = l.plot;
    let range = |r: (f64, f64)| format!("{} {}", round_trip(r.0), round_trip(r.1));
    for (k, v) in [
        ("data-plot", format!("{left} {top} {right} {bottom}")),
        ("data-x-range", range(l.x.range)),
        ("data-y-range", range(l.y.range)),
    ] {
        super::dom::set_attr(c, k, &v);
    }
}

/// The device pixel under a mouse event on the map's canvas.
fn pointer(c: &web_sys::HtmlCanvasElement, ev: &web_sys::MouseEvent) -> (f64, f64) {
    let r = c.get_bounding_client_rect();
    let sx = c.width() as f64 / r.width().max(1.0);
    let sy = c.height() as f64 / r.height().max(1.0);
    (
        (ev.client_x() as f64 - r.left()) * sx,
        (ev.client_y() as f64 - r.top()) * sy,
    )
}

/// The design under the pointer, if any.
fn picked(root: &Element, t: &TradeoffView, ev: &web_sys::MouseEvent) -> Option<usize> {
    let (g, l, c) = (
        t.grid.as_ref()?,
        t.layout.as_ref()?,
        canvas(root, CanvasId::Tradeoff)?,
    );
    let (px, py) = pointer(&c, ev);
    let r = c.get_bounding_client_rect();
    let dpr = c.width() as f64 / r.width().max(1.0);
    map::nearest(g, l, px, py, PICK_RADIUS_PX * dpr)
}

/// Shows the tooltip of the design under the pointer (or hides it).
pub fn on_hover(root: &Element, t: &TradeoffView, ev: &web_sys::MouseEvent) {
    let Some(tip) = query(root, &ElementId::TradeoffTip.selector()) else {
        return;
    };
    match (picked(root, t, ev), &t.grid) {
        (Some(i), Some(g)) => {
            tip.set_text_content(Some(&map::tooltip(g, i)));
            let _ = tip.remove_attribute("hidden");
            if let (Some(el), Some(fig)) = (
                tip.dyn_ref::<HtmlElement>(),
                tip.parent_element().map(|p| p.get_bounding_client_rect()),
            ) {
                let x = ev.client_x() as f64 - fig.left();
                let y = ev.client_y() as f64 - fig.top();
                // Keep the tip inside the figure: left or right of the pointer, above or below.
                let left = if x > 0.6 * fig.width() {
                    x - 250.0
                } else {
                    x + 14.0
                };
                let top = if y > 0.55 * fig.height() {
                    y - 140.0
                } else {
                    y + 14.0
                };
                let style = el.style();
                let _ = style.set_property("left", &format!("{:.0}px", left.max(0.0)));
                let _ = style.set_property("top", &format!("{:.0}px", top.max(0.0)));
            }
        }
        _ => hide_tip(root),
    }
}

pub fn hide_tip(root: &Element) {
    if let Some(tip) = query(root, &ElementId::TradeoffTip.selector()) {
        let _ = tip.set_attribute("hidden", "");
    }
}

/// The scenario of the design under a click, if any.
pub fn on_click(root: &Element, t: &TradeoffView, ev: &web_sys::MouseEvent) -> Option<Scenario> {
    let i = picked(root, t, ev)?;
    t.grid.as_ref()?.scenario_at(i).ok()
}
