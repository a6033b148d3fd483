//! The app's event listeners. Each event only changes the state (a control edited, a preset chosen,
//! a view switched) and asks for the animation frame; the update runs there ([`super::app`]).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, Event, EventTarget, MouseEvent};

use super::dom::{self, as_select};
use super::state::{load_scenario, request_frame, Frame, MountOptions, State};
use super::{lessons, locus, modes, share, sync, tradeoff, tune, views};
use crate::core::scenario::Preset;
use crate::core::Output;
use crate::present::chart_ids::CanvasId;
use crate::present::controls;
use crate::present::element_ids::ElementId;
use crate::present::view_model::pz_view;

/// An event listener the app added: (target, event type, callback). Removed by [`remove`].
pub(super) type Listener = (EventTarget, &'static str, Closure<dyn FnMut(Event)>);

/// Adds `cb` as the listener of `kind` events on `target`.
fn add(
    listeners: &mut Vec<Listener>,
    target: EventTarget,
    kind: &'static str,
    cb: Closure<dyn FnMut(Event)>,
) -> Result<(), JsError> {
    target
        .add_event_listener_with_callback(kind, cb.as_ref().unchecked_ref())
        .map_err(dom::js_err)?;
    listeners.push((target, kind, cb));
    Ok(())
}

/// Removes the listeners.
pub(super) fn remove(listeners: &[Listener]) {
    for (target, kind, cb) in listeners {
        let _ = target.remove_event_listener_with_callback(kind, cb.as_ref().unchecked_ref());
    }
}

/// The element an event happened on.
fn target_element(ev: &Event) -> Option<Element> {
    ev.target().and_then(|t| t.dyn_into::<Element>().ok())
}

/// Listens to the controls, the buttons, the window's size and (with `options.sync_url`) the
/// history.
pub(super) fn listen(
    state: &Rc<RefCell<State>>,
    frame: &Frame,
    root: &Element,
    options: MountOptions,
) -> Result<Vec<Listener>, JsError> {
    let mut listeners = Vec::new();
    for kind in ["input", "change"] {
        let st = state.clone();
        let fr = frame.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            if ev.type_() == "change" && share::is_import_input(&ev) {
                share::import_file(&st, &fr, &ev);
                return;
            }
            if let Some(target) = target_element(&ev) {
                if views::on_input(&mut st.borrow_mut().views, &target) {
                    request_frame(&st, &fr);
                    return;
                }
            }
            on_input(&st, &ev);
            if ev.type_() == "change" {
                st.borrow_mut().push_history = true;
            }
            request_frame(&st, &fr);
        });
        add(&mut listeners, root.clone().into(), kind, cb)?;
    }
    {
        let st = state.clone();
        let fr = frame.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            if on_canvas_click(&st, &ev) {
                request_frame(&st, &fr);
                return;
            }
            if let Some(target) = target_element(&ev) {
                let root = st.borrow().root.clone();
                if modes::on_click(&root, &target) {
                    {
                        let mut s = st.borrow_mut();
                        s.dirty = true;
                        s.redraw = true;
                    }
                    share::write_present_flag(&st);
                    request_frame(&st, &fr);
                    return;
                }
                if lessons::on_click(&st, &target) {
                    request_frame(&st, &fr);
                    return;
                }
                if tune::on_click(&st, &target) {
                    request_frame(&st, &fr);
                    return;
                }
                let ours = {
                    let mut s = st.borrow_mut();
                    let s = &mut *s;
                    views::on_click(&s.root, &mut s.views, &target)
                };
                if ours {
                    request_frame(&st, &fr);
                    return;
                }
            }
            if on_click(&st, &ev) {
                st.borrow_mut().push_history = true;
                request_frame(&st, &fr);
            } else {
                share::on_action(&st, &ev);
            }
        });
        add(&mut listeners, root.clone().into(), "click", cb)?;
    }
    {
        let st = state.clone();
        let fr = frame.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |_ev: Event| {
            {
                let mut s = st.borrow_mut();
                s.dirty = true;
                s.redraw = true;
            }
            request_frame(&st, &fr);
        });
        add(&mut listeners, dom::window()?.into(), "resize", cb)?;
    }
    // Arrow keys over the tabs, Shift+arrow on a slider.
    {
        let r = root.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            modes::on_keydown(&r, &ev);
        });
        add(&mut listeners, root.clone().into(), "keydown", cb)?;
    }
    // A slider with a pole locus shows it while it has focus.
    for kind in ["focusin", "focusout"] {
        let st = state.clone();
        let fr = frame.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            let Some(key) = target_element(&ev).and_then(|t| locus::slider_key(&t)) else {
                return;
            };
            {
                let mut s = st.borrow_mut();
                let lv = &mut s.views.locus;
                if ev.type_() == "focusin" {
                    lv.focused = Some(key);
                } else if lv.focused.as_deref() == Some(key.as_str()) {
                    lv.focused = None;
                }
            }
            request_frame(&st, &fr);
        });
        add(&mut listeners, root.clone().into(), kind, cb)?;
    }
    // Hovering the trade-off map and the pole-zero map.
    for kind in ["mousemove", "mouseout"] {
        let st = state.clone();
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            on_pointer(&st, &ev);
        });
        add(&mut listeners, root.clone().into(), kind, cb)?;
    }
    if options.sync_url {
        // Back/forward (and a hand-edited fragment) restore the settings of that entry.
        for kind in ["popstate", "hashchange"] {
            let st = state.clone();
            let fr = frame.clone();
            let cb = Closure::<dyn FnMut(Event)>::new(move |_ev: Event| {
                share::on_navigate(&st, &fr);
            });
            add(&mut listeners, dom::window()?.into(), kind, cb)?;
        }
    }
    Ok(listeners)
}

