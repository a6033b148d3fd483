//! The app: mounting it, the one requestAnimationFrame loop, and the update it runs there — read the
//! controls, compute (staged over frames for a long run), draw, fill the figures and report.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use web_sys::Element;

use super::events::{self, Listener};
use super::state::{request_frame, Drawing, Frame, MountOptions, PendingJob, State};
use super::status::{self, UpdateTimes};
use super::{canvas, dom, figures, share, sync, tune, views, warmup};
use crate::core::analysis::Analysis;
use crate::core::scenario::Scenario;
use crate::error::FieldError;
use crate::present::markup;
use crate::present::resolve::{resolve, Resolution, Resolved};
use crate::present::tuning::tuned_cost;

/// Runs with more samples per signal than this are computed a stage per frame, with a progress line,
/// so that the page never blocks for long (a 60 s run at 0.1 ms has 600 001 samples).
pub const LONG_RUN_SAMPLES: usize = 100_000;

/// Milliseconds of staged work per frame before yielding to the browser.
const FRAME_BUDGET_MS: f64 = 24.0;

/// The same for the update that loads tuned gains: it follows the tuner's frames, which are kept under
/// 16 ms each, so its own frames are too (a stage, a chart, or the figures, per frame).
const FOLLOW_UP_BUDGET_MS: f64 = 4.0;

/// A mounted app. Dropping it removes its event listeners.
pub struct App {
    state: Rc<RefCell<State>>,
    _listeners: Vec<Listener>,
    _frame: Frame,
}

impl Drop for App {
    fn drop(&mut self) {
        // Break the state ↔ timer-callback cycle.
        if let Ok(mut s) = self.state.try_borrow_mut() {
            s.url_writer = None;
        }
        events::remove(&self._listeners);
    }
}

impl App {
    /// Runs a pending update now (what the animation frame does). Returns whether one ran.
    pub fn flush(&self) -> bool {
        let updated = run_update(&self.state);
        views_tick(&self.state, dom::now_ms(), updated);
        updated
    }

    /// The last good scenario.
    pub fn scenario(&self) -> Scenario {
        self.state.borrow().scenario.clone()
    }

    /// The last good analysis.
    pub fn analysis(&self) -> Option<Analysis> {
        self.state.borrow().engine.last().cloned()
    }

    /// Completed updates.
    pub fn updates(&self) -> u32 {
        self.state.borrow().updates
    }

    /// The permalink fragment of the last good scenario (without `#`).
    pub fn permalink(&self) -> String {
        crate::present::permalink::encode(&self.state.borrow().scenario)
    }

    /// Shows messages (for example about a link that could not be read in full).
    pub fn show_messages(&self, errors: &[FieldError]) {
        let root = self.state.borrow().root.clone();
        status::show_errors(&root, errors);
    }
}

/// Mounts the app into `root` (replacing its content) with `initial` as the first scenario.
pub fn mount(root: &Element, initial: Scenario) -> Result<App, JsError> {
    mount_with(root, initial, MountOptions::default())
}

/// [`mount`] with options.
pub fn mount_with(
    root: &Element,
    initial: Scenario,
    options: MountOptions,
) -> Result<App, JsError> {
    root.set_inner_html(&markup::shell());
    root.class_list().add_1("sprung-app").map_err(dom::js_err)?;
    super::modes::set_present(root, super::modes::class_present());
    let state = Rc::new(RefCell::new(State::new(root, initial.clone(), options)));
    share::install_url_writer(&state);
    sync::write_controls(root, &initial);

    // The one animation-frame callback, as in wasm-bindgen's request-animation-frame example, except
    // that the app owns it and the callback holds it weakly, so that dropping the app frees it.
    let frame: Frame = Rc::new(RefCell::new(None));
    {
        let st = state.clone();
        let fr = Rc::downgrade(&frame);
        *frame.borrow_mut() = Some(Closure::new(move |t: f64| {
            let start = dom::now_ms();
            st.borrow_mut().frame_requested = false;
            let updated = run_update(&st) || continue_job(&st) || {
                let mut s = st.borrow_mut();
                continue_draw(&mut s, dom::now_ms() + FRAME_BUDGET_MS)
            };
            views_tick(&st, t, updated);
            if !updated {
                tune::tick(&st);
            }
            tune::watch_frame(&st, dom::now_ms() - start, updated);
            if let Some(fr) = fr.upgrade() {
                request_frame(&st, &fr);
            }
        }));
    }

    let listeners = events::listen(&state, &frame, root, options)?;
    run_update(&state);
    // The first frame after it reads the layout again (the figures and the status, filled now, may
    // have moved the charts) and redraws a chart whose size changed, so that the first slider move
    // does not.
    request_frame(&state, &frame);
    warmup::schedule(root.clone(), initial, 0);
    Ok(App {
        state,
        _listeners: listeners,
        _frame: frame,
    })
}

