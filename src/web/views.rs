//! The view switcher and the extra views: frequency response, robustness sweep, animation (with the
//! time-chart cursors on overlay canvases); the trade-off map and the pole loci have their own modules
//! ([`super::tradeoff`], [`super::locus`]). The logic lives in [`crate::present::view_model`]; this
//! module draws.
//!
//! Every canvas remembers the analysis generation it was last drawn for, and only canvases of the view
//! on screen are drawn: a hidden view costs nothing until it is shown, then it is drawn at once. While
//! the animation plays, only the schematic and the cursor overlays are redrawn. The time charts and the
//! pole-zero map also remember the key of what they show ([`crate::present::chart_key`], with the
//! canvas size): an update that leaves a chart's data alone leaves its canvas alone.

use plotters::prelude::*;
use web_sys::Element;

use super::backend::PageBackend;
use super::canvas::{
    backing_size, canvas, context_2d, device_pixel_ratio, fit_canvas, forget_sizes, needs_refit,
};
use super::dom::{self, as_input, query};
use super::frames;
use super::locus::{self, LocusView};
use super::tradeoff::{self, TradeoffView};
use crate::core::analysis::Analysis;
use crate::core::freq::FreqResponse;
use crate::core::scenario::Scenario;
use crate::core::sweep::SweepGrid;
use crate::core::{Output, Suspension};
use crate::present::chart_ids::{drawn_in, CanvasId};
use crate::present::chart_key::{self, Fingerprint};
use crate::present::charts::{self, ChartLayout, PzView, Style};
use crate::present::element_ids::ElementId;
use crate::present::pole_locus;
use crate::present::view_model::{
    self as logic, IncrementalSweep, InvariantPoint, View, DEFAULT_SPEED, FREQ_CHOICES,
    SWEEP_POINTS_PER_FRAME,
};

/// The state of the views.
#[derive(Debug)]
pub struct Views {
    pub view: View,
    /// The output of the frequency chart; `None` = all three as small multiples.
    pub freq_output: Option<Output>,
    /// Bumped by every successful update (and by anything that needs a full redraw).
    pub generation: u64,
    /// The generation each chart canvas was last drawn for (indexed by `CanvasId as usize`).
    drawn: [u64; CanvasId::CHARTS.len()],
    /// The key of what each chart canvas shows (0: unknown, draw it), indexed as `drawn`.
    keys: [u64; CanvasId::CHARTS.len()],
    freq: Option<(Scenario, FreqResponse, InvariantPoint)>,
    sweep: Option<IncrementalSweep>,
    sweep_error: Option<String>,
    pub playing: bool,
    pub time: f64,
    pub speed: f64,
    last_ms: Option<f64>,
    /// The schematic and the cursors need drawing.
    pub anim_dirty: bool,
    time_layouts: [Option<ChartLayout>; CanvasId::TIME.len()],
    /// At the next frame without an update, redraw the canvases whose size no longer matches the
    /// layout (the first draw happens before the page has settled).
    pub check_sizes: bool,
    /// The trade-off map.
    pub tradeoff: TradeoffView,
    /// The pole locus over the pole-zero map, and its readout.
    pub locus: LocusView,
}

impl Default for Views {
    fn default() -> Self {
        Views {
            view: View::Time,
            freq_output: Some(Output::BodyAccel),
            generation: 1,
            drawn: [0; CanvasId::CHARTS.len()],
            keys: [0; CanvasId::CHARTS.len()],
            freq: None,
            sweep: None,
            sweep_error: None,
            playing: false,
            time: 0.0,
            speed: DEFAULT_SPEED,
            last_ms: None,
            anim_dirty: true,
            time_layouts: [None, None, None],
            check_sizes: false,
            tradeoff: TradeoffView::default(),
            locus: LocusView::default(),
        }
    }
}

impl Views {
    /// Marks everything for redrawing (a new analysis, a resize).
    pub fn invalidate(&mut self) {
        self.generation += 1;
        self.anim_dirty = true;
    }

