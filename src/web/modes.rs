//! Page modes: projector mode (larger text and lines; the `present` class on `<html>`, the toggle
//! `#present-toggle` and `present=1` in the URL fragment), the user's reduced-motion preference, and
//! the keyboard: arrow keys over the view tabs (an ARIA tablist) and Shift+arrow for coarse slider
//! steps.

use std::cell::Cell;

use wasm_bindgen::JsCast;
use web_sys::{Element, Event, HtmlElement, HtmlInputElement, KeyboardEvent};

use super::dom::{self, query, query_all};
use crate::numeric::decimal;
use crate::present::controls::coarse_step;
use crate::present::element_ids::ElementId;

/// How much larger charts draw in projector mode.
pub const PROJECTOR_SCALE: f64 = 1.5;

fn html() -> Option<Element> {
    dom::document().ok()?.document_element()
}

thread_local! {
    /// Projector mode as [`set_present`] last set it: every chart's draw asks (its style), and asking
    /// the document is four calls into the browser.
    static PRESENT: Cell<Option<bool>> = const { Cell::new(None) };
}

/// Whether projector mode is on.
pub(super) fn is_present() -> bool {
    PRESENT.with(Cell::get).unwrap_or_else(class_present)
}

/// Whether `<html>` has the `present` class (mounting reads it: the page's start sets it from a
/// link).
pub(super) fn class_present() -> bool {
    html().is_some_and(|h| h.class_list().contains("present"))
}

/// The factor charts draw with (fonts and lines).
pub(super) fn chart_scale() -> f64 {
    if is_present() {
        PROJECTOR_SCALE
    } else {
        1.0
    }
}

/// Switches projector mode on or off.
pub(super) fn set_present(root: &Element, on: bool) {
    PRESENT.with(|p| p.set(Some(on)));
    if let Some(h) = html() {
        let _ = if on {
            h.class_list().add_1("present")
        } else {
            h.class_list().remove_1("present")
        };
    }
    if let Some(b) = query(root, &ElementId::PresentToggle.selector()) {
        let _ = b.set_attribute("aria-pressed", if on { "true" } else { "false" });
    }
}

/// The projector toggle. Returns whether the click was it.
pub(super) fn on_click(root: &Element, target: &Element) -> bool {
    if target
        .closest(&ElementId::PresentToggle.selector())
        .ok()
        .flatten()
        .is_none()
    {
        return false;
    }
    set_present(root, !is_present());
    true
}

/// Whether the user asks for reduced motion (then Play steps the animation instead of running it).
pub(super) fn reduced_motion() -> bool {
    dom::window()
        .ok()
        .and_then(|w| {
            w.match_media("(prefers-reduced-motion: reduce)")
                .ok()
                .flatten()
        })
        .is_some_and(|m| m.matches())
}

/// Arrow keys over the tabs; Shift+arrow on a slider. Returns whether the key was used.
pub(super) fn on_keydown(root: &Element, ev: &Event) -> bool {
    let Some(kev) = ev.dyn_ref::<KeyboardEvent>() else {
        return false;
    };
    let Some(target) = ev.target().and_then(|t| t.dyn_into::<Element>().ok()) else {
        return false;
    };
    let key = kev.key();
    if target.get_attribute("role").as_deref() == Some("tab") {
        let tabs = query_all(root, ".view-tabs [role=tab]");
        let Some(i) = tabs.iter().position(|t| *t == target) else {
            return false;
        };
        let n = tabs.len();
        let next = match key.as_str() {
            "ArrowRight" | "ArrowDown" => (i + 1) % n,
            "ArrowLeft" | "ArrowUp" => (i + n - 1) % n,
            "Home" => 0,
            "End" => n - 1,
            _ => return false,
        };
        ev.prevent_default();
        if let Some(t) = tabs[next].dyn_ref::<HtmlElement>() {
            let _ = t.focus();
            t.click();
        }
        return true;
    }
    if kev.shift_key() && target.get_attribute("data-role").as_deref() == Some("slider") {
        let Some(input) = target.dyn_ref::<HtmlInputElement>() else {
            return false;
        };
        let sign = match key.as_str() {
            "ArrowRight" | "ArrowUp" => 1.0,
            "ArrowLeft" | "ArrowDown" => -1.0,
            _ => return false,
        };
        let num = |a: &str| input.get_attribute(a).and_then(|v| decimal::parse(&v));
        let (Some(min), Some(max)) = (num("min"), num("max")) else {
            return false;
        };
        let step = num("step")
            .filter(|s| *s > 0.0)
            .unwrap_or((max - min) / 100.0);
        let value = decimal::parse(&input.value()).unwrap_or(min);
        let v = coarse_step(value, min, max, step, sign);
        ev.prevent_default();
        input.set_value(&v.to_string());
        for kind in ["input", "change"] {
            if let Ok(e) = Event::new_with_event_init_dict(kind, &{
                let init = web_sys::EventInit::new();
                init.set_bubbles(true);
                init
            }) {
                let _ = input.dispatch_event(&e);
            }
        }
        return true;
    }
    false
}
