//! The page's [`FrameStore`]: per chart, one copy of its picture (its frame, and on a time chart the
//! layers over it that did not change) in a canvas of its own, put back by `drawImage`.
//!
//! A chart's keys are compared with those of its last draw: the picture up to the last key that they
//! share is what is copied (so a picture is copied the second time running that a chart draws it,
//! and a slider that changes the axes on every move, the vehicle's mass, costs no copies). The copy is
//! of opaque pixels at the same size, so putting it back gives the pixels drawn.
//!
//! Each chart keeps one copy for the page's life (about as much memory again as the canvases that
//! were drawn). A copy's pixels are not checked again: a 2D context lost under memory pressure (not
//! seen with the page's unaccelerated canvases) would put back an empty picture until the keys
//! change.

use std::cell::{Cell, RefCell};

use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::present::chart_ids::CanvasId;
use crate::present::charts::frames::{FrameStore, Rect};

/// The charts a canvas holds side by side, at most (one frame each is kept).
const PER_CANVAS: usize = 4;

/// One chart on a canvas.
#[derive(Default)]
struct Slot {
    /// The keys of its last draw.
    last: Vec<u64>,
    /// How many of them this draw shares (the picture to copy).
    shared: usize,
    /// The key of the picture in `copy` and of its frame, and a canvas of its own holding it.
    kept: Option<u64>,
    kept_frame: Option<u64>,
    copy: Option<(HtmlCanvasElement, CanvasRenderingContext2d)>,
}

/// The store of the page: the canvas being drawn, and every canvas's slots.
#[derive(Default)]
pub(super) struct PageFrames {
    /// The canvas being drawn: its index (`CanvasId as usize`), element and context.
    target: RefCell<Option<(usize, HtmlCanvasElement, CanvasRenderingContext2d)>>,
    /// The slot of the next chart drawn on the target.
    next: Cell<usize>,
    slots: RefCell<Vec<Slot>>,
    /// Pictures put back since the page loaded (`#status[data-frames-kept]`, for the page check).
    kept_count: Cell<u32>,
}

thread_local! {
    static PAGE: &'static PageFrames = Box::leak(Box::default());
}

fn context_of(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// The store for a draw on canvas `id`, whose 2D context is `cx` (until [`end`]).
pub(super) fn begin(
    id: CanvasId,
    canvas: HtmlCanvasElement,
    cx: CanvasRenderingContext2d,
) -> &'static dyn FrameStore {
    let page = PAGE.with(|p| *p);
    page.target.replace(Some((id as usize, canvas, cx)));
    page.next.set(0);
    page
}

/// The frames put back since the page loaded.
pub(super) fn kept() -> u32 {
    PAGE.with(|p| p.kept_count.get())
}

/// The end of a draw: the store lets go of its canvas.
pub(super) fn end() {
    PAGE.with(|p| p.target.take());
}

/// Copies `from`'s pixels at `src` (left, top, width, height) to `to` at (`x`, `y`).
fn copy(
    to: &CanvasRenderingContext2d,
    from: &HtmlCanvasElement,
    [sx, sy, w, h]: Rect,
    (x, y): (i32, i32),
) -> bool {
    let f = f64::from;
    to.draw_image_with_html_canvas_element_and_sw_and_sh_and_dx_and_dy_and_dw_and_dh(
        from,
        f(sx),
        f(sy),
        f(w),
        f(h),
        f(x),
        f(y),
        f(w),
        f(h),
    )
    .is_ok()
}

impl PageFrames {
    /// Runs `f` on the target's slot `i` and the target, if there is one.
    fn with<R>(
        &self,
        i: usize,
        f: impl FnOnce(&mut Slot, &HtmlCanvasElement, &CanvasRenderingContext2d) -> R,
    ) -> Option<R> {
        let target = self.target.borrow();
        let (id, canvas, cx) = target.as_ref()?;
        if i >= PER_CANVAS {
            return None;
        }
        let mut slots = self.slots.borrow_mut();
        if slots.is_empty() {
            slots.resize_with(CanvasId::ALL.len() * PER_CANVAS, Slot::default);
        }
        let slot = slots.get_mut(id * PER_CANVAS + i)?;
        Some(f(slot, canvas, cx))
    }
}

impl FrameStore for PageFrames {
    fn knows(&self, frame_key: u64) -> bool {
        self.with(self.next.get(), |s, _, _| {
            s.last.first() == Some(&frame_key) || s.kept_frame == Some(frame_key)
        }) == Some(true)
    }

    fn restore(&self, keys: &[u64], rect: Rect) -> usize {
        let i = self.next.get();
        self.next.set(i + 1);
        let put = self
            .with(i, |s, _, cx| {
                s.shared = keys.iter().zip(&s.last).take_while(|(a, b)| a == b).count();
                s.last.clear();
                s.last.extend_from_slice(keys);
                let depth = s.kept.and_then(|k| keys.iter().rposition(|&x| x == k))?;
                let (c, _) = s.copy.as_ref()?;
                copy(cx, c, [0, 0, rect[2], rect[3]], (rect[0], rect[1])).then_some(depth + 1)
            })
            .flatten()
            .unwrap_or(0);
        self.kept_count
            .set(self.kept_count.get() + u32::from(put > 0));
        put
    }

    fn drawn(&self, keys: &[u64], n: usize, rect: Rect) {
        self.with(self.next.get().wrapping_sub(1), |s, canvas, _| {
            let (Some(&key), Some(&frame)) = (keys.get(n.wrapping_sub(1)), keys.first()) else {
                return;
            };
            if n != s.shared || s.kept == Some(key) {
                return;
            }
            s.kept = None;
            if s.copy.is_none() {
                s.copy = web_sys::window()
                    .and_then(|w| w.document())
                    .and_then(|d| d.create_element("canvas").ok())
                    .and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
                    .and_then(|c| context_of(&c).map(|x| (c, x)));
            }
            if let Some((c, cx)) = &s.copy {
                let (w, h) = (rect[2].max(1) as u32, rect[3].max(1) as u32);
                if c.width() != w || c.height() != h {
                    c.set_width(w);
                    c.set_height(h);
                }
                if copy(cx, canvas, rect, (0, 0)) {
                    s.kept = Some(key);
                    s.kept_frame = Some(frame);
                }
            }
        });
    }
}
