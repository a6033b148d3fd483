//! A cheap key per chart of what it shows, so that the page redraws only the charts whose data
//! changed: a 64-bit fingerprint of exactly the inputs a chart's drawing function reads from the
//! analysis (bit patterns, so −0 ≠ +0 and NaN payloads count: a key may change needlessly, never
//! stay the same when the picture would change, barring a 64-bit collision).
//!
//! The page combines a chart's key with its canvas size and style ([`Fingerprint::size`]).

use crate::core::analysis::{Analysis, SuspensionResult};
use crate::core::Output;
use crate::present::charts::PzView;

/// A running 64-bit fingerprint (multiply–rotate, as FxHash, over 64-bit words).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fingerprint(u64);

impl Default for Fingerprint {
    fn default() -> Self {
        Fingerprint(0x243F_6A88_85A3_08D3)
    }
}

impl Fingerprint {
    pub fn word(&mut self, w: u64) -> &mut Self {
        self.0 = (self.0.rotate_left(5) ^ w).wrapping_mul(0x517C_C1B7_2722_0A95);
        self
    }

    pub fn number(&mut self, v: f64) -> &mut Self {
        self.word(v.to_bits())
    }

    /// A slice, with its length (so that moving a value between two slices changes the key). The
    /// values at even and at odd places go to two running fingerprints, one of them seeded apart,
    /// joined at the end: two chains of multiplies, not one, so the page keys a trace of thousands
    /// of samples in about half the time.
    pub fn numbers(&mut self, vs: &[f64]) -> &mut Self {
        self.word(vs.len() as u64);
        let mut odd = Fingerprint(self.0 ^ 0x9E37_79B9_7F4A_7C15);
        let mut pairs = vs.chunks_exact(2);
        for p in &mut pairs {
            self.word(p[0].to_bits());
            odd.word(p[1].to_bits());
        }
        for v in pairs.remainder() {
            self.word(v.to_bits());
        }
        self.word(odd.0)
    }

    pub fn text(&mut self, s: &str) -> &mut Self {
        self.word(s.len() as u64);
        for c in s.as_bytes().chunks(8) {
            let mut b = [0u8; 8];
            b[..c.len()].copy_from_slice(c);
            self.word(u64::from_le_bytes(b));
        }
        self
    }

    /// The canvas a chart is drawn on: its backing-store size and its style's scale.
    pub fn size(&mut self, width: u32, height: u32, scale: f64) -> &mut Self {
        self.word((u64::from(width) << 32) | u64::from(height))
            .number(scale)
    }

    /// The hardware mode's shaded spans of a suspension (none outside that mode).
    pub fn shaded_spans(&mut self, s: &SuspensionResult) -> &mut Self {
        let spans = s.hardware.as_ref().map_or(&[][..], |h| &h.spans[..]);
        self.word(spans.len() as u64);
        for sp in spans {
            self.word(sp.flag as u64).number(sp.from).number(sp.to);
        }
        self
    }

    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// The fingerprints of the layers of the time chart of output `o` over its frame (which holds the
/// axes, and so the clip and the road's scale; see [`crate::present::charts::draw_time`]): the road
/// with the time axis and every suspension's shaded spans, then each suspension's trace of `o`, as
/// far as the time axis goes.
#[inline(never)]
pub fn time_layers(a: &Analysis, o: Output) -> [u64; 4] {
    let n = a.t.len();
    let mut road = Fingerprint::default();
    road.numbers(&a.t).numbers(&a.road[..a.road.len().min(n)]);
    for s in &a.suspensions {
        road.shaded_spans(s);
    }
    let mut keys = [road.finish(); 4];
    for (k, s) in keys[1..].iter_mut().zip(&a.suspensions) {
        let y = s.trace.get(o);
        *k = Fingerprint::default()
            .word(s.which.index() as u64)
            .numbers(&y[..y.len().min(n)])
            .finish();
    }
    keys
}

/// The key of the time chart of output `o` ([`crate::present::charts::draw_time`] without a cursor)
/// whose layers have the keys `layers` ([`time_layers`]): those, and each suspension's stability.
pub fn time_chart_of(a: &Analysis, o: Output, layers: &[u64; 4]) -> Fingerprint {
    let mut f = Fingerprint::default();
    f.word(o.index() as u64);
    for (s, k) in a.suspensions.iter().zip(&layers[1..]) {
        f.word(s.pole_zero.stability as u64).word(*k);
    }
    f.word(layers[0]);
    f
}

/// The key of the time chart of output `o` ([`time_chart_of`] its [`time_layers`]).
pub fn time_chart(a: &Analysis, o: Output) -> Fingerprint {
    time_chart_of(a, o, &time_layers(a, o))
}

/// The key of the pole-zero map of output `o` in `view`
/// ([`crate::present::charts::draw_pole_zero_with`] without a locus): every suspension's poles, its
/// zeros for `o` and its stability, and the hardware mode's estimator poles.
pub fn pole_chart(a: &Analysis, o: Output, view: PzView) -> Fingerprint {
    let mut f = Fingerprint::default();
    f.word(o.index() as u64);
    match view {
        PzView::SymLog => f.word(0),
        PzView::Linear { re, im } => f
            .word(1)
            .number(re.0)
            .number(re.1)
            .number(im.0)
            .number(im.1),
    };
    for s in &a.suspensions {
        f.word(s.which.index() as u64)
            .word(s.pole_zero.stability as u64)
            .word(s.pole_zero.poles.len() as u64);
        for p in &s.pole_zero.poles {
            f.number(p.re).number(p.im);
        }
        let zeros = s.pole_zero.zeros_of(o);
        f.word(zeros.len() as u64);
        for z in zeros {
            f.number(z.re).number(z.im).word(z.cancels_pole as u64);
        }
    }
    let estimator = a.hardware.as_ref().and_then(|h| h.kalman.as_ref());
    let poles = estimator.map_or(&[][..], |k| &k.poles[..]);
    f.word(poles.len() as u64);
    for p in poles {
        f.number(p[0]).number(p[1]);
    }
    f
}