    /// Whether the views need another animation frame (playing, or a sweep in progress on screen).
    pub fn wants_frame(&self) -> bool {
        self.check_sizes
            || (self.view == View::Anim && (self.playing || self.anim_dirty))
            || (self.view == View::Robust
                && self.sweep.as_ref().is_none_or(|s| !s.is_complete())
                && self.sweep_error.is_none())
            || (self.view == View::Tradeoff && self.tradeoff.computing())
            || (self.view == View::Time && (self.locus.pending || self.locus.stale()))
            || self.view_stale()
    }

    /// Marks a chart for redrawing at the next frame.
    pub fn mark_stale(&mut self, c: CanvasId) {
        self.drawn[c as usize] = 0;
    }

    /// Whether canvas `id` already shows `data` at its current size and style; if not, records `data`
    /// as what it is about to show. `None` (data without a key) is never shown already.
    fn shows(&mut self, root: &Element, id: CanvasId, data: Option<Fingerprint>) -> bool {
        let i = id as usize;
        let (Some(mut data), Some(c)) = (data, canvas(root, id)) else {
            self.keys[i] = 0;
            return false;
        };
        let dpr = device_pixel_ratio();
        let (w, h) = backing_size(&c, id, dpr);
        let key = data.size(w, h, style(dpr).scale).finish();
        if self.keys[i] == key && c.width() == w && c.height() == h {
            return true;
        }
        self.keys[i] = key;
        false
    }

    fn view_stale(&self) -> bool {
        drawn_in(self.view)
            .iter()
            .any(|s| self.drawn[*s as usize] != self.generation)
    }
}

/// Shows view `v`: the tab, the grid's view attribute; stops the playback when leaving the animation.
pub fn show(root: &Element, views: &mut Views, v: View) {
    if views.view == v {
        return;
    }
    if views.view == View::Anim {
        set_playing(root, views, false);
    }
    views.view = v;
    views.anim_dirty = true;
    if let Some(c) = query(root, ".charts") {
        let _ = c.set_attribute("data-view", v.key());
    }
    for t in dom::query_all(root, ".view-tabs [data-view]") {
        let on = t.get_attribute("data-view").as_deref() == Some(v.key());
        let _ = t.set_attribute("aria-selected", if on { "true" } else { "false" });
        let _ = t.set_attribute("tabindex", if on { "0" } else { "-1" });
    }
    // Canvases that were hidden have no size yet: draw them now that they are laid out.
    forget_sizes();
    for s in drawn_in(v) {
        views.drawn[*s as usize] = 0;
    }
}

pub fn set_playing(root: &Element, views: &mut Views, on: bool) {
    views.playing = on;
    views.last_ms = None;
    if let Some(b) = query(root, &ElementId::Play.selector()) {
        let _ = b.set_attribute("aria-pressed", if on { "true" } else { "false" });
        b.set_text_content(Some(if on { "❚❚ Pause" } else { "▶ Play" }));
    }
}

/// Handles the views' own inputs (not config keys). Returns whether the event was ours.
pub fn on_input(views: &mut Views, target: &Element) -> bool {
    if tradeoff::on_input(&mut views.tradeoff, target) {
        views.mark_stale(CanvasId::Tradeoff);
        return true;
    }
    match ElementId::from_id(&target.id()) {
        Some(ElementId::FreqOutput) => {
            if let Some(sel) = dom::as_select(target) {
                views.freq_output = Output::from_key(&sel.value());
            }
            views.drawn[CanvasId::Freq as usize] = 0;
            true
        }
        Some(ElementId::Speed) => {
            if let Some(sel) = dom::as_select(target) {
                views.speed = crate::numeric::decimal::parse(&sel.value()).unwrap_or(DEFAULT_SPEED);
            }
            views.last_ms = None;
            true
        }
        Some(ElementId::Scrubber) => {
            if let Some(i) = as_input(target) {
                let v = i.value_as_number();
                if v.is_finite() {
                    views.time = v;
                    views.last_ms = None;
                }
            }
            views.anim_dirty = true;
            true
        }
        _ => false,
    }
}

