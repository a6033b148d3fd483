//! Everything that takes the settings off the page or brings them in: the URL fragment and history
//! (permalinks, back/forward), localStorage, the toolbar (copy link, export/import config, CSV and PNG
//! downloads) and the `#share` line that reports on them.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Element, Event};

use super::canvas::canvas;
use super::dom::{self, as_input, query};
use super::modes;
use super::state::{load_scenario, request_frame, Frame, State};
use super::status::show_errors;
use crate::core::scenario::Scenario;
use crate::error::FieldError;
use crate::present::chart_ids::CanvasId;
use crate::present::element_ids::ElementId;
use crate::present::permalink;
use crate::present::script_export::{self, ScriptFormat};

/// The localStorage key of the last good settings (a permalink fragment).
pub const STORAGE_KEY: &str = "sprung.last";

/// Gives the app its debounced URL/storage writer (see [`remember`]).
pub(super) fn install_url_writer(state: &Rc<RefCell<State>>) {
    let st = state.clone();
    let writer: Rc<Closure<dyn FnMut()>> = Rc::new(Closure::new(move || {
        let mut s = st.borrow_mut();
        s.url_timer = None;
        write_url(&mut s, false);
    }));
    state.borrow_mut().url_writer = Some(writer);
}

/// Records the new settings in the URL and localStorage. A committed change (a slider released, a box
/// left, a preset) is written at once as a new history entry; while a slider is dragged the write is
/// debounced, because history.replaceState and localStorage cost milliseconds per call.
pub(super) fn remember(s: &mut State) {
    if !s.options.sync_url && !s.options.storage {
        return;
    }
    let win = web_sys::window();
    if let (Some(win), Some(t)) = (&win, s.url_timer.take()) {
        win.clear_timeout_with_handle(t);
    }
    if std::mem::take(&mut s.push_history) {
        write_url(s, true);
        return;
    }
    if let (Some(win), Some(writer)) = (&win, s.url_writer.clone()) {
        let cb: &Closure<dyn FnMut()> = &writer;
        s.url_timer = win
            .set_timeout_with_callback_and_timeout_and_arguments_0(cb.as_ref().unchecked_ref(), 300)
            .ok();
    }
}

/// Writes the permalink of the current settings now.
fn write_url(s: &mut State, push: bool) {
    let fragment = permalink::with_present(&permalink::encode(&s.scenario), modes::is_present());
    if s.options.sync_url && fragment != s.fragment {
        if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
            let url = format!("#{fragment}");
            let _ = if push {
                history.push_state_with_url(&JsValue::NULL, "", Some(&url))
            } else {
                history.replace_state_with_url(&JsValue::NULL, "", Some(&url))
            };
        }
    }
    if s.options.storage {
        if let Some(storage) = web_sys::window().and_then(|w| w.local_storage().ok().flatten()) {
            let _ = storage.set_item(STORAGE_KEY, &fragment);
        }
    }
    s.fragment = fragment;
}

/// Rewrites the URL (in place) after projector mode was switched, so that a link carries it.
pub(super) fn write_present_flag(st: &Rc<RefCell<State>>) {
    write_url(&mut st.borrow_mut(), false);
}

/// Back/forward or a hand-edited fragment: restores the settings of that entry (our own writes are
/// not navigation).
pub(super) fn on_navigate(st: &Rc<RefCell<State>>, fr: &Frame) {
    let hash = web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default();
    let fragment = hash.trim_start_matches('#').to_string();
    if fragment == st.borrow().fragment {
        return;
    }
    let decoded = permalink::decode(&fragment);
    {
        let root = st.borrow().root.clone();
        modes::set_present(&root, permalink::present_flag(&fragment));
    }
    load_scenario(st, decoded.scenario, false);
    st.borrow_mut().fragment = fragment;
    if !decoded.errors.is_empty() {
        let root = st.borrow().root.clone();
        show_errors(&root, &decoded.errors);
    }
    request_frame(st, fr);
}

/// Whether `ev` comes from the config file chooser.
pub(super) fn is_import_input(ev: &Event) -> bool {
    ev.target()
        .and_then(|t| t.dyn_into::<Element>().ok())
        .is_some_and(|e| e.id() == ElementId::ImportFile.id())
}

fn set_share(root: &Element, text: &str) {
    dom::set_text(root, &ElementId::Share.selector(), text);
}

/// Saves `data` as a file named `name`.
fn download(name: &str, mime: &str, data: &str) -> Result<(), JsValue> {
    let parts = js_sys::Array::of1(&JsValue::from_str(data));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let r = download_url(name, &url);
    web_sys::Url::revoke_object_url(&url)?;
    r
}