/// The pole-zero map's selects, and the controls: keeps a slider and its number box in step, and
/// marks the state dirty.
fn on_input(st: &Rc<RefCell<State>>, ev: &Event) {
    let Some(target) = target_element(ev) else {
        return;
    };
    let id = ElementId::from_id(&target.id());
    if let Some(id @ (ElementId::PzOutput | ElementId::PzView)) = id {
        let mut s = st.borrow_mut();
        if let Some(sel) = as_select(&target) {
            if id == ElementId::PzOutput {
                s.pz_output = Output::from_key(&sel.value()).unwrap_or(Output::Travel);
            } else {
                s.pz_view = pz_view(&sel.value());
            }
        }
        s.dirty = true;
        s.redraw = true;
        return;
    }
    let Some(path) = target.get_attribute("name") else {
        return;
    };
    let Some(spec) = controls::spec(&path) else {
        return;
    };
    let root = st.borrow().root.clone();
    sync::pair(&root, &target, &path, spec);
    if path == "lqr.weighting" {
        if let Some(w) = as_select(&target).and_then(|s| controls::weighting_of(&s.value())) {
            sync::show_relevant(&root, w);
        }
    }
    let mut s = st.borrow_mut();
    if let Some(key) = locus::slider_key(&target) {
        // Dragging shows the slider's locus (until the drag ends, or focus leaves it).
        s.views.locus.dragging = (ev.type_() == "input").then_some(key);
    }
    s.reads.touch(&path);
    s.last_edited = Some(path);
    s.dirty = true;
}

/// The mouse over a chart: the trade-off map's tooltip, the pole readout.
fn on_pointer(st: &Rc<RefCell<State>>, ev: &Event) {
    let (Some(target), Some(mouse)) = (target_element(ev), ev.dyn_ref::<MouseEvent>()) else {
        return;
    };
    let s = st.borrow();
    match CanvasId::from_id(&target.id()) {
        Some(CanvasId::Tradeoff) if ev.type_() == "mousemove" => {
            tradeoff::on_hover(&s.root, &s.views.tradeoff, mouse)
        }
        Some(CanvasId::Tradeoff) => tradeoff::hide_tip(&s.root),
        Some(CanvasId::Poles) if ev.type_() == "mousemove" => {
            if let Some(a) = s.engine.last() {
                locus::on_pointer(&s.root, &s.views.locus, a, mouse);
            }
        }
        _ => {}
    }
}

/// A click (or tap) on a chart: a design of the trade-off map loads its weights (one history entry);
/// a pole shows its readout. Returns whether the click was on such a chart.
fn on_canvas_click(st: &Rc<RefCell<State>>, ev: &Event) -> bool {
    let (Some(target), Some(mouse)) = (target_element(ev), ev.dyn_ref::<MouseEvent>()) else {
        return false;
    };
    match CanvasId::from_id(&target.id()) {
        Some(CanvasId::Tradeoff) => {
            let picked = {
                let s = st.borrow();
                tradeoff::on_click(&s.root, &s.views.tradeoff, mouse)
            };
            if let Some(scenario) = picked {
                load_scenario(st, scenario, true);
            }
            true
        }
        Some(CanvasId::Poles) => {
            let s = st.borrow();
            if let Some(a) = s.engine.last() {
                locus::on_pointer(&s.root, &s.views.locus, a, mouse);
            }
            true
        }
        _ => false,
    }
}

/// Preset buttons. Returns whether an update is needed.
fn on_click(st: &Rc<RefCell<State>>, ev: &Event) -> bool {
    let Some(target) = target_element(ev) else {
        return false;
    };
    let Some(button) = target.closest("button[data-preset]").ok().flatten() else {
        return false;
    };
    let Some(preset) = button
        .get_attribute("data-preset")
        .and_then(|k| Preset::from_key(&k))
    else {
        return false;
    };
    load_scenario(st, preset.scenario(), true);
    true
}
