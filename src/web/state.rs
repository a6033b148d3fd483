//! The state of a mounted app, shared by the update loop ([`super::app`]), the listeners
//! ([`super::events`]) and the share code ([`super::share`]), and the two things they all do to it:
//! ask for the animation frame ([`request_frame`]) and stage a whole scenario for the next update
//! ([`load_scenario`]).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::Element;

use super::status::UpdateTimes;
use super::{sync, views};
use crate::core::analysis::{Engine, Job};
use crate::core::scenario::Scenario;
use crate::core::Output;
use crate::present::charts::PzView;
use crate::present::controls;
use crate::present::controls::reads::Reads;

/// How the app ties itself to the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MountOptions {
    /// Keep the URL fragment in step with the settings (permalink, back/forward).
    pub sync_url: bool,
    /// Keep the last good settings in localStorage.
    pub storage: bool,
}

/// The one requestAnimationFrame callback. The app owns it; the callback holds only a weak reference
/// to it, so that it does not keep itself alive.
pub(super) type Frame = Rc<RefCell<Option<Closure<dyn FnMut(f64)>>>>;

/// A staged update: the job and what the update has measured so far.
pub(super) struct PendingJob {
    pub job: Job,
    pub compute_ms: f64,
    pub engine_ms: f64,
    /// Start in the next frame (the one that began it has done its share).
    pub next_frame: bool,
    /// One thing per frame: stages (a smaller budget of them per frame), then the commit alone, then each
    /// chart, then the figures (the update that loads tuned gains); otherwise as much as the budget
    /// allows.
    pub fine: bool,
}

/// An update whose charts are being drawn: its timings so far.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drawing {
    pub times: UpdateTimes,
    /// The app's first update (it fills the figures before drawing).
    pub first: bool,
    /// One chart per frame, and the figures in a frame of their own (see [`PendingJob::fine`]).
    pub fine: bool,
    /// Draw nothing in this frame (its job was committed in it).
    pub skip_frame: bool,
    /// Every chart is drawn (a fine update then fills the figures in the next frame).
    pub charts_done: bool,
}

pub(super) struct State {
    pub root: Element,
    pub options: MountOptions,
    /// The fragment last written to the URL, so our own writes are not read back as navigation.
    pub fragment: String,
    /// Push a history entry at the next successful update (a committed change, not a drag).
    pub push_history: bool,
    /// The last scenario that computed successfully.
    pub scenario: Scenario,
    pub engine: Engine,
    pub dirty: bool,
    pub frame_requested: bool,
    pub updates: u32,
    pub pz_output: Output,
    pub pz_view: PzView,
    /// The control edited last, where a message goes when the error names no field.
    pub last_edited: Option<String>,
    /// Redraw even if the scenario did not change (first draw, resize, a new chart view).
    pub redraw: bool,
    /// A whole scenario to start from at the next update (a preset, an import, a link), so that keys
    /// without a control (road.class while the road is a bump, say) come from it too.
    pub pending_base: Option<Scenario>,
    /// A long update in progress, spread over frames (see [`super::app::LONG_RUN_SAMPLES`]).
    pub job: Option<PendingJob>,
    /// An update whose charts are still being drawn, a chart per frame (long runs only).
    pub drawing: Option<Drawing>,
    /// The pending debounced URL/storage write (a setTimeout handle) and its callback.
    pub url_timer: Option<i32>,
    pub url_writer: Option<Rc<Closure<dyn FnMut()>>>,
    /// The element that holds each control's config value, looked up once at mount.
    pub value_elements: Vec<(&'static controls::Spec, sync::Control)>,
    /// What the page knows of those controls between updates (read, touched, applied).
    pub reads: Reads,
    /// The view switcher and the frequency, robustness and animation views.
    pub views: views::Views,
    /// A PID tuning in progress, a slice per frame ([`super::tune`]), with the scenario it tunes.
    pub tuner: Option<(Scenario, crate::core::tune::Tuner)>,
    /// The last finished tuning: its scenario with the tuned gains and the tuned J.
    pub tuned: Option<(Scenario, f64)>,
    /// The tuning's work so far: milliseconds and cost evaluations ([`super::tune::tick`] starts a
    /// slice only if its worst case fits in the frame's budget at their mean).
    pub tune_work: (f64, usize),
    /// Tuned gains to load into the controls in the next frame ([`super::tune::tick`]).
    pub tune_load: Option<Scenario>,
    /// Spread the next update over frames whatever its length (the one that loads tuned gains, which
    /// follows the tuner's frames, so that no frame of the whole run is long).
    pub stage_next: bool,
    /// Record each frame's work in `#tune-progress` until the update that loads the tuned gains is
    /// complete ([`super::tune::watch_frame`]).
    pub tune_watch: bool,
}

impl State {
    /// The state of an app just mounted into `root` (whose markup is in place), before its first
    /// update.
    pub fn new(root: &Element, initial: Scenario, options: MountOptions) -> State {
        let value_elements = sync::value_elements(root);
        let reads = Reads::new(value_elements.iter().map(|(spec, _)| spec.path));
        State {
            root: root.clone(),
            options,
            fragment: String::new(),
            push_history: false,
            scenario: initial,
            engine: Engine::default(),
            dirty: true,
            frame_requested: false,
            updates: 0,
            pz_output: Output::Travel,
            pz_view: PzView::SymLog,
            last_edited: None,
            redraw: true,
            pending_base: None,
            job: None,
            drawing: None,
            url_timer: None,
            url_writer: None,
            value_elements,
            reads,
            views: views::Views::default(),
            tuner: None,
            tuned: None,
            tune_work: (0.0, 0),
            tune_load: None,
            stage_next: false,
            tune_watch: false,
        }
    }
}

/// Asks for the animation frame, unless one is pending or there is nothing to do.
pub(super) fn request_frame(st: &Rc<RefCell<State>>, frame: &Frame) {
    let mut s = st.borrow_mut();
    if !(s.dirty
        || s.job.is_some()
        || s.drawing.is_some()
        || s.tuner.is_some()
        || s.tune_load.is_some()
        || s.views.wants_frame())
        || s.frame_requested
    {
        return;
    }
    if let (Some(win), Some(cb)) = (web_sys::window(), frame.borrow().as_ref()) {
        if win
            .request_animation_frame(cb.as_ref().unchecked_ref())
            .is_ok()
        {
            s.frame_requested = true;
        }
    }
}

/// Shows a whole scenario in the controls and makes it the base of the next update.
pub(super) fn load_scenario(st: &Rc<RefCell<State>>, scenario: Scenario, push_history: bool) {
    let root = st.borrow().root.clone();
    sync::write_controls(&root, &scenario);
    let mut s = st.borrow_mut();
    s.reads.forget();
    s.pending_base = Some(scenario);
    s.last_edited = None;
    s.dirty = true;
    s.redraw = true;
    s.push_history |= push_history;
}
