//! The figures: the table `#metrics`, the stability badges `#badges`, the comfort row `#comfort` and
//! the random-road row `#random-road` and the cost panel `#cost-panel`.
//! Their markup is built in [`crate::present::figures`]; this module only puts it into the page, and
//! only where it changed, down to the rows and spans that changed: parsing the markup and building
//! its nodes is most of their cost.

use std::cell::RefCell;

use web_sys::{Element, Node};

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

/// Applies `patches` under `e`; false if a path leads nowhere or a text patch finds no text (the
/// caller then sets everything).
fn patch(e: &Element, patches: &[Patch<'_>]) -> bool {
    patches.iter().all(|p| {
        let Some(target) = element_at(e, p.path()) else {
            return false;
        };
        match p {
            Patch::Inner(_, html) => target.set_inner_html(html),
            Patch::Outer(_, html) => target.set_outer_html(html),
            Patch::Attribute(_, name, value) => return target.set_attribute(name, value).is_ok(),
            Patch::Text(_, k, text) => match target.child_nodes().item(*k as u32) {
                Some(n) if n.node_type() == Node::TEXT_NODE => n.set_node_value(Some(text)),
                _ => return false,
            },
        }
        true
    })
}

/// The element at `path` (element-child indices) under `e`.
fn element_at(e: &Element, path: &[usize]) -> Option<Element> {
    let mut at = e.clone();
    for &i in path {
        let mut child = at.first_element_child()?;
        for _ in 0..i {
            child = child.next_element_sibling()?;
        }
        at = child;
    }
    Some(at)
}
