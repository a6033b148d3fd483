//! What the page says about itself: the status line `#status` (its text and the `data-*` timings that
//! tools and tests read), and the messages, `#error` and the one next to each control.

use web_sys::Element;

use super::dom::{self, attr_sel, query, query_all};
use crate::error::FieldError;
use crate::present::element_ids::ElementId;

/// The timings of an update, in milliseconds.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct UpdateTimes {
    /// From reading the controls to the analysis (for a staged run, the sum of its slices).
    pub compute_ms: f64,
    /// Of which the engine's own work.
    pub engine_ms: f64,
    /// Recording the settings in the URL and localStorage.
    pub remember_ms: f64,
    /// Drawing the charts and filling the figures.
    pub draw_ms: f64,
}

fn status(root: &Element) -> Option<Element> {
    query(root, &ElementId::Status.selector())
}

/// A long run in progress: `progress` of its stages (0–1) done.
pub(super) fn show_progress(root: &Element, samples: usize, progress: f64) {
    if let Some(status) = status(root) {
        let _ = status.set_attribute("data-progress", &format!("{progress:.3}"));
        status.set_text_content(Some(&format!(
            "computing {} samples per signal… {:.0} %",
            samples,
            100.0 * progress
        )));
    }
}

/// A long run has computed its last stage.
pub(super) fn clear_progress(root: &Element) {
    if let Some(status) = status(root) {
        let _ = status.remove_attribute("data-progress");
    }
}

/// The charts of a long run are being drawn, a chart per frame.
pub(super) fn show_drawing(root: &Element) {
    if let Some(status) = status(root) {
        status.set_text_content(Some("drawing…"));
    }
}

/// Update number `updates` is complete.
pub(super) fn show_done(root: &Element, t: &UpdateTimes, updates: u32) {
    if let Some(status) = status(root) {
        let _ = status.set_attribute("data-compute-ms", &format!("{:.3}", t.compute_ms));
        let _ = status.set_attribute("data-draw-ms", &format!("{:.3}", t.draw_ms));
        let _ = status.set_attribute("data-updates", &updates.to_string());
        let _ = status.set_attribute("data-engine-ms", &format!("{:.3}", t.engine_ms));
        let _ = status.set_attribute("data-remember-ms", &format!("{:.3}", t.remember_ms));
        let _ = status.set_attribute("data-frames-kept", &super::frames::kept().to_string());
        if updates == 1 {
            // Milliseconds since navigation start, for the start-up budget.
            let _ = status.set_attribute("data-first-draw-ms", &format!("{:.1}", dom::now_ms()));
        }
        status.set_text_content(Some(&format!(
            "computed in {:.1} ms · drawn in {:.1} ms · update {}",
            t.compute_ms, t.draw_ms, updates
        )));
    }
}

/// The JIT warm-up is done.
pub(super) fn mark_warm(root: &Element) {
    if let Some(status) = status(root) {
        let _ = status.set_attribute("data-warm", "1");
    }
}

/// Shows `errors` (replacing the ones shown): each next to its control, which is marked invalid, and
/// all of them in `#error`. No errors clear the messages.
pub(super) fn show_errors(root: &Element, errors: &[FieldError]) {
    // `root` carries ERRORS_SHOWN from the first message shown until they are cleared: without it
    // there is nothing to clear, and no errors means nothing to do (finding what to clear is two
    // selector queries over the whole page, a third of a millisecond of every slider move).
    if errors.is_empty() && !root.has_attribute(ERRORS_SHOWN) {
        return;
    }
    // Only the messages shown (clearing every control's, most of them empty, was a call each).
    for el in query_all(root, ".field-error:not(:empty)") {
        el.set_text_content(None);
    }
    for el in query_all(root, "[aria-invalid=true]") {
        let _ = el.remove_attribute("aria-invalid");
    }
    let mut summary = Vec::new();
    for FieldError { field, message } in errors {
        // Errors about a group (e.g. "lqr") go next to its first control.
        let target = query(
            root,
            &format!(".field-error{}", attr_sel("data-error-for", field)),
        )
        .or_else(|| {
            query_all(root, ".field-error").into_iter().find(|e| {
                e.get_attribute("data-error-for")
                    .is_some_and(|p| p.starts_with(&format!("{field}.")))
            })
        });
        if let Some(t) = target {
            t.set_text_content(Some(message));
        }
        for el in query_all(root, &format!("input{}", attr_sel("name", field))) {
            let _ = el.set_attribute("aria-invalid", "true");
        }
        summary.push(message.clone());
    }
    let text = if summary.is_empty() {
        let _ = root.remove_attribute(ERRORS_SHOWN);
        String::new()
    } else {
        let _ = root.set_attribute(ERRORS_SHOWN, "");
        format!("{} — showing the last good result.", summary.join("; "))
    };
    dom::set_text(root, &ElementId::Error.selector(), &text);
}

/// The attribute of the page's root while [`show_errors`] shows messages (only it writes them).
const ERRORS_SHOWN: &str = "data-errors-shown";
