//! The figures: the table `#metrics`, the stability badges `#badges`, the comfort row `#comfort` and
//! the random-road row `#random-road` and the cost panel `#cost-panel`.
//! Their markup is built in [`crate::present::figures`]; this module only puts it into the page, and
//! only where it changed: parsing the markup and building its nodes is most of their cost.

use web_sys::Element;

use super::dom::query;
use crate::core::analysis::Analysis;
use crate::present::chart_ids::CanvasId;
use crate::present::chart_key::Fingerprint;
use crate::present::element_ids::ElementId;
use crate::present::{benchmarks, chart_summary, cost_panel, figures, hardware_figures};

/// Fills the figures of `a`, with the tuned PID's cost `tuned` in the cost panel.
pub fn render(root: &Element, a: &Analysis, tuned: Option<f64>) {
    for (id, html) in [
        (ElementId::Metrics, figures::metrics_table(a)),
        (ElementId::Badges, figures::badges(a)),
        (ElementId::Comfort, figures::comfort_row(a)),
        (ElementId::RandomRoad, figures::random_road_row(a)),
        (ElementId::Hardware, hardware_figures::hardware_row(a)),
        (ElementId::CostPanel, cost_panel::panel(a, tuned)),
        (ElementId::Benchmark, benchmarks::panel(a)),
    ] {
        if let Some(e) = query(root, &id.selector()) {
            set_html(&e, &html);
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

/// Sets `e`'s content to `html` unless it holds that markup already (as set by this function: the key
/// of its markup is kept in the element's `data-html-key`).
fn set_html(e: &Element, html: &str) {
    let key = format!("{:016x}", Fingerprint::default().text(html).finish());
    if e.get_attribute("data-html-key").as_deref() != Some(key.as_str()) {
        e.set_inner_html(html);
        let _ = e.set_attribute("data-html-key", &key);
    }
}