/// Handles clicks on the tabs and the play button. Returns whether the click was ours.
pub fn on_click(root: &Element, views: &mut Views, target: &Element) -> bool {
    if let Some(tab) = target.closest(".view-tabs [data-view]").ok().flatten() {
        if let Some(v) = tab
            .get_attribute("data-view")
            .and_then(|k| View::from_key(&k))
        {
            show(root, views, v);
        }
        return true;
    }
    if target
        .closest(&ElementId::Play.selector())
        .ok()
        .flatten()
        .is_some()
    {
        if super::modes::reduced_motion() {
            // Reduced motion: Play steps the time by a tenth of the window instead of running.
            views.time += 0.5;
            views.anim_dirty = true;
            return true;
        }
        let on = !views.playing;
        set_playing(root, views, on);
        views.anim_dirty = true;
        return true;
    }
    false
}

fn style(dpr: f64) -> Style {
    Style {
        // Projector mode draws labels and lines larger on the same canvas.
        scale: dpr * super::modes::chart_scale(),
        ..Style::default()
    }
}

/// Draws `f` on canvas `id` at its CSS size × devicePixelRatio.
pub(super) fn draw_on<F>(root: &Element, id: CanvasId, f: F) -> Option<ChartLayout>
where
    F: FnOnce(
        &DrawingArea<PageBackend, plotters::coord::Shift>,
        &Style,
    ) -> Result<ChartLayout, charts::ChartError>,
{
    let (area, st) = begin_draw(root, id)?;
    let r = f(&area, &st);
    end_draw(&area, id, r)
}

/// The drawing area and style of canvas `id`, with the page's store of frames set for it.
#[inline(never)]
fn begin_draw(
    root: &Element,
    id: CanvasId,
) -> Option<(DrawingArea<PageBackend, plotters::coord::Shift>, Style)> {
    let c = canvas(root, id)?;
    let dpr = fit_canvas(&c, id);
    let backend = PageBackend::new(c.clone())?;
    let store = frames::begin(id, c, backend.context().clone());
    let area = backend.into_drawing_area();
    charts::frames::set_store(Some(store));
    Some((area, style(dpr)))
}

#[inline(never)]
fn end_draw(
    area: &DrawingArea<PageBackend, plotters::coord::Shift>,
    id: CanvasId,
    r: Result<ChartLayout, charts::ChartError>,
) -> Option<ChartLayout> {
    charts::frames::set_store(None);
    frames::end();
    let _ = area.present();
    match r {
        Ok(l) => Some(l),
        Err(e) => {
            web_sys::console::error_1(&format!("{}: {e}", id.id()).into());
            None
        }
    }
}

/// Draws every canvas of the view on screen that is not up to date with the analysis.
pub fn draw_visible(
    root: &Element,
    views: &mut Views,
    a: &Analysis,
    pz_output: Output,
    pz_view: PzView,
) {
    draw_visible_until(root, views, a, pz_output, pz_view, f64::INFINITY);
}

