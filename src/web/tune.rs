//! The Tune PID button: a [`Tuner`] run a few evaluations at a time, time-boxed in each animation
//! frame (as the trade-off map's designs are), its progress in `#tune-progress`; when it is done the
//! tuned gains load as one history entry, as a preset does. Cancel drops it.

use std::cell::RefCell;
use std::rc::Rc;

use web_sys::Element;

use super::dom::{self, query};
use super::state::{load_scenario, State};
use super::status;
use crate::core::tune::Tuner;
use crate::error::FieldError;
use crate::present::element_ids::ElementId;
use crate::present::tuning::progress_text;

/// Milliseconds of tuning per frame (see [`tick`]): an evaluation starts only if one more, at the mean
/// cost so far, fits. 6 ms leaves room under the 16 ms frame budget for an evaluation that takes a few
/// times its usual time (a JIT tier-up or a collection in the browser).
const TUNE_BUDGET_MS: f64 = 6.0;

fn show(root: &Element, progress: Option<f64>) {
    if let Some(p) = query(root, &ElementId::TuneProgress.selector()) {
        let (text, value) = progress.map_or((String::new(), String::new()), |f| {
            (progress_text(f), format!("{f}"))
        });
        p.set_text_content(Some(&text));
        let _ = p.set_attribute("data-progress", &value);
    }
    if let Some(c) = query(root, &ElementId::TuneCancel.selector()) {
        let _ = c.toggle_attribute_with_force("hidden", progress.is_none());
    }
}

/// Records the work of one tuning frame in `#tune-progress`: `data-tick-ms` (this frame) and
/// `data-tick-max-ms` (the longest of this run; `reset` starts a run, and empties `data-follow-up-ms`,
/// see [`watch_frame`]). The page check reads them: a
/// frame's own work, apart from what else the machine does.
fn record_tick(root: &Element, ms: f64, reset: bool) {
    if let Some(p) = query(root, &ElementId::TuneProgress.selector()) {
        let before = if reset {
            0.0
        } else {
            p.get_attribute("data-tick-max-ms")
                .and_then(|v| crate::numeric::decimal::parse(&v))
                .unwrap_or(0.0)
        };
        let _ = p.set_attribute("data-tick-ms", &format!("{ms:.2}"));
        let _ = p.set_attribute("data-tick-max-ms", &format!("{:.2}", before.max(ms)));
        if reset {
            let _ = p.set_attribute("data-follow-up-ms", "");
        }
    }
}

/// A click on Tune PID or Cancel. Returns whether it was one (then a frame is wanted).
pub(super) fn on_click(st: &Rc<RefCell<State>>, target: &Element) -> bool {
    let id = target.id();
    let mut s = st.borrow_mut();
    let root = s.root.clone();
    match ElementId::from_id(&id) {
        Some(ElementId::TunePid) => {
            match Tuner::new(&s.scenario) {
                Ok(t) => {
                    s.tuner = Some((s.scenario.clone(), t));
                    s.tune_load = None;
                    s.tune_work = (0.0, 0);
                    show(&root, Some(0.0));
                    record_tick(&root, 0.0, true);
                }
                Err(e) => status::show_errors(&root, &[FieldError::from(e)]),
            }
            true
        }
        Some(ElementId::TuneCancel) => {
            s.tuner = None;
            s.tune_load = None;
            show(&root, None);
            true
        }
        _ => false,
    }
}

/// One frame of a tuning in progress: evaluations for about [`TUNE_BUDGET_MS`]; at the end (in later
/// frames) the tuned scenario is remembered for the cost panel and loaded (one history entry).
pub(super) fn tick(st: &Rc<RefCell<State>>) {
    let mut s = st.borrow_mut();
    let root = s.root.clone();
    let start = dom::now_ms();
    // Each frame does one thing, so that none is long: tuning slices; then pruning the result, a term
    // per frame; then loading it into the controls; then its update, staged (see `app::run_update`).
    if let Some(scenario) = s.tune_load.take() {
        s.stage_next = true;
        drop(s);
        load_scenario(st, scenario, true);
        record_tick(&root, dom::now_ms() - start, false);
        return;
    }
    let Some(finished) = s.tuner.as_ref().map(|(_, t)| t.is_done()) else {
        return;
    };
    if !finished {
        // Cost evaluations until the next one, at the mean cost of one so far, would not fit in the
        // budget (the first frame runs one, to measure). An iteration cut short is replayed in the
        // next frame from the evaluations it had (`Tuner::step_within`).
        let (work_ms, work_evals) = s.tune_work;
        if let Some((_, tuner)) = s.tuner.as_mut() {
            let first = tuner.computed;
            let one = if work_evals == 0 {
                f64::INFINITY
            } else {
                work_ms / work_evals as f64
            };
            tuner.step_within(|| dom::now_ms() - start + one <= TUNE_BUDGET_MS);
            show(&root, Some(tuner.progress()));
            let evals = tuner.computed - first;
            s.tune_work = (work_ms + dom::now_ms() - start, work_evals + evals);
        }
        record_tick(&root, dom::now_ms() - start, false);
        return;
    }
    // Pruning: one term (one cost evaluation) per frame.
    if let Some((_, tuner)) = s.tuner.as_mut() {
        if !tuner.prune_step() {
            record_tick(&root, dom::now_ms() - start, false);
            return;
        }
    }
    let Some((mut scenario, mut tuner)) = s.tuner.take() else {
        return;
    };
    show(&root, None);
    match tuner.tuned() {
        Some((pid, j)) => {
            scenario.pid = pid;
            s.tuned = Some((scenario.clone(), j));
            s.tune_load = Some(scenario);
            s.tune_watch = true;
            record_tick(&root, dom::now_ms() - start, false);
        }
        None => status::show_errors(
            &root,
            &[FieldError::new(
                "pid",
                "no stable PID was found to start from",
            )],
        ),
    }
}

/// After a tuning: records the whole work of each frame (`frame_ms`) in `#tune-progress` as the
/// tuner's ticks are, until the update that loads the tuned gains is complete (`updated`).
pub(super) fn watch_frame(st: &Rc<RefCell<State>>, frame_ms: f64, updated: bool) {
    let mut s = st.borrow_mut();
    if !s.tune_watch || s.tuner.is_some() {
        return;
    }
    record_tick(&s.root, frame_ms, false);
    // Each of these frames, in order, for the page check's report.
    if let Some(p) = query(&s.root, &ElementId::TuneProgress.selector()) {
        let before = p.get_attribute("data-follow-up-ms").unwrap_or_default();
        let _ = p.set_attribute("data-follow-up-ms", &format!("{before} {frame_ms:.1}"));
    }
    if updated {
        s.tune_watch = false;
    }
}
