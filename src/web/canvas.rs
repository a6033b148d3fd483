//! The page's canvases: finding one by its [`CanvasId`], sizing its backing store to the layout, and
//! its 2D context.

use std::cell::Cell;

use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, Element, HtmlCanvasElement, HtmlElement};

use super::dom::query;
use crate::present::chart_ids::CanvasId;

/// The canvas `id` under `root`.
pub(super) fn canvas(root: &Element, id: CanvasId) -> Option<HtmlCanvasElement> {
    query(root, &format!("#{}", id.id())).and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
}

/// The window's devicePixelRatio, at least 1.
pub(super) fn device_pixel_ratio() -> f64 {
    web_sys::window()
        .map(|w| w.device_pixel_ratio())
        .unwrap_or(1.0)
        .max(1.0)
}

thread_local! {
    /// Each canvas's CSS size at the last layout read, indexed by `CanvasId as usize`. A slider update
    /// draws with these: reading a size after the update has changed the DOM (a readout, the status)
    /// would force a layout in the middle of the update. [`forget_sizes`] drops them.
    static CSS_SIZES: Cell<[Option<(i32, i32)>; CanvasId::ALL.len()]> =
        const { Cell::new([None; CanvasId::ALL.len()]) };
}

/// Drops the remembered CSS sizes, so that the next size of every canvas is read from the layout
/// (after a resize, a change of view or mode, and at a frame without an update).
pub(super) fn forget_sizes() {
    CSS_SIZES.with(|c| c.set([None; CanvasId::ALL.len()]));
}

/// Canvas `id`'s CSS size: the remembered one, or read from the layout (and remembered).
fn css_size(canvas: &HtmlCanvasElement, id: CanvasId) -> (i32, i32) {
    let i = id as usize;
    if let Some(size) = CSS_SIZES.with(|c| c.get()[i]) {
        return size;
    }
    let el: &HtmlElement = canvas.unchecked_ref();
    let size = (el.client_width().max(1), el.client_height().max(1));
    CSS_SIZES.with(|c| {
        let mut sizes = c.get();
        sizes[i] = Some(size);
        c.set(sizes);
    });
    size
}

/// The backing-store size that matches canvas `id`'s CSS size at `dpr`.
pub(super) fn backing_size(canvas: &HtmlCanvasElement, id: CanvasId, dpr: f64) -> (u32, u32) {
    let (w, h) = css_size(canvas, id);
    (
        (f64::from(w) * dpr).round() as u32,
        (f64::from(h) * dpr).round() as u32,
    )
}

/// Sizes canvas `id`'s backing store to its CSS size × devicePixelRatio and returns the ratio.
pub(super) fn fit_canvas(canvas: &HtmlCanvasElement, id: CanvasId) -> f64 {
    let dpr = device_pixel_ratio();
    let (w, h) = backing_size(canvas, id, dpr);
    if canvas.width() != w {
        canvas.set_width(w);
    }
    if canvas.height() != h {
        canvas.set_height(h);
    }
    dpr
}

/// Whether canvas `id`'s backing store no longer matches its CSS size at `dpr` (the layout changed
/// since it was drawn).
pub(super) fn needs_refit(canvas: &HtmlCanvasElement, id: CanvasId, dpr: f64) -> bool {
    let (w, h) = backing_size(canvas, id, dpr);
    canvas.width() != w || canvas.height() != h
}

/// The canvas's 2D context.
pub(super) fn context_2d(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}
