//! Pictures kept between draws: a front-end that can copy pixels (the page's canvas) keeps the frame
//! of a chart (background, caption, axes, ticks, labels, grid), and on a time chart the layers over it
//! (the road, then each suspension's line) that did not change, and puts them back instead of drawing
//! them again. A slider that moves one suspension leaves the ranges of the time charts as they were
//! whenever the other two hold their extremes (an LQR weight moves no range of the paper's case, a PID
//! gain one of three), and the lines drawn before the one that moved as they were.
//!
//! [`frame`](super::frame::frame_kept) asks the store of the draw in progress ([`set_store`]) by the
//! frame's key ([`key`]) and the layers' keys: 64-bit fingerprints of everything their pixels depend
//! on, so that a key may change needlessly but never stay the same when the picture would change,
//! barring a 64-bit collision. Without a store (SVG, the tests) everything is drawn.

use std::cell::Cell;

use super::axis::{Scale, TickAxis};
use super::style::Style;
use crate::present::chart_key::Fingerprint;

/// The pixels of an area: left, top, width, height.
pub type Rect = [i32; 4];

/// Where a front-end keeps the pictures it drew on the surface being drawn. A chart's picture is
/// named by keys: `keys[0]` for its frame, and one for each layer drawn over it in turn (a series),
/// each standing for everything drawn up to it.
pub trait FrameStore {
    /// Whether the next chart's picture may share layers with one kept or last drawn, given its
    /// frame's key: if not, its layers need no keys (they cost a pass over the data).
    fn knows(&self, frame_key: u64) -> bool;
    /// Puts back the picture kept for the deepest of `keys` that this store has, at `rect`; how
    /// many of the keys it stands for (0: none put back).
    fn restore(&self, keys: &[u64], rect: Rect) -> usize;
    /// The picture of `keys[..n]` is at `rect` now, and nothing else there.
    fn drawn(&self, keys: &[u64], n: usize, rect: Rect);
}

/// What [`frame`](super::frame::frame_kept) put back of a chart, and where to say what is drawn next.
pub(super) struct Kept {
    store: Option<&'static dyn FrameStore>,
    keys: Vec<u64>,
    rect: Rect,
    /// How many keys' worth is on the canvas: 0 nothing kept, 1 the frame, 1 + i the frame and
    /// layers 0 to i − 1.
    have: usize,
}

impl Kept {
    /// The keys of a frame (`frame_key`) and of the layers over it, each fingerprint of a layer's
    /// own inputs chained to the keys before it.
    pub(super) fn new(
        store: Option<&'static dyn FrameStore>,
        frame_key: u64,
        layers: &dyn Fn() -> Vec<u64>,
        rect: Rect,
    ) -> Kept {
        let mut keys = vec![frame_key];
        let layers = match store {
            Some(s) if s.knows(frame_key) => layers(),
            _ => Vec::new(),
        };
        for l in &layers {
            let before = keys[keys.len() - 1];
            keys.push(Fingerprint::default().word(before).word(*l).finish());
        }
        let have = store.map_or(0, |s| s.restore(&keys, rect));
        Kept {
            store,
            keys,
            rect,
            have,
        }
    }

    /// Whether the frame is on the canvas already.
    pub(super) fn has_frame(&self) -> bool {
        self.have >= 1
    }

    /// Whether layer `i` is on the canvas already.
    pub(super) fn has_layer(&self, i: usize) -> bool {
        self.have > i + 1
    }

    /// The frame (`None`) or layer `i` has just been drawn.
    pub(super) fn drawn(&self, layer: Option<usize>) {
        let n = layer.map_or(1, |i| i + 2);
        if let Some(s) = self.store.filter(|_| n > self.have && n <= self.keys.len()) {
            s.drawn(&self.keys, n, self.rect);
        }
    }
}

thread_local! {
    static STORE: Cell<Option<&'static dyn FrameStore>> = const { Cell::new(None) };
}

/// Sets the store that the frames drawn from now on ask (`None`: no store).
pub fn set_store(store: Option<&'static dyn FrameStore>) {
    STORE.set(store);
}

/// The store of the draw in progress, if any.
pub(super) fn store() -> Option<&'static dyn FrameStore> {
    STORE.get()
}

/// The key of a frame: its area, caption, axes (scale, range, ticks and labels, description) and
/// style.
#[inline(never)]
pub(super) fn key(rect: Rect, title: &str, axes: [Option<&TickAxis>; 3], style: &Style) -> u64 {
    let mut f = Fingerprint::default();
    for v in rect {
        f.word(v as u64);
    }
    f.text(title)
        .number(style.scale)
        .number(style.font_px)
        .word(u64::from(style.dark));
    for a in axes {
        let Some(a) = a else {
            f.word(0);
            continue;
        };
        let (tag, s0) = match a.scale {
            Scale::Linear => (1, 0.0),
            Scale::Log10 => (2, 0.0),
            Scale::SymLog { s0 } => (3, s0),
        };
        f.word(tag)
            .number(s0)
            .number(a.lo)
            .number(a.hi)
            .text(&a.desc);
        // The labels follow from the ticks' positions and the scale.
        f.word(a.ticks.len() as u64);
        for (u, _) in &a.ticks {
            f.number(*u);
        }
    }
    f.finish()
}