fn download_url(name: &str, url: &str) -> Result<(), JsValue> {
    let doc = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| JsValue::from_str("no document"))?;
    let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
    a.set_href(url);
    a.set_download(name);
    a.click();
    Ok(())
}

/// The toolbar's buttons.
pub(super) fn on_action(st: &Rc<RefCell<State>>, ev: &Event) {
    let Some(target) = ev.target().and_then(|t| t.dyn_into::<Element>().ok()) else {
        return;
    };
    let Some(button) = target.closest("button[data-action]").ok().flatten() else {
        return;
    };
    let action = button.get_attribute("data-action").unwrap_or_default();
    let (root, scenario) = {
        let s = st.borrow();
        (s.root.clone(), s.scenario.clone())
    };
    let result: Result<(), JsValue> = match action.as_str() {
        "copy-link" => {
            let href = web_sys::window()
                .and_then(|w| w.location().href().ok())
                .unwrap_or_default();
            let base = href.split('#').next().unwrap_or_default().to_string();
            let link = format!("{base}#{}", permalink::encode(&scenario));
            if let Some(win) = web_sys::window() {
                let _ = win.navigator().clipboard().write_text(&link);
            }
            set_share(&root, &format!("link copied: {link}"));
            Ok(())
        }
        "export" => download(
            "sprung-config.json",
            "application/json",
            &scenario.to_json_pretty(),
        ),
        "import" => {
            if let Some(input) =
                query(&root, &ElementId::ImportFile.selector()).and_then(|e| as_input(&e))
            {
                input.set_value("");
                input.click();
            }
            Ok(())
        }
        "csv" => {
            let csv = st
                .borrow()
                .engine
                .last()
                .map(crate::present::export::simulate_csv);
            match csv {
                Some(text) => download("sprung-simulate.csv", "text/csv", &text),
                None => Ok(()),
            }
        }
        "script-python" | "script-matlab" => {
            let f = ScriptFormat::from_key(action.strip_prefix("script-").unwrap_or_default())
                .unwrap_or(ScriptFormat::Python);
            // The template is a file next to the page (not compiled in): fetch it, then download.
            let root = root.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let made = super::lessons::fetch_text(f.template_name())
                    .await
                    .map_err(|e| FieldError::new(f.template_name(), e))
                    .and_then(|t| {
                        script_export::script_from(&t, &scenario, f).map_err(FieldError::from)
                    });
                match made {
                    Ok(text) => {
                        let _ = download(f.file_name(), f.mime(), &text);
                    }
                    Err(e) => show_errors(&root, &[e]),
                }
            });
            Ok(())
        }
        "png" => {
            for id in CanvasId::PNG {
                if let Some(c) = canvas(&root, id) {
                    if let Ok(url) = c.to_data_url() {
                        let _ = download_url(&id.png_file_name(), &url);
                    }
                }
            }
            Ok(())
        }
        _ => Ok(()),
    };
    if let Err(e) = result {
        set_share(&root, &format!("{action} failed: {e:?}"));
    }
}

/// Reads the chosen config file; a bad file shows its message and changes nothing.
pub(super) fn import_file(st: &Rc<RefCell<State>>, fr: &Frame, ev: &Event) {
    let Some(input) = ev
        .target()
        .and_then(|t| t.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let Some(file) = input.files().and_then(|f| f.get(0)) else {
        return;
    };
    let st = st.clone();
    let fr = fr.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let root = st.borrow().root.clone();
        let text = match wasm_bindgen_futures::JsFuture::from(file.text()).await {
            Ok(t) => t.as_string().unwrap_or_default(),
            Err(e) => {
                show_errors(
                    &root,
                    &[FieldError::new(
                        "config",
                        format!("could not read the file: {e:?}"),
                    )],
                );
                return;
            }
        };
        import_text(&st, &fr, &text);
    });
}

/// Applies a config JSON (the schema of `sprung --config`).
fn import_text(st: &Rc<RefCell<State>>, fr: &Frame, text: &str) {
    let root = st.borrow().root.clone();
    match Scenario::from_json(text) {
        Ok(s) => {
            load_scenario(st, s, true);
            set_share(&root, "config imported");
            request_frame(st, fr);
        }
        Err(e) => {
            let field = e.field().unwrap_or_else(|| "config".into());
            show_errors(&root, &[FieldError::new(field, format!("import: {e}"))]);
        }
    }
}