/// Reads the controls, recomputes and redraws. Returns whether an update ran.
fn run_update(st: &Rc<RefCell<State>>) -> bool {
    let t0 = dom::now_ms();
    let mut guard = st.borrow_mut();
    let s = &mut *guard;
    if !s.dirty {
        return false;
    }
    s.dirty = false;
    // The update that loads tuned gains is staged; if it turns out to change nothing, so is nothing.
    let follow_up = std::mem::take(&mut s.stage_next);
    s.tune_watch &= follow_up;
    let root = s.root.clone();
    sync::read_stale(&s.value_elements, &mut s.reads);
    let (values, bad) = s.reads.pending();
    let errors: Vec<FieldError> = bad
        .into_iter()
        .map(|p| {
            let message = format!("{p} must be a finite number");
            FieldError::new(p, message)
        })
        .collect();
    // Apply what is valid; a field that fails is dropped (it keeps its last good value) and reported,
    // so one bad box never blocks the other controls.
    let mut engine_ms = 0.0;
    let loaded = s.pending_base.take();
    let from_whole_scenario = loaded.is_some();
    let base = loaded.unwrap_or_else(|| s.scenario.clone());
    let (shown, redraw, engine) = (&s.scenario, s.redraw, &mut s.engine);
    let Resolved {
        resolution,
        errors,
        kept,
    } = resolve(
        &base,
        values,
        errors,
        s.last_edited.as_deref(),
        |c| c == shown && !redraw,
        |c| {
            let te = dom::now_ms();
            let job = engine.begin(c);
            engine_ms += dom::now_ms() - te;
            job
        },
    );
    status::show_errors(&root, &errors);
    let job = match resolution {
        Resolution::Unchanged => {
            // Nothing valid changed: keep what is on the screen, and drop a long run still computing a
            // setting the controls no longer show.
            s.reads.settle(&kept);
            s.job = None;
            s.tune_watch = false;
            return false;
        }
        Resolution::Failed => {
            s.tune_watch = false;
            if from_whole_scenario {
                // An imported file or a link that cannot be computed changes nothing: the controls go
                // back to the settings on the screen (the message stays).
                sync::write_controls(&root, &s.scenario);
                s.reads.forget();
            }
            return false;
        }
        Resolution::Ran { value: job, .. } => job,
    };
    // A newer setting replaces a long run still in progress.
    s.job = None;
    if job.samples() > LONG_RUN_SAMPLES || follow_up {
        let compute_ms = dom::now_ms() - t0;
        s.job = Some(PendingJob {
            job,
            compute_ms,
            engine_ms,
            next_frame: follow_up,
            fine: follow_up,
        });
        drop(guard);
        // A follow-up's stages start in the next frame: this one has read the controls and begun.
        return !follow_up && continue_job(st);
    }
    // The scenario shown, and the next update's base, now holds the values kept. (A staged run's
    // become the base only when it completes: they stay pending, and applying them again to the
    // scenario that holds them changes nothing.)
    s.reads.settle(&kept);
    let te = dom::now_ms();
    s.engine.finish(job);
    engine_ms += dom::now_ms() - te;
    complete_update(s, t0, engine_ms, None);
    true
}

/// Advances a staged update by up to one frame's budget, showing its progress; completes it when the
/// last stage is done. Returns whether the update completed in this call.
fn continue_job(st: &Rc<RefCell<State>>) -> bool {
    let mut s = st.borrow_mut();
    let Some(mut pending) = s.job.take() else {
        return false;
    };
    if std::mem::take(&mut pending.next_frame) {
        // Called again in the frame that began the job (see `run_update`): its stages wait.
        s.job = Some(pending);
        return false;
    }
    let start = dom::now_ms();
    let budget = if pending.fine {
        FOLLOW_UP_BUDGET_MS
    } else {
        FRAME_BUDGET_MS
    };
    let mut done = pending.job.progress() >= 1.0;
    let mut stages = 0;
    while !done && dom::now_ms() - start < budget {
        done = s.engine.step(&mut pending.job);
        stages += 1;
    }
    if done
        && pending.job.progress() >= 1.0
        && (dom::now_ms() - start > budget / 3.0 || (pending.fine && stages > 0))
    {
        // Commit and draw in the next frame, so that no frame does both.
        done = false;
    }
    pending.compute_ms += dom::now_ms() - start;
    pending.engine_ms += dom::now_ms() - start;
    let root = s.root.clone();
    if !done {
        status::show_progress(&root, pending.job.samples(), pending.job.progress());
        s.job = Some(pending);
        return false;
    }
    let t = dom::now_ms();
    s.engine.finish(pending.job);
    let finish_ms = dom::now_ms() - t;
    status::clear_progress(&root);
    // The compute time of a staged run is the sum of its slices; the wall time is longer.
    let compute_before = pending.compute_ms + finish_ms;
    complete_update(
        &mut s,
        dom::now_ms() - compute_before,
        pending.engine_ms + finish_ms,
        Some(pending.fine),
    );
    // Complete once the last chart is drawn (possibly in a later frame).
    s.drawing.is_none()
}

