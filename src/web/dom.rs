//! Small DOM helpers.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement, HtmlSelectElement, Window};

pub fn window() -> Result<Window, JsError> {
    web_sys::window().ok_or_else(|| JsError::new("no window"))
}

pub fn document() -> Result<Document, JsError> {
    window()?
        .document()
        .ok_or_else(|| JsError::new("no document"))
}

pub fn now_ms() -> f64 {
    thread_local! {
        /// The window's `performance`, found once: finding it was two calls into JS per reading.
        static PERFORMANCE: Option<web_sys::Performance> =
            web_sys::window().and_then(|w| w.performance());
    }
    PERFORMANCE.with(|p| p.as_ref().map_or(0.0, |p| p.now()))
}

/// All elements under `root` matching `selector`.
pub fn query_all(root: &Element, selector: &str) -> Vec<Element> {
    let mut out = Vec::new();
    if let Ok(list) = root.query_selector_all(selector) {
        for i in 0..list.length() {
            if let Some(e) = list.item(i).and_then(|n| n.dyn_into::<Element>().ok()) {
                out.push(e);
            }
        }
    }
    out
}

pub fn query(root: &Element, selector: &str) -> Option<Element> {
    root.query_selector(selector).ok().flatten()
}

pub fn as_input(e: &Element) -> Option<HtmlInputElement> {
    e.dyn_ref::<HtmlInputElement>().cloned()
}

pub fn as_select(e: &Element) -> Option<HtmlSelectElement> {
    e.dyn_ref::<HtmlSelectElement>().cloned()
}

/// A CSS attribute-selector-safe quoting of a config path (paths are ours: letters, digits, dots, _).
pub fn attr_sel(attr: &str, value: &str) -> String {
    let clean: String = value
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '.' || *c == '_' || *c == '-')
        .collect();
    format!("[{attr}=\"{clean}\"]")
}

pub fn set_text(root: &Element, selector: &str, text: &str) {
    if let Some(e) = query(root, selector) {
        e.set_text_content(Some(text));
    }
}

/// Sets attribute `name` of `e` to `value` unless it holds that already: reading it is a call, writing
/// one a mutation, which a canvas with a role (the accessibility tree follows it) pays tens of
/// microseconds for.
pub fn set_attr(e: &Element, name: &str, value: &str) {
    if e.get_attribute(name).as_deref() != Some(value) {
        let _ = e.set_attribute(name, value);
    }
}

pub fn js_err(e: JsValue) -> JsError {
    JsError::new(&format!("{e:?}"))
}
