//! The pole-zero map's locus and readout: while a slider with a locus is dragged or has focus, the
//! map draws how each closed-loop pole it affects moves over the slider's whole range (computed a
//! time-boxed slice per frame, cached per scenario minus that key); hovering or tapping a pole shows
//! its s, natural frequency and damping in `#pole-readout`. The logic is in
//! [`crate::present::pole_locus`].

use web_sys::{Element, MouseEvent};

use super::canvas::canvas;
use super::dom;
use super::views::draw_on;
use crate::core::analysis::Analysis;
use crate::core::Output;
use crate::present::chart_ids::CanvasId;
use crate::present::charts::{self, ChartLayout, PzView};
use crate::present::element_ids::ElementId;
use crate::present::pole_locus::{self as logic, LocusCache};

/// Pixels (CSS) within which the pointer picks a pole.
const PICK_RADIUS_PX: f64 = 10.0;

/// The state of the locus and the readout.
#[derive(Debug, Default)]
pub struct LocusView {
    /// The slider that has focus, and the one being dragged (by config key).
    pub focused: Option<String>,
    pub dragging: Option<String>,
    cache: LocusCache,
    /// The key whose locus the map on screen shows (so that it is redrawn when that changes).
    shown: Option<String>,
    /// The active locus still has values to compute.
    pub pending: bool,
    pub layout: Option<ChartLayout>,
}

impl LocusView {
    /// The key whose locus is shown: the slider dragged, else the one with focus.
    pub fn active(&self) -> Option<&str> {
        self.dragging.as_deref().or(self.focused.as_deref())
    }

    /// Whether the map must be redrawn: a locus to show, to change or to take away.
    pub fn stale(&self) -> bool {
        self.shown.as_deref() != self.active()
    }

    /// Computes a slice of the active locus (for `a`'s scenario), `budget_ms` long. Returns whether
    /// it computed anything.
    pub fn step(&mut self, a: &Analysis, budget_ms: f64) -> bool {
        self.pending = false;
        let Some(key) = self.active().map(str::to_string) else {
            return false;
        };
        match self.cache.get(&a.scenario, &key) {
            Ok(l) if !l.is_complete() => {
                let n = l.step_for(&mut dom::now_ms, budget_ms);
                self.pending = !l.is_complete();
                n > 0
            }
            _ => false,
        }
    }
}

/// Whether `el` is a slider with a locus; its key.
pub fn slider_key(el: &Element) -> Option<String> {
    if el.get_attribute("data-role").as_deref() != Some("slider") {
        return None;
    }
    el.get_attribute("name").filter(|k| logic::has_locus(k))
}

/// Draws the pole-zero map, with the active locus over it.
pub fn draw_poles(root: &Element, lv: &mut LocusView, a: &Analysis, o: Output, view: PzView) {
    let overlay = lv.active().map(str::to_string).and_then(|key| {
        let l = lv.cache.get(&a.scenario, &key).ok()?;
        Some((key, l.done(), l.compute_ms, logic::overlay(l, a)))
    });
    lv.shown = lv.active().map(str::to_string);
    let t0 = dom::now_ms();
    lv.layout = draw_on(root, CanvasId::Poles, |area, st| {
        charts::draw_pole_zero_with(area, a, o, st, view, overlay.as_ref().map(|o| &o.3))
    });
    let draw_ms = dom::now_ms() - t0;
    let Some(c) = canvas(root, CanvasId::Poles) else {
        return;
    };
    if let Some(l) = &lv.layout {
        super::tradeoff::layout_attributes(&c, l);
    }
    let _ = c.set_attribute("data-draw-ms", &format!("{draw_ms:.2}"));
    match &overlay {
        Some((key, done, ms, _)) => {
            dom::set_attr(&c, "data-locus", key);
            dom::set_attr(&c, "data-locus-values", &done.to_string());
            dom::set_attr(&c, "data-locus-ms", &format!("{ms:.2}"));
        }
        None => {
            for k in ["data-locus", "data-locus-values", "data-locus-ms"] {
                let _ = c.remove_attribute(k);
            }
        }
    }
}

/// Shows the readout of the pole under the pointer (keeps the last one when there is none).
pub fn on_pointer(root: &Element, lv: &LocusView, a: &Analysis, ev: &MouseEvent) {
    let (Some(l), Some(c)) = (&lv.layout, canvas(root, CanvasId::Poles)) else {
        return;
    };
    let r = c.get_bounding_client_rect();
    let k = c.width() as f64 / r.width().max(1.0);
    let px = (ev.client_x() as f64 - r.left()) * k;
    let py = (ev.client_y() as f64 - r.top()) * k;
    if let Some((w, p)) = logic::nearest_pole(a, l, px, py, PICK_RADIUS_PX * k) {
        dom::set_text(
            root,
            &ElementId::PoleReadout.selector(),
            &logic::pole_readout(w, &p),
        );
    }
}
