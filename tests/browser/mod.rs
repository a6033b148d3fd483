//! Helpers shared by the browser tests (`tests/web.rs`, `tests/web_share.rs`, `tests/web_dom.rs`):
//! mounting a fresh app in the test page and driving its controls as a user does.
#![allow(dead_code)] // each test file uses its own subset

use sprung::web::{mount, App};
use sprung::Scenario;
use wasm_bindgen::JsCast;
use web_sys::{Element, Event, EventInit, HtmlInputElement};

pub fn document() -> web_sys::Document {
    web_sys::window().unwrap().document().unwrap()
}

#[wasm_bindgen::prelude::wasm_bindgen(module = "/www/patch.js")]
extern "C" {
    /// Whether `sprungPatch` is defined: importing `www/patch.js`, as `www/boot.js` does for the
    /// page, defines it, so that the tests' figures are patched as the page's are.
    fn installed() -> bool;
}

/// Mounts a fresh app (with the page's stylesheet and its patch module) in a 1280×800 box.
pub fn fresh_app(initial: Scenario) -> (Element, App) {
    assert!(installed(), "www/patch.js defines sprungPatch");
    let doc = document();
    if doc.get_element_by_id("sprung-test-style").is_none() {
        let style = doc.create_element("style").unwrap();
        style.set_id("sprung-test-style");
        style.set_text_content(Some(include_str!("../../www/style.css")));
        doc.head().unwrap().append_child(&style).unwrap();
    }
    let root = doc.create_element("div").unwrap();
    root.set_attribute("style", "width:1280px;height:800px;position:relative")
        .unwrap();
    doc.body().unwrap().append_child(&root).unwrap();
    let app = mount(&root, initial).unwrap();
    (root, app)
}

/// The element `sel` under `root` (the test fails if there is none).
pub fn q(root: &Element, sel: &str) -> Element {
    root.query_selector(sel)
        .unwrap()
        .unwrap_or_else(|| panic!("no element {sel}"))
}

/// The control of config key `path` with `data-role` `role` (slider, number, check).
pub fn input(root: &Element, path: &str, role: &str) -> HtmlInputElement {
    q(root, &format!("input[name=\"{path}\"][data-role={role}]"))
        .dyn_into()
        .unwrap()
}

pub fn number_box(root: &Element, path: &str) -> HtmlInputElement {
    input(root, path, "number")
}

pub fn slider(root: &Element, path: &str) -> HtmlInputElement {
    input(root, path, "slider")
}

/// Dispatches a bubbling event of type `kind` on `el`.
pub fn fire(el: &Element, kind: &str) {
    let init = EventInit::new();
    init.set_bubbles(true);
    let ev = Event::new_with_event_init_dict(kind, &init).unwrap();
    el.dispatch_event(&ev).unwrap();
}

/// Types a value into a number box as a user does (input event, then change).
pub fn type_into(root: &Element, path: &str, text: &str) {
    let b = number_box(root, path);
    b.set_value(text);
    fire(&b, "input");
    fire(&b, "change");
}

/// Waits for the next animation frame (the app's own rAF runs first, as it was requested earlier).
pub async fn next_frame() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .request_animation_frame(&resolve)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
}

/// Dispatches a bubbling mouse event of type `kind` at client pixel (`x`, `y`) on `el`.
pub fn mouse(el: &Element, kind: &str, x: f64, y: f64) {
    let init = web_sys::MouseEventInit::new();
    init.set_bubbles(true);
    init.set_client_x(x.round() as i32);
    init.set_client_y(y.round() as i32);
    let ev = web_sys::MouseEvent::new_with_mouse_event_init_dict(kind, &init).unwrap();
    el.dispatch_event(&ev).unwrap();
}

/// The client pixel of device pixel (`px`, `py`) of canvas `c` (its backing store may be larger than
/// its CSS box by devicePixelRatio).
pub fn client_of(c: &web_sys::HtmlCanvasElement, px: f64, py: f64) -> (f64, f64) {
    let r = c.get_bounding_client_rect();
    let k = r.width() / c.width() as f64;
    (r.left() + px * k, r.top() + py * k)
}
