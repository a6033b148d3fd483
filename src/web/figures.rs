//! The figures: the table `#metrics`, the stability badges `#badges`, the comfort row `#comfort` and
//! the random-road row `#random-road` and the cost panel `#cost-panel`.
//! Their markup is built in [`crate::present::figures`]; this module only puts it into the page.

use web_sys::Element;

use super::dom::query;
use crate::core::analysis::Analysis;
use crate::present::chart_ids::CanvasId;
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
            e.set_inner_html(&html);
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
