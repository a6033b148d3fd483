//! The figures: the table `#metrics`, the stability badges `#badges`, the comfort row `#comfort` and
//! the random-road row `#random-road` and the cost panel `#cost-panel`.
//! Their markup is built in [`crate::present::figures`]; this module only puts it into the page, and
//! only where it changed, down to the rows and spans that changed: parsing the markup and building
//! its nodes is most of their cost.

use std::cell::RefCell;

use wasm_bindgen::prelude::*;
use web_sys::Element;

use super::dom::query;
use crate::core::analysis::Analysis;
use crate::present::chart_ids::CanvasId;
use crate::present::element_ids::ElementId;
use crate::present::markup_patch::{self, Patch};
use crate::present::{benchmarks, chart_summary, cost_panel, figures, hardware_figures};

/// Fills the figures of `a`, with the tuned PID's cost `tuned` in the cost panel.
pub fn render(root: &Element, a: &Analysis, tuned: Option<f64>) {
    let panels: [(ElementId, String); PANELS] = [
        (ElementId::Metrics, figures::metrics_table(a)),
        (ElementId::Badges, figures::badges(a)),
        (ElementId::Comfort, figures::comfort_row(a)),
        (ElementId::RandomRoad, figures::random_road_row(a)),
        (ElementId::Hardware, hardware_figures::hardware_row(a)),
        (ElementId::CostPanel, cost_panel::panel(a, tuned)),
        (ElementId::Benchmark, benchmarks::panel(a)),
    ];
    for (slot, (id, html)) in panels.into_iter().enumerate() {
        if let Some(e) = query(root, &id.selector()) {
            set_html(&e, slot, &html);
        }
    }
    // Each chart's text alternative, and the open lesson answers.
    for c in CanvasId::CHARTS {
        if let Some(e) = query(root, &format!("#{}", chart_summary::summary_id(c))) {
            e.set_text_content(Some(&chart_summary::summary(c, a)));
        }
    }
    super::lessons::refresh(root, a);
}

thread_local! {
    /// Per figures element, by its place in [`render`]'s list: the element [`set_html`] last set
    /// and the markup it set there.
    static SHOWN: RefCell<[Option<(Element, String)>; PANELS]> =
        const { RefCell::new([const { None }; PANELS]) };
}

/// How many figures elements [`render`] fills.
const PANELS: usize = 7;

/// Sets `e`'s content to `html`: nothing if this function set that markup there last, else only
/// the elements that changed since ([`markup_patch`]) if that is worth it, else all of it. (Only
/// this function writes these elements; another element, as after a new mount, is set whole.)
fn set_html(e: &Element, slot: usize, html: &str) {
    SHOWN.with(|shown| {
        let mut shown = shown.borrow_mut();
        let Some(last) = shown.get_mut(slot) else {
            return e.set_inner_html(html);
        };
        let old = last.as_ref().filter(|(at, _)| at == e).map(|(_, old)| old);
        if old.is_some_and(|old| old == html) {
            return;
        }
        let patched = old.is_some_and(|old| {
            let p = markup_patch::patches(old, html, markup_patch::PANEL_DEPTH);
            markup_patch::worth_patching(&p, html) && patch(e, &p)
        });
        if !patched {
            e.set_inner_html(html);
        }
        *last = Some((e.clone(), html.to_string()));
    });
}

#[wasm_bindgen]
extern "C" {
    /// `sprungPatch`, which `www/patch.js` defines (the page's `www/boot.js` imports it, and so do
    /// the wasm-bindgen tests, in `tests/browser/mod.rs`): applies the patches that
    /// [`markup_patch::encode`] wrote under `root`, in one call into the browser; false if a path
    /// leads nowhere or a text patch finds no text. It throws if the browser refuses a patch (or if
    /// the module was not loaded); the caller then sets the whole panel.
    #[wasm_bindgen(catch, js_name = sprungPatch)]
    fn apply_patches(root: &Element, ops: &[u32], text: &str) -> Result<bool, JsValue>;
}

/// Applies `patches` under `e`; false if they could not all be applied (the caller then sets
/// everything).
fn patch(e: &Element, patches: &[Patch<'_>]) -> bool {
    let (ops, text) = markup_patch::encode(patches);
    apply_patches(e, &ops, &text).unwrap_or(false)
}
