//! The lessons panel: fetches `lessons/index.json` and each lesson file when the panel first opens (relative URLs,
//! so the page works from any sub-path), shows them ([`crate::present::lessons`] makes the markup),
//! and wires "Set up this lesson" (its permalink fragment, one history entry, and its view) and "Show
//! the answer" (the lesson's figures read from the current analysis, refreshed on every update).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{Element, Response};

use super::dom::{self, query, query_all};
use super::state::{load_scenario, State};
use crate::core::analysis::Analysis;
use crate::present::element_ids::ElementId;
use crate::present::format::html_escape;
use crate::present::lessons::{self, Lesson};
use crate::present::permalink;
use crate::present::view_model::View;

thread_local! {
    /// The lessons read so far (the page has one lessons panel).
    static LESSONS: RefCell<Vec<Lesson>> = const { RefCell::new(Vec::new()) };
    /// Whether the lessons were asked for (they are fetched when the panel first opens).
    static REQUESTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The text of the file at `url` (relative to the page).
pub(super) async fn fetch_text(url: &str) -> Result<String, String> {
    let win = dom::window().map_err(|_| "no window".to_string())?;
    let resp = JsFuture::from(win.fetch_with_str(url))
        .await
        .map_err(|_| format!("{url}: cannot be fetched"))?;
    let resp: Response = resp.dyn_into().map_err(|_| format!("{url}: no response"))?;
    if !resp.ok() {
        return Err(format!("{url}: HTTP {}", resp.status()));
    }
    let text = resp.text().map_err(|_| format!("{url}: no text"))?;
    JsFuture::from(text)
        .await
        .ok()
        .and_then(|t| t.as_string())
        .ok_or_else(|| format!("{url}: not text"))
}

/// Starts loading the lessons into the panel of `root` (once).
pub(super) fn load(root: &Element) {
    if REQUESTED.with(|r| r.replace(true)) {
        return;
    }
    let root = root.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let mut problems = Vec::new();
        let mut loaded = Vec::new();
        match fetch_text(lessons::INDEX)
            .await
            .and_then(|t| lessons::parse_index(&t))
        {
            Ok(names) => {
                for name in names {
                    match fetch_text(&format!("lessons/{name}")).await {
                        Ok(text) => match lessons::parse(&name, &text) {
                            Ok(l) => loaded.push(l),
                            Err(e) => problems.push(e),
                        },
                        Err(e) => problems.push(e),
                    }
                }
            }
            Err(e) => problems.push(e),
        }
        let mut html = lessons::list_markup(&loaded);
        for p in &problems {
            html.push_str(&format!(
                "<p class=\"lesson-problem\">{}</p>",
                html_escape(p)
            ));
        }
        if let Some(list) = query(&root, &ElementId::LessonsList.selector()) {
            list.set_inner_html(&html);
        }
        LESSONS.with(|l| *l.borrow_mut() = loaded);
    });
}

fn index_of(e: &Element, attr: &str) -> Option<usize> {
    e.get_attribute(attr)?.parse().ok()
}

/// Shows or hides the lessons panel (it takes the controls' column while shown).
fn toggle_panel(root: &Element) {
    let (Some(panel), Some(button)) = (
        query(root, &ElementId::Lessons.selector()),
        query(root, &ElementId::LessonsToggle.selector()),
    ) else {
        return;
    };
    let open = panel.has_attribute("hidden");
    if open {
        load(root);
        let _ = panel.remove_attribute("hidden");
    } else {
        let _ = panel.set_attribute("hidden", "");
    }
    let _ = button.set_attribute("aria-expanded", if open { "true" } else { "false" });
    if let Some(controls) = query(root, ".controls") {
        if open {
            let _ = controls.set_attribute("hidden", "");
        } else {
            let _ = controls.remove_attribute("hidden");
        }
    }
}

/// The lessons' buttons. Returns whether the click was one of them.
pub(super) fn on_click(st: &Rc<RefCell<State>>, target: &Element) -> bool {
    let root = st.borrow().root.clone();
    if target
        .closest(&ElementId::LessonsToggle.selector())
        .ok()
        .flatten()
        .is_some()
    {
        toggle_panel(&root);
        return true;
    }
    if let Some(b) = target.closest("[data-lesson-setup]").ok().flatten() {
        let Some(lesson) = index_of(&b, "data-lesson-setup")
            .and_then(|i| LESSONS.with(|l| l.borrow().get(i).cloned()))
        else {
            return true;
        };
        load_scenario(st, permalink::decode(&lesson.fragment).scenario, true);
        // Switch the view directly (a synthetic click on the tab would re-enter this listener).
        if let Some(v) = lesson.view.as_deref().and_then(View::from_key) {
            let mut s = st.borrow_mut();
            let s = &mut *s;
            super::views::show(&root, &mut s.views, v);
        }
        return true;
    }
    if let Some(b) = target.closest("[data-lesson-answer]").ok().flatten() {
        let Some(i) = index_of(&b, "data-lesson-answer") else {
            return true;
        };
        if let Some(div) = query(&root, &format!("#lesson-answer-{i}")) {
            let open = div.has_attribute("hidden");
            if open {
                let _ = div.remove_attribute("hidden");
                if let Some(a) = st.borrow().engine.last() {
                    fill(&div, i, a);
                }
            } else {
                let _ = div.set_attribute("hidden", "");
            }
            let _ = b.set_attribute("aria-expanded", if open { "true" } else { "false" });
            b.set_text_content(Some(if open {
                "Hide the answer"
            } else {
                "Show the answer"
            }));
        }
        return true;
    }
    false
}

fn fill(div: &Element, i: usize, a: &Analysis) {
    LESSONS.with(|l| {
        if let Some(lesson) = l.borrow().get(i) {
            div.set_inner_html(&lessons::answer_markup(lesson, a));
        }
    });
}

/// Refreshes every open answer from the current analysis.
pub(super) fn refresh(root: &Element, a: &Analysis) {
    for div in query_all(root, ".lesson-answer:not([hidden])") {
        if let Some(i) = div
            .id()
            .strip_prefix("lesson-answer-")
            .and_then(|n| n.parse().ok())
        {
            fill(&div, i, a);
        }
    }
}