/// [`draw_visible`], but stops once `deadline` (a `performance.now()` time) has passed and at least one
/// chart has been drawn; returns whether every visible chart is now drawn. Long runs draw a chart per
/// frame this way.
pub fn draw_visible_until(
    root: &Element,
    views: &mut Views,
    a: &Analysis,
    pz_output: Output,
    pz_view: PzView,
    deadline: f64,
) -> bool {
    let g = views.generation;
    let mut drew = false;
    for slot in drawn_in(views.view) {
        if views.drawn[*slot as usize] == g {
            continue;
        }
        if drew && dom::now_ms() > deadline {
            return false;
        }
        drew = true;
        views.drawn[*slot as usize] = g;
        match slot {
            CanvasId::Travel | CanvasId::Accel | CanvasId::Disp => {
                let i = *slot as usize;
                let o = slot.output().unwrap_or(Output::Travel);
                let layers = chart_key::time_layers(a, o);
                if views.shows(root, *slot, Some(chart_key::time_chart_of(a, o, &layers))) {
                    continue;
                }
                // The page's one legend (in the header) stands for all time charts.
                views.time_layouts[i] = draw_on(root, *slot, |area, st| {
                    let st = Style {
                        legend: false,
                        ..*st
                    };
                    charts::draw_time_keyed(area, a, o, &st, None, Some(&layers))
                });
                views.anim_dirty = true;
            }
            CanvasId::Poles => {
                // A locus over the map is drawn every time (it grows over frames).
                let key = views
                    .locus
                    .active()
                    .is_none()
                    .then(|| chart_key::pole_chart(a, pz_output, pz_view));
                if !views.shows(root, *slot, key) {
                    locus::draw_poles(root, &mut views.locus, a, pz_output, pz_view);
                }
            }
            CanvasId::Freq => draw_freq(root, views, a),
            CanvasId::Robust => {
                if views.sweep.as_ref().is_none_or(|s| !s.is_for(&a.scenario)) {
                    views.sweep_error = None;
                    views.sweep = match IncrementalSweep::new(a, &SweepGrid::default()) {
                        Ok(s) => Some(s),
                        Err(e) => {
                            views.sweep_error = Some(e.to_string());
                            None
                        }
                    };
                }
                draw_robust(root, views, a);
            }
            CanvasId::Car => views.anim_dirty = true,
            CanvasId::Tradeoff => tradeoff::draw(root, &mut views.tradeoff, a),
            // Drawn with the animation, never listed by `drawn_in`.
            CanvasId::CursorTravel | CanvasId::CursorAccel | CanvasId::CursorDisp => {}
        }
    }
    true
}

fn draw_freq(root: &Element, views: &mut Views, a: &Analysis) {
    if views.freq.as_ref().is_none_or(|(s, _, _)| *s != a.scenario) {
        match logic::freq_response(a) {
            Ok(r) => views.freq = Some((a.scenario.clone(), r, logic::invariant_point(a))),
            Err(e) => {
                views.freq = None;
                web_sys::console::error_1(&format!("{}: {e}", CanvasId::Freq.id()).into());
                return;
            }
        }
    }
    let Some((_, r, ip)) = &views.freq else {
        return;
    };
    let choice = views.freq_output;
    draw_on(root, CanvasId::Freq, |area, st| match choice {
        Some(o) => charts::draw_lines(area, &logic::freq_chart(r, o, Some(ip)), st),
        None => {
            let small = Style {
                font_px: 11.0,
                ..*st
            };
            let parts = area.split_evenly((1, FREQ_CHOICES.len()));
            let mut first = ChartLayout::default();
            for (i, (p, o)) in parts.iter().zip(FREQ_CHOICES).enumerate() {
                let l = charts::draw_lines(p, &logic::freq_chart(r, o, Some(ip)), &small)?;
                if i == 0 {
                    first = l;
                }
            }
            Ok(first)
        }
    });
    if let Some(c) = canvas(root, CanvasId::Freq) {
        let fmt = |m: Option<crate::core::freq::Mode>| {
            m.map_or(String::new(), |m| format!("{}", m.natural_hz))
        };
        let gains: Vec<String> = ip.gains.iter().map(|g| format!("{g}")).collect();
        for (k, v) in [
            ("data-invariant-hz", format!("{}", ip.f_hz)),
            ("data-invariant-gains", gains.join(",")),
            ("data-predicted-gain", format!("{}", ip.predicted)),
            ("data-body-hz", fmt(r.modes.body)),
            ("data-wheel-hop-hz", fmt(r.modes.wheel_hop)),
            (
                "data-output",
                choice.map_or("all".to_string(), |o| o.key().to_string()),
            ),
        ] {
            let _ = c.set_attribute(k, &v);
        }
    }
}

