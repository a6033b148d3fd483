//! The page's canvases: finding one by its [`CanvasId`], sizing its backing store to the layout, and
//! its 2D context.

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

/// The backing-store size that matches a canvas's CSS size at `dpr`.
pub(super) fn backing_size(canvas: &HtmlCanvasElement, dpr: f64) -> (u32, u32) {
    let el: &HtmlElement = canvas.unchecked_ref();
    let w = (el.client_width().max(1) as f64 * dpr).round() as u32;
    let h = (el.client_height().max(1) as f64 * dpr).round() as u32;
    (w, h)
}

/// Sizes a canvas's backing store to its CSS size × devicePixelRatio and returns the ratio.
pub(super) fn fit_canvas(canvas: &HtmlCanvasElement) -> f64 {
    let dpr = device_pixel_ratio();
    let (w, h) = backing_size(canvas, dpr);
    if canvas.width() != w {
        canvas.set_width(w);
    }
    if canvas.height() != h {
        canvas.set_height(h);
    }
    dpr
}

/// Whether a canvas's backing store no longer matches its CSS size at `dpr` (the layout changed since
/// it was drawn).
pub(super) fn needs_refit(canvas: &HtmlCanvasElement, dpr: f64) -> bool {
    let (w, h) = backing_size(canvas, dpr);
    canvas.width() != w || canvas.height() != h
}

/// The canvas's 2D context.
pub(super) fn context_2d(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}
