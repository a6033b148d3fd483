//! The page (wasm32 only): DOM wiring, app state and drawing, kept thin. It reads the controls into a
//! [`crate::Scenario`], calls the core through a cached [`crate::Engine`], and draws with
//! [`crate::present::charts`] on plotters-canvas backends. Input events are coalesced through one
//! requestAnimationFrame callback: each event only marks the state dirty and asks for a frame.
//!
//! One job per module: `app` mounts the page and runs the update in the one animation frame;
//! `state` is what the app keeps between frames; `events` are the listeners; `sync` reads and writes
//! the controls; `status` is the status line and the error messages; `share` is the URL, history,
//! localStorage and the toolbar's imports and downloads; `warmup` warms the JIT up; `canvas`, `backend`
//! and `views` draw the charts (`tradeoff` the trade-off map, `locus` the pole loci and readout);
//! `figures` fills the figures. The markup, the figures' markup and the
//! element and canvas ids are pure ([`crate::present::markup`], [`crate::present::figures`],
//! [`crate::present::element_ids`], [`crate::present::chart_ids`]).

mod app;
mod backend;
mod canvas;
mod dom;
mod events;
mod figures;
mod frames;
mod lessons;
mod locus;
mod modes;
mod share;
mod state;
mod status;
mod sync;
mod tradeoff;
mod tune;
mod views;
mod warmup;

pub use app::{mount, mount_with, App};
pub use share::STORAGE_KEY;
pub use state::MountOptions;

use wasm_bindgen::prelude::*;

/// Entry point: mounts the app into `#app` when the page has one (the test page has none; tests mount
/// their own).
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    console_error_panic_hook::set_once();
    let doc = dom::document()?;
    if let Some(root) = doc.get_element_by_id("app") {
        // The URL fragment wins; without one, the last settings kept in this browser.
        let win = dom::window()?;
        let hash = win.location().hash().unwrap_or_default();
        let fragment = if hash.trim_start_matches('#').is_empty() {
            win.local_storage()
                .ok()
                .flatten()
                .and_then(|s| s.get_item(STORAGE_KEY).ok().flatten())
                .unwrap_or_default()
        } else {
            hash
        };
        let decoded = crate::present::permalink::decode(&fragment);
        if crate::present::permalink::present_flag(&fragment) {
            if let Some(h) = doc.document_element() {
                let _ = h.class_list().add_1("present");
            }
        }
        let options = MountOptions {
            sync_url: true,
            storage: true,
        };
        let app = mount_with(&root, decoded.scenario, options)?;
        if !decoded.errors.is_empty() {
            app.show_messages(&decoded.errors);
        }
        // The page's app lives as long as the page.
        std::mem::forget(app);
    }
    Ok(())
}