fn draw_robust(root: &Element, views: &Views, a: &Analysis) {
    let progress = match (&views.sweep, &views.sweep_error) {
        (_, Some(e)) => format!("sweep failed: {e}"),
        (Some(sw), None) => match &sw.error {
            Some(e) => format!("sweep stopped at point {}: {e}", sw.done() + 1),
            None if sw.is_complete() => format!("{} points", sw.total()),
            None => format!("computing {}/{}…", sw.done(), sw.total()),
        },
        (None, None) => String::new(),
    };
    dom::set_text(root, &ElementId::RobustProgress.selector(), &progress);
    let Some(sw) = &views.sweep else {
        return;
    };
    let (poles, peaks) = logic::robust_charts(&sw.sweep, sw.total(), a.scenario.sprung_mass_error);
    draw_on(root, CanvasId::Robust, |area, st| {
        let (_, h) = area.dim_in_pixel();
        let (top, bottom) = area.split_vertically(h / 2);
        let l = charts::draw_lines(&top, &poles, st)?;
        charts::draw_lines(&bottom, &peaks, st)?;
        Ok(l)
    });
    if let Some(c) = canvas(root, CanvasId::Robust) {
        let _ = c.set_attribute("data-done", &sw.done().to_string());
        let _ = c.set_attribute("data-total", &sw.total().to_string());
        for s in Suspension::ALL {
            let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let _ = c.set_attribute(
                &format!("data-max-re-{}", s.key()),
                &format!("{}", max(&sw.sweep.max_real_part[s.index()])),
            );
            let _ = c.set_attribute(
                &format!("data-peak-max-{}", s.key()),
                &format!("{}", max(&sw.sweep.peak_body_disp[s.index()])),
            );
        }
    }
}

/// One frame of the views: draws what became visible or stale, advances the sweep (only in frames
/// without a slider update, so it never adds to an update's cost) and the playback. Returns whether
/// another frame is wanted.
pub fn tick(
    root: &Element,
    views: &mut Views,
    a: &Analysis,
    pz_output: Output,
    pz_view: PzView,
    now_ms: f64,
    updated: bool,
) -> bool {
    if !updated {
        // A frame without an update reads the layout again: it may have changed without one (an error
        // line shown above the charts), and the animation, the locus, the sweep and the map draw in
        // such frames.
        forget_sizes();
    }
    if views.check_sizes && !updated {
        views.check_sizes = false;
        let dpr = device_pixel_ratio();
        for slot in drawn_in(views.view) {
            if canvas(root, *slot).is_some_and(|c| needs_refit(&c, *slot, dpr)) {
                views.drawn[*slot as usize] = 0;
            }
        }
    }
    if views.view == View::Time {
        // The locus: a slice per frame (a short one in a frame that already updated), and a redraw
        // when it grew, appeared or went away.
        let budget = if updated {
            pole_locus::SLICE_MS / 2.0
        } else {
            pole_locus::SLICE_MS
        };
        if views.locus.step(a, budget) || views.locus.stale() {
            views.mark_stale(CanvasId::Poles);
        }
    }
    if views.view == View::Tradeoff && !updated && tradeoff::step(&mut views.tradeoff) {
        views.mark_stale(CanvasId::Tradeoff);
    }
    draw_visible(root, views, a, pz_output, pz_view);
    if views.view == View::Robust && !updated {
        let stepped = views
            .sweep
            .as_mut()
            .is_some_and(|s| !s.is_complete() && s.step(SWEEP_POINTS_PER_FRAME) > 0);
        let errored = views.sweep.as_ref().is_some_and(|s| s.error.is_some());
        if stepped || errored {
            draw_robust(root, views, a);
        }
    }
    if views.view == View::Anim {
        let duration = a.t.last().copied().unwrap_or(0.0);
        if views.playing {
            if let Some(last) = views.last_ms {
                views.time =
                    logic::advance(views.time, (now_ms - last) / 1000.0, views.speed, duration);
            }
            views.last_ms = Some(now_ms);
            views.anim_dirty = true;
        }
        if views.anim_dirty {
            views.anim_dirty = false;
            draw_animation(root, views, a, duration);
        }
    }
    views.wants_frame()
}