/// What follows a successful computation: remember the settings, draw, fill the figures, report.
/// `t0` is when the computation started (for a staged run, now minus the sum of its slices); a staged
/// run gives whether it is fine ([`PendingJob::fine`]), and draws a chart per frame.
fn complete_update(s: &mut State, t0: f64, engine_ms: f64, staged: Option<bool>) {
    let root = s.root.clone();
    let Some(scenario) = s.engine.last().map(|a| a.scenario.clone()) else {
        return;
    };
    s.scenario = scenario;
    if s.redraw {
        // A resize, a new view or mode, or the first draw: the layout may have changed.
        canvas::forget_sizes();
    }
    s.redraw = false;
    let tr = dom::now_ms();
    share::remember(s);
    let t1 = dom::now_ms();
    let remember_ms = t1 - tr;
    let first = s.updates == 0;
    if let Some(a) = s.engine.last() {
        // The charts are drawn at the canvas sizes last read from the layout (reading one after the
        // update changed the DOM would force a layout, milliseconds per update), and before the
        // figures change the DOM. The next frame without an update reads the sizes again and redraws
        // any chart whose size changed. Only the first update fills the figures first: until then
        // they are empty and the charts would be sized to a taller space than they get.
        s.views.check_sizes = true;
        if first {
            figures::render(&root, a, tuned_cost(&s.scenario, s.tuned.as_ref()));
        }
    }
    s.views.invalidate();
    let fine = staged == Some(true);
    s.drawing = Some(Drawing {
        times: UpdateTimes {
            compute_ms: t1 - t0,
            engine_ms,
            remember_ms,
            draw_ms: 0.0,
        },
        first,
        fine,
        skip_frame: fine,
        charts_done: false,
    });
    if fine {
        // Its charts start in the next frame (the frame callback's draw call skips this one).
        return;
    }
    // A staged run draws a chart per frame (the first one now); otherwise everything is drawn now.
    let deadline = if staged.is_some() {
        dom::now_ms()
    } else {
        f64::INFINITY
    };
    continue_draw(s, deadline);
}

/// Draws the visible charts until `deadline`; once all are drawn, fills the figures and the status
/// line and counts the update. Returns whether the update is complete.
fn continue_draw(s: &mut State, deadline: f64) -> bool {
    let Some(mut d) = s.drawing.take() else {
        return false;
    };
    let root = s.root.clone();
    if std::mem::take(&mut d.skip_frame) {
        s.drawing = Some(d);
        return false;
    }
    let deadline = if d.fine { f64::NEG_INFINITY } else { deadline };
    let (pz_output, pz_view) = (s.pz_output, s.pz_view);
    let t = dom::now_ms();
    let mut done = true;
    if let Some(a) = s.engine.last() {
        done = views::draw_visible_until(&root, &mut s.views, a, pz_output, pz_view, deadline);
        if done && d.fine && !std::mem::replace(&mut d.charts_done, true) {
            // The figures in a frame of their own.
            done = false;
        } else if done && !d.first {
            figures::render(&root, a, tuned_cost(&s.scenario, s.tuned.as_ref()));
        }
    }
    d.times.draw_ms += dom::now_ms() - t;
    if !done {
        status::show_drawing(&root);
        s.drawing = Some(d);
        return false;
    }
    s.updates += 1;
    status::show_done(&root, &d.times, s.updates);
    true
}

/// One animation frame of the views (after the update, if one ran in this frame).
fn views_tick(st: &Rc<RefCell<State>>, now_ms: f64, updated: bool) {
    let mut s = st.borrow_mut();
    let s = &mut *s;
    if s.drawing.is_some() {
        // A staged update is drawing its charts a frame at a time: the views wait, or they would draw
        // the rest of them in this frame.
        return;
    }
    if let Some(a) = s.engine.last() {
        views::tick(
            &s.root,
            &mut s.views,
            a,
            s.pz_output,
            s.pz_view,
            now_ms,
            updated,
        );
    }
}