fn draw_animation(root: &Element, views: &mut Views, a: &Analysis, duration: f64) {
    views.time = views.time.clamp(0.0, duration.max(0.0));
    let k = logic::sample_index(&a.t, views.time);
    let time = a.t.get(k).copied().unwrap_or(0.0);
    if let Some(s) = query(root, &ElementId::Scrubber.selector()).and_then(|e| as_input(&e)) {
        let max = format!("{duration}");
        if s.max() != max {
            s.set_max(&max);
        }
        let step = format!("{}", a.scenario.dt);
        if s.step() != step {
            s.set_step(&step);
        }
        s.set_value_as_number(views.time);
    }
    dom::set_text(
        root,
        &ElementId::AnimTime.selector(),
        &format!("t = {time:.3} s"),
    );
    let frames = logic::car_frames(a, k);
    let ex = logic::exaggeration(a);
    draw_on(root, CanvasId::Car, |area, st| {
        let big = Style {
            font_px: 15.0,
            ..*st
        };
        charts::draw_quarter_car(area, &frames, &big, ex)
    });
    if let Some(c) = canvas(root, CanvasId::Car) {
        let _ = c.set_attribute("data-sample", &k.to_string());
        let _ = c.set_attribute("data-time", &format!("{time}"));
        let _ = c.set_attribute("data-exaggeration", &format!("{ex}"));
        let _ = c.set_attribute(
            "title",
            &format!("vertical motion drawn {ex:.1}× its size; arrows: actuator force Fa"),
        );
    }
    draw_cursors(root, views, a, k);
}

/// The cursor line (and a dot on each suspension's curve) on each time chart's overlay canvas.
fn draw_cursors(root: &Element, views: &Views, a: &Analysis, k: usize) {
    let t = a.t.get(k).copied().unwrap_or(0.0);
    for (i, id) in CanvasId::TIME.into_iter().enumerate() {
        let (Some(chart), Some(overlay), Some(o)) = (
            canvas(root, id),
            id.cursor().and_then(|c| canvas(root, c)),
            id.output(),
        ) else {
            continue;
        };
        if overlay.width() != chart.width() {
            overlay.set_width(chart.width());
        }
        if overlay.height() != chart.height() {
            overlay.set_height(chart.height());
        }
        let Some(ctx) = context_2d(&overlay) else {
            continue;
        };
        ctx.clear_rect(0.0, 0.0, overlay.width() as f64, overlay.height() as f64);
        let Some(l) = &views.time_layouts[i] else {
            continue;
        };
        let (left, top, right, bottom) = l.plot;
        let x = l.x.to_pixel(t);
        if !(x.is_finite() && right > left && x >= left as f64 && x <= right as f64) {
            continue;
        }
        let dpr = device_pixel_ratio();
        ctx.set_stroke_style_str("rgba(20,20,20,0.85)");
        ctx.set_line_width(2.0 * dpr);
        ctx.begin_path();
        ctx.move_to(x, top as f64);
        ctx.line_to(x, bottom as f64);
        ctx.stroke();
        for s in &a.suspensions {
            let Some(v) = s.trace.get(o).get(k).copied() else {
                continue;
            };
            let y = l.y.to_pixel(v);
            if y.is_finite() && y >= top as f64 && y <= bottom as f64 {
                ctx.set_fill_style_str(charts::COLOUR_HEX[s.which.index()]);
                ctx.begin_path();
                let _ = ctx.arc(x, y, 4.5 * dpr, 0.0, std::f64::consts::TAU);
                ctx.fill();
            }
        }
    }
}
