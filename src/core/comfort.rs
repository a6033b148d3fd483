//! Ride comfort (ISO 2631-1) and road holding figures of one suspension's time response.
//!
//! **Wk weighting** (ISO 2631-1:1997 Annex A, vertical seat acceleration; parameters as in ISO 8041),
//! with p = jω, ωi = 2π·fi:
//!
//! ```text
//! band limiting  Hh(p) = 1 / (1 + √2·ω1/p + (ω1/p)²)                 f1 = 0.4 Hz
//!                Hl(p) = 1 / (1 + √2·p/ω2 + (p/ω2)²)                 f2 = 100 Hz
//! a-v transition Ht(p) = (1 + p/ω3) / (1 + p/(Q4·ω4) + (p/ω4)²)      f3 = f4 = 12.5 Hz, Q4 = 0.63
//! upward step    Hs(p) = (1 + p/(Q5·ω5) + (p/ω5)²) / (1 + p/(Q6·ω6) + (p/ω6)²) · (ω5/ω6)²
//!                                                                   f5 = 2.37 Hz, Q5 = 0.91,
//!                                                                   f6 = 3.35 Hz, Q6 = 0.91
//! Wk(p) = Hh·Hl·Ht·Hs   (gain K = 1)
//! ```
//!
//! [`wk`] evaluates this product as written. [`wk_state_space`] realises the same filter as a cascade
//! of four second-order sections (8 states, D = 0), and [`WkFilter`] discretises it exactly for a
//! body-acceleration signal that is linear between samples (a first-order hold, the same convention
//! as the simulation's road): the input is appended to the state and its constant slope over each step
//! is the held input of one matrix exponential ([`crate::numeric::discretise::discretise`]). The filter starts at rest.
//!
//! **Figures** ([`assess`]), over the samples from the one just before `road.start` to the end (as
//! [`crate::core::metrics`] looks at them):
//! - aw: RMS of the Wk-weighted body acceleration, m/s²; its crest factor (peak |aw(t)| / aw) and the
//!   vibration dose value VDV = (∫ aw(t)⁴ dt)^¼, m/s^1.75 (ISO 2631-1 prefers VDV when the crest factor
//!   is above 9, as for a single bump);
//! - the comfort label of ISO 2631-1 Annex C from aw (see [`ComfortLabel::from_aw`]);
//! - dynamic tyre load coefficient: standard deviation of the tyre force kus·x3 + bus·x3' over the
//!   static wheel load (ms + mus)·g, g = 9.81 m/s², ms the plant's sprung mass. x3' is the central
//!   difference of the sampled tyre deflection (one-sided at the ends), so the figure is exact for
//!   bus = 0 (the paper's tyre) and O(dt²) otherwise;
//! - suspension working space: the largest |travel| over the whole window, m.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::core::metrics::{index_before, max_abs};
use crate::core::scenario::Vehicle;
use crate::core::simulate::{Trace, TINY};
use crate::core::Output;
use crate::error::{Error, Result};
use crate::numeric::discretise::discretise;

/// Standard gravity used for the static wheel load, m/s².
pub const G: f64 = 9.81;

/// Wk parameters (Hz, and quality factors).
pub const F1: f64 = 0.4;
pub const F2: f64 = 100.0;
pub const Q1: f64 = std::f64::consts::FRAC_1_SQRT_2;
pub const F3: f64 = 12.5;
pub const F4: f64 = 12.5;
pub const Q4: f64 = 0.63;
pub const F5: f64 = 2.37;
pub const Q5: f64 = 0.91;
pub const F6: f64 = 3.35;
pub const Q6: f64 = 0.91;

fn w(f: f64) -> f64 {
    2.0 * std::f64::consts::PI * f
}

/// Wk(p) at a complex p, evaluated as the product of the standard's four factors.
pub fn wk(p: Complex<f64>) -> Complex<f64> {
    let one = Complex::new(1.0, 0.0);
    let (w1, w2, w3, w4, w5, w6) = (w(F1), w(F2), w(F3), w(F4), w(F5), w(F6));
    let hh = one / (one + w1 / (Q1 * p) + (w1 / p) * (w1 / p));
    let hl = one / (one + p / (Q1 * w2) + (p / w2) * (p / w2));
    let ht = (one + p / w3) / (one + p / (Q4 * w4) + (p / w4) * (p / w4));
    let hs = (one + p / (Q5 * w5) + (p / w5) * (p / w5))
        / (one + p / (Q6 * w6) + (p / w6) * (p / w6))
        * ((w5 / w6) * (w5 / w6));
    hh * hl * ht * hs
}

/// |Wk(j·2πf)|.
pub fn wk_magnitude(f_hz: f64) -> f64 {
    wk(Complex::new(0.0, w(f_hz))).norm()
}

/// A second-order section (b2 s² + b1 s + b0) / (s² + a1 s + a0).
struct Biquad {
    b: [f64; 3],
    a1: f64,
    a0: f64,
}

/// The four sections of Wk with monic denominators (same factors as [`wk`], multiplied out).
fn sections() -> [Biquad; 4] {
    let (w1, w2, w3, w4, w5, w6) = (w(F1), w(F2), w(F3), w(F4), w(F5), w(F6));
    [
        // Hl = ω2² / (s² + ω2/Q1 s + ω2²)
        Biquad {
            b: [w2 * w2, 0.0, 0.0],
            a1: w2 / Q1,
            a0: w2 * w2,
        },
        // Hh = s² / (s² + ω1/Q1 s + ω1²)
        Biquad {
            b: [0.0, 0.0, 1.0],
            a1: w1 / Q1,
            a0: w1 * w1,
        },
        // Ht = (ω4² + ω4²/ω3 s) / (s² + ω4/Q4 s + ω4²)
        Biquad {
            b: [w4 * w4, w4 * w4 / w3, 0.0],
            a1: w4 / Q4,
            a0: w4 * w4,
        },
        // Hs = (s² + ω5/Q5 s + ω5²) / (s² + ω6/Q6 s + ω6²)
        Biquad {
            b: [w5 * w5, w5 / Q5, 1.0],
            a1: w6 / Q6,
            a0: w6 * w6,
        },
    ]
}

/// Wk as a state-space system (A, B, C, D), the four sections in cascade.
///
/// Each section, with ω = √a0, has states q1' = ω·q2, q2' = −ω·q1 − a1·q2 + ω·u (so q1 = ω²/den·u and
/// q2 = ω·s/den·u, both of order u), output y = (b0 − b2·a0)/ω²·q1 + (b1 − b2·a1)/ω·q2 + b2·u.
pub fn wk_state_space() -> (DMatrix<f64>, DVector<f64>, DVector<f64>, f64) {
    let secs = sections();
    let n = 2 * secs.len();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DVector::zeros(n);
    // The current section's input as r·x + d·u.
    let mut r = DVector::<f64>::zeros(n);
    let mut d = 1.0;
    for (k, sec) in secs.iter().enumerate() {
        let i = 2 * k;
        let om = sec.a0.sqrt();
        a[(i, i + 1)] = om;
        a[(i + 1, i)] = -om;
        a[(i + 1, i + 1)] = -sec.a1;
        for j in 0..n {
            a[(i + 1, j)] += om * r[j];
        }
        b[i + 1] = om * d;
        let c1 = (sec.b[0] - sec.b[2] * sec.a0) / (om * om);
        let c2 = (sec.b[1] - sec.b[2] * sec.a1) / om;
        r *= sec.b[2];
        r[i] += c1;
        r[i + 1] += c2;
        d *= sec.b[2];
    }
    (a, b, r, d)
}

/// The row pattern of the discretised cascade (see [`WkFilter::each`]).
const CASCADE_ENDS: [usize; 8] = [2, 2, 4, 4, 6, 6, 8, 8];
pub(crate) const CASCADE_C_START: usize = 4;

/// Wk discretised exactly at one time step for a piecewise-linear input (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WkFilter {
    /// States including the input state (the last one).
    n: usize,
    phi: Vec<f64>,
    gamma: Vec<f64>,
    /// Output row over [x; u].
    c: Vec<f64>,
    dt: f64,
}

impl WkFilter {
    /// The filter at step `dt` (s).
    pub fn new(dt: f64) -> Result<WkFilter> {
        if !dt.is_finite() || dt <= 0.0 {
            return Err(Error::NotPositive {
                field: "dt".into(),
                value: dt,
            });
        }
        let (a, b, c, d) = wk_state_space();
        let nx = a.nrows();
        let n = nx + 1;
        let mut big = DMatrix::<f64>::zeros(n, n);
        big.view_mut((0, 0), (nx, nx)).copy_from(&a);
        big.view_mut((0, nx), (nx, 1)).copy_from(&b);
        let mut e = DMatrix::<f64>::zeros(n, 1);
        e[(nx, 0)] = 1.0;
        let (phi, gamma) = discretise(&big, &e, dt)?;
        let mut row: Vec<f64> = c.iter().copied().collect();
        row.push(d);
        Ok(WkFilter {
            n,
            phi: (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| phi[(i, j)])
                .collect(),
            gamma: gamma.column(0).iter().copied().collect(),
            c: row,
            dt,
        })
    }

    /// The time step the filter was made for, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Φ (row-major 9×9), Γ and the output row of the filter of [`wk_state_space`], when it has the
    /// cascade's pattern (see [`WkFilter::each`]): what [`crate::core::lanes`] runs in lanes.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub(crate) fn cascade(&self) -> Option<(&[f64], &[f64], &[f64])> {
        let (ends, c_start) = self.pattern();
        self.is_cascade(&ends, c_start)
            .then_some((&self.phi[..], &self.gamma[..], &self.c[..]))
    }

    /// Whether the pattern `ends`, `c_start` (see [`WkFilter::pattern`]) is the cascade's, the one
    /// that [`WkFilter::each`] and [`crate::core::lanes`] fix at compile time.
    fn is_cascade(&self, ends: &[usize], c_start: usize) -> bool {
        self.n == CASCADE_N && ends == CASCADE_ENDS && c_start == CASCADE_C_START
    }

    /// The weighted signal of `u` (one value per sample, linear between), from rest.
    ///
    /// The four sections are in cascade, so Φ is block lower-triangular: each row is summed only up to
    /// its last non-zero state entry, then the input entry, in the same order as a full row (the
    /// skipped terms are exact zeros), and the input state's own row is not computed (it is set to the
    /// next sample).
    pub fn run(&self, u: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(u.len());
        self.each(u, |_, y| out.push(y));
        out
    }

    /// Calls `f(k, y[k])` for every sample of the weighted signal of `u`, in order, without storing
    /// it: [`WkFilter::run`] is this with a push. The filter of [`wk_state_space`] (9 states with the
    /// input, its rows ending after 2, 2, 4, 4, 6, 6, 8, 8 states and its output row starting at
    /// state 4) takes a loop with that pattern fixed at compile time; any other takes the loop that
    /// reads it at run time. Both do the same arithmetic in the same order, so they give the same
    /// bits.
    pub fn each(&self, u: &[f64], f: impl FnMut(usize, f64)) {
        let (ends, c_start) = self.pattern();
        if self.is_cascade(&ends, c_start) {
            self.each_cascade(u, f);
        } else {
            self.each_dynamic(u, &ends, c_start, f);
        }
    }

    /// Per state row, one past its last non-zero entry among the states; and the first non-zero entry
    /// of the output row among the states.
    fn pattern(&self) -> (Vec<usize>, usize) {
        let n = self.n;
        let m = n.saturating_sub(1);
        let ends = (0..m)
            .map(|i| {
                let row = &self.phi[i * n..i * n + m];
                row.iter().rposition(|v| *v != 0.0).map_or(0, |j| j + 1)
            })
            .collect();
        let c_start = self.c[..m].iter().position(|v| *v != 0.0).unwrap_or(m);
        (ends, c_start)
    }

    /// [`WkFilter::each`] for the cascade's own pattern, in fixed-size arrays ([`cascade`]; the
    /// page's wasm takes it in pairs of rows, with the same bits).
    fn each_cascade(&self, u: &[f64], f: impl FnMut(usize, f64)) {
        let mut phi = [[0.0; CASCADE_N]; CASCADE_N - 1];
        for (i, row) in phi.iter_mut().enumerate() {
            row.copy_from_slice(&self.phi[i * CASCADE_N..(i + 1) * CASCADE_N]);
        }
        let mut gamma = [0.0; CASCADE_N - 1];
        gamma.copy_from_slice(&self.gamma[..CASCADE_N - 1]);
        let mut c = [0.0; CASCADE_N];
        c.copy_from_slice(&self.c[..CASCADE_N]);
        #[cfg(target_arch = "wasm32")]
        crate::core::lanes::pairs::cascade(&phi, &gamma, &c, self.dt, u, f);
        #[cfg(not(target_arch = "wasm32"))]
        cascade(&phi, &gamma, &c, self.dt, u, f);
    }

    /// [`WkFilter::each`] for any pattern `ends`, `c_start` (see [`WkFilter::pattern`]).
    fn each_dynamic(
        &self,
        u: &[f64],
        ends: &[usize],
        c_start: usize,
        mut f: impl FnMut(usize, f64),
    ) {
        let n = self.n;
        let m = n - 1; // the input state
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        if let Some(&u0) = u.first() {
            x[m] = u0;
        }
        let inv_dt = 1.0 / self.dt;
        for k in 0..u.len() {
            let y: f64 = self.c[c_start..m]
                .iter()
                .zip(&x[c_start..m])
                .map(|(c, x)| c * x)
                .sum::<f64>()
                + self.c[m] * x[m];
            f(k, y);
            if k + 1 == u.len() {
                break;
            }
            let v = (u[k + 1] - u[k]) * inv_dt;
            for (i, nx) in next[..m].iter_mut().enumerate() {
                let row = &self.phi[i * n..(i + 1) * n];
                let value = row[..ends[i]]
                    .iter()
                    .zip(&x)
                    .map(|(p, x)| p * x)
                    .sum::<f64>()
                    + row[m] * x[m]
                    + self.gamma[i] * v;
                // A decaying state would otherwise reach subnormal numbers, which cost ~100× per
                // operation on common CPUs; values this small change no figure.
                *nx = if value.abs() < TINY { 0.0 } else { value };
            }
            std::mem::swap(&mut x, &mut next);
            x[m] = u[k + 1];
        }
    }
}

/// The states of the cascade's filter, with the input (see [`WkFilter::each`]).
pub(crate) const CASCADE_N: usize = 9;

/// [`WkFilter::each`] for the cascade's pattern: Φ's rows but the input's, Γ's and the output row, in
/// fixed-size arrays, at step `dt`.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) fn cascade(
    phi: &[[f64; CASCADE_N]; CASCADE_N - 1],
    gamma: &[f64; CASCADE_N - 1],
    c: &[f64; CASCADE_N],
    dt: f64,
    u: &[f64],
    mut f: impl FnMut(usize, f64),
) {
    const N: usize = CASCADE_N;
    const M: usize = N - 1;
    /// Row `i` of the next state, summed over its first `E` states, then the input state and the
    /// input's slope; a value this small is flushed to zero (see `each_dynamic`).
    #[inline(always)]
    fn row<const E: usize>(p: &[f64; N], x: &[f64; N], g: f64, v: f64) -> f64 {
        let mut acc = 0.0;
        for j in 0..E {
            acc += p[j] * x[j];
        }
        let value = acc + p[M] * x[M] + g * v;
        if value.abs() < TINY {
            0.0
        } else {
            value
        }
    }
    let mut x = [0.0; N];
    let Some(&u0) = u.first() else {
        return;
    };
    x[M] = u0;
    let inv_dt = 1.0 / dt;
    let last = u.len() - 1;
    for k in 0..u.len() {
        let mut y = 0.0;
        for j in CASCADE_C_START..M {
            y += c[j] * x[j];
        }
        f(k, y + c[M] * x[M]);
        if k == last {
            break;
        }
        let v = (u[k + 1] - u[k]) * inv_dt;
        x = [
            row::<2>(&phi[0], &x, gamma[0], v),
            row::<2>(&phi[1], &x, gamma[1], v),
            row::<4>(&phi[2], &x, gamma[2], v),
            row::<4>(&phi[3], &x, gamma[3], v),
            row::<6>(&phi[4], &x, gamma[4], v),
            row::<6>(&phi[5], &x, gamma[5], v),
            row::<8>(&phi[6], &x, gamma[6], v),
            row::<8>(&phi[7], &x, gamma[7], v),
            u[k + 1],
        ];
    }
}

/// The comfort classes of ISO 2631-1 Annex C (public transport), from the weighted RMS aw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ComfortLabel {
    NotUncomfortable,
    ALittleUncomfortable,
    FairlyUncomfortable,
    Uncomfortable,
    VeryUncomfortable,
    ExtremelyUncomfortable,
}

impl ComfortLabel {
    /// The standard's bands overlap (< 0.315; 0.315–0.63; 0.5–1; 0.8–1.6; 1.25–2.5; > 2 m/s²). Our rule:
    /// the most severe class whose lower limit aw reaches, i.e. boundaries at 0.315, 0.5, 0.8, 1.25
    /// and 2 m/s². A non-finite aw is `ExtremelyUncomfortable`.
    pub fn from_aw(aw: f64) -> ComfortLabel {
        if !aw.is_finite() || aw >= 2.0 {
            ComfortLabel::ExtremelyUncomfortable
        } else if aw >= 1.25 {
            ComfortLabel::VeryUncomfortable
        } else if aw >= 0.8 {
            ComfortLabel::Uncomfortable
        } else if aw >= 0.5 {
            ComfortLabel::FairlyUncomfortable
        } else if aw >= 0.315 {
            ComfortLabel::ALittleUncomfortable
        } else {
            ComfortLabel::NotUncomfortable
        }
    }

    /// The standard's wording.
    pub fn text(self) -> &'static str {
        match self {
            ComfortLabel::NotUncomfortable => "not uncomfortable",
            ComfortLabel::ALittleUncomfortable => "a little uncomfortable",
            ComfortLabel::FairlyUncomfortable => "fairly uncomfortable",
            ComfortLabel::Uncomfortable => "uncomfortable",
            ComfortLabel::VeryUncomfortable => "very uncomfortable",
            ComfortLabel::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

/// Comfort and road-holding figures of one suspension (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comfort {
    /// aw, m/s².
    pub weighted_rms_accel: f64,
    pub label: ComfortLabel,
    /// Peak |aw(t)| / aw (0 when aw = 0).
    pub crest_factor: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv: f64,
    /// std(tyre force) / ((ms + mus)·g).
    pub dynamic_tyre_load: f64,
    /// Largest |travel|, m.
    pub working_space: f64,
}

/// The running sums of [`stats`]: Σy², Σy⁴, the peak |y| and the count.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Moments {
    s2: f64,
    s4: f64,
    peak: f64,
    count: usize,
}

impl Moments {
    #[inline(always)]
    pub(crate) fn add(&mut self, v: f64) {
        let v2 = v * v;
        self.s2 += v2;
        self.s4 += v2 * v2;
        // As `self.peak.max(v.abs())` (a NaN never counts) for a peak that is never NaN or −0.0
        // (it starts at +0.0 and only takes |v|), in one comparison.
        let a = v.abs();
        self.peak = if a > self.peak { a } else { self.peak };
        self.count += 1;
    }

    /// Whether y² or y⁴ overflowed (a response above about 1e77), so that the sums must be rescaled.
    fn overflowed(&self) -> bool {
        (!self.s2.is_finite() || !self.s4.is_finite()) && self.peak.is_finite() && self.peak > 0.0
    }

    /// RMS, peak and (Σ y⁴·dt)^¼ (of at least one sample).
    fn figures(&self, dt: f64) -> (f64, f64, f64) {
        (
            (self.s2 / self.count as f64).sqrt(),
            self.peak,
            libm::pow(self.s4 * dt, 0.25),
        )
    }
}

/// RMS, peak |·| and fourth-power dose (Σ y⁴·dt)^¼ of `y`.
fn stats(y: &[f64], dt: f64) -> (f64, f64, f64) {
    if y.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let mut m = Moments::default();
    for v in y {
        m.add(*v);
    }
    if m.overflowed() {
        // Sum (y / peak)ⁿ instead.
        let peak = m.peak;
        let (mut r2, mut r4) = (0.0, 0.0);
        for v in y {
            let u = v / peak;
            r2 += u * u;
            r4 += u * u * u * u;
        }
        return (
            peak * (r2 / y.len() as f64).sqrt(),
            peak,
            peak * libm::pow(r4 * dt, 0.25),
        );
    }
    m.figures(dt)
}

/// [`stats`] of the signal `u` weighted by `filter`, over the samples from index `from` on, in one pass
/// that stores nothing: the same sums in the same order, so the same bits. Only when y² or y⁴
/// overflows is the weighted signal stored, for [`stats`]'s scaled sums.
fn weighted_stats(filter: &WkFilter, u: &[f64], from: usize) -> (f64, f64, f64) {
    let m = weighted_moments(filter, u, from);
    if m.count == 0 {
        return (0.0, 0.0, 0.0);
    }
    if m.overflowed() {
        let y = filter.run(u);
        return stats(&y[from..], filter.dt());
    }
    m.figures(filter.dt())
}

/// The running sums of the signal `u` weighted by `filter`, over the samples from index `from` on.
pub(crate) fn weighted_moments(filter: &WkFilter, u: &[f64], from: usize) -> Moments {
    let mut m = Moments::default();
    filter.each(u, |k, v| {
        if k >= from {
            m.add(v);
        }
    });
    m
}

/// The dynamic tyre load coefficient: the standard deviation of `force` over `window` (two passes: the
/// mean, then the mean square deviation) over the static wheel load.
/// `sum`, when given, is the first pass's sum of the forces (taken in the simulation's pass).
fn tyre_load(
    window: std::ops::Range<usize>,
    force: impl Fn(usize) -> f64,
    plant: &Vehicle,
    sum: Option<f64>,
) -> f64 {
    let count = window.len();
    if count == 0 {
        return 0.0;
    }
    let sum = sum.unwrap_or_else(|| window.clone().map(&force).sum::<f64>());
    let mean = sum / count as f64;
    let var = window.map(|k| (force(k) - mean).powi(2)).sum::<f64>() / count as f64;
    var.sqrt() / ((plant.sprung_mass + plant.unsprung_mass) * G)
}

/// The RMS of `u` weighted by `filter`, over the samples from index `from` on.
pub fn weighted_rms(filter: &WkFilter, u: &[f64], from: usize) -> f64 {
    weighted_stats(filter, u, from).0
}

/// The figures of a trace on times `t`, for the plant vehicle `plant`, the disturbance starting at
/// `start`; `filter` must be made for the trace's time step.
pub fn assess(t: &[f64], trace: &Trace, plant: &Vehicle, start: f64, filter: &WkFilter) -> Comfort {
    let i0 = index_before(t, start);
    let weighted = weighted_stats(filter, trace.get(Output::BodyAccel), i0);
    figures_of(trace, plant, i0, filter.dt(), weighted)
}

/// Whether `m` are the moments of exactly `samples` samples, all finite (so that their figures are
/// those [`assess`] computes).
fn known(m: &Moments, samples: usize) -> bool {
    m.count > 0 && m.count == samples && m.s2.is_finite() && m.s4.is_finite() && m.peak.is_finite()
}

/// [`assess`], with the moments of the weighted body acceleration from `index_before(t, start)` on
/// when they are known already (from the simulation's pass, [`crate::core::lanes`]). Moments that
/// overflowed, or are not finite, are recomputed, as [`assess`] computes them.
#[inline(always)]
pub(crate) fn assess_with(
    t: &[f64],
    trace: &Trace,
    plant: &Vehicle,
    start: f64,
    filter: &WkFilter,
    moments: Option<Moments>,
) -> Comfort {
    let i0 = index_before(t, start);
    // Moments of exactly the samples from i0 on, all finite.
    let samples = trace.get(Output::BodyAccel).len().saturating_sub(i0);
    match moments.filter(|m| known(m, samples)) {
        Some(m) => figures_of(trace, plant, i0, filter.dt(), m.figures(filter.dt())),
        None => assess(t, trace, plant, start, filter),
    }
}

/// [`assess`] of a run without traces: from the tyre deflection at every sample, the largest
/// |travel| (as `metrics::max_abs` of the travel), the weighted moments from sample `i0` on and
/// the sum of [`spring_force`] over the same samples (from `Iterator::sum`'s first value, in
/// order); `None` when the moments are not finite (only the trace's weighted signal gives the
/// figures then). Only the native pass ([`crate::core::lanes`]) runs without traces.
#[cfg(target_arch = "x86_64")]
pub(crate) fn assess_lean(
    tyre_defl: &[f64],
    working_space: f64,
    plant: &Vehicle,
    i0: usize,
    dt: f64,
    moments: &Moments,
    force_sum: f64,
) -> Option<Comfort> {
    let samples = tyre_defl.len().saturating_sub(i0);
    known(moments, samples).then(|| {
        let weighted = moments.figures(dt);
        tyre_figures(
            tyre_defl,
            working_space,
            plant,
            i0,
            dt,
            weighted,
            Some(force_sum),
        )
    })
}

/// The tyre force of an undamped tyre (or of a trace too short for a rate) at deflection `x3`:
/// `k·x3 + b·0`, where `(k, b)` are the tyre's stiffness and damping.
#[inline(always)]
pub(crate) fn spring_force((k, b): (f64, f64), x3: f64) -> f64 {
    // (+ b·0: the rate's term of the damped case, so that the sums have the same bits.)
    k * x3 + b * 0.0
}

/// The figures of [`assess`] from the weighted body acceleration's (aw, peak, VDV), over the samples
/// from `i0` on.
fn figures_of(
    trace: &Trace,
    plant: &Vehicle,
    i0: usize,
    dt: f64,
    weighted: (f64, f64, f64),
) -> Comfort {
    let working_space = max_abs(trace.get(Output::Travel));
    tyre_figures(
        trace.get(Output::TyreDefl),
        working_space,
        plant,
        i0,
        dt,
        weighted,
        None,
    )
}

/// [`figures_of`] from the tyre deflection `x3` and the working space; `force_sum`, when given, is
/// the sum of [`spring_force`] over the samples from `i0` on.
fn tyre_figures(
    x3: &[f64],
    working_space: f64,
    plant: &Vehicle,
    i0: usize,
    dt: f64,
    (aw, peak, vdv): (f64, f64, f64),
    force_sum: Option<f64>,
) -> Comfort {
    let crest_factor = if aw > 0.0 { peak / aw } else { 0.0 };

    let window = i0.min(x3.len())..x3.len();
    let dynamic_tyre_load = if plant.tyre_damping == 0.0 || x3.len() < 2 {
        // No damping (the paper's tyre): the force is the spring's alone, and its loops are tight.
        let tyre = (plant.tyre_stiffness, plant.tyre_damping);
        tyre_load(window, |i| spring_force(tyre, x3[i]), plant, force_sum)
    } else {
        let force = |i: usize| -> f64 {
            let rate = if i == 0 {
                (x3[1] - x3[0]) / dt
            } else if i + 1 == x3.len() {
                (x3[i] - x3[i - 1]) / dt
            } else {
                (x3[i + 1] - x3[i - 1]) / (2.0 * dt)
            };
            plant.tyre_stiffness * x3[i] + plant.tyre_damping * rate
        };
        tyre_load(window, force, plant, None)
    };
    Comfort {
        weighted_rms_accel: aw,
        label: ComfortLabel::from_aw(aw),
        crest_factor,
        vdv,
        dynamic_tyre_load,
        working_space,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A signal with content across Wk's band (0.1–200 Hz), a step and a stretch of exact zeros.
    fn signal(len: usize, dt: f64) -> Vec<f64> {
        (0..len)
            .map(|k| {
                let t = k as f64 * dt;
                if (0.5..0.6).contains(&t) {
                    return 0.0;
                }
                let tone = |f: f64, a: f64| a * libm::sin(2.0 * std::f64::consts::PI * f * t);
                tone(0.3, 2.0)
                    + tone(4.0, 1.0)
                    + tone(40.0, 0.3)
                    + tone(150.0, 0.1)
                    + if t > 1.0 { 0.7 } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn the_cascade_loop_gives_the_bits_of_the_loop_that_reads_its_pattern() {
        for dt in [1e-4, 1e-3, 2e-3, 1e-2] {
            let f = WkFilter::new(dt).expect("a valid dt");
            let (ends, c_start) = f.pattern();
            // The cascade's pattern is what `each` takes the fixed loop for.
            assert_eq!((&ends[..], c_start), (&CASCADE_ENDS[..], CASCADE_C_START));
            let u = signal(4001, dt);
            let mut fixed = Vec::new();
            f.each_cascade(&u, |_, y| fixed.push(y));
            let mut dynamic = Vec::new();
            f.each_dynamic(&u, &ends, c_start, |_, y| dynamic.push(y));
            assert_eq!(fixed.len(), u.len());
            assert!(fixed.iter().any(|y| *y != 0.0));
            let same = fixed
                .iter()
                .zip(&dynamic)
                .all(|(a, b)| a.to_bits() == b.to_bits() || (*a == 0.0 && *b == 0.0));
            assert!(same, "dt {dt}: the two loops differ");
        }
    }

    #[test]
    fn the_statistics_in_the_filters_pass_equal_those_of_the_stored_signal() {
        let f = WkFilter::new(1e-3).expect("a valid dt");
        let u = signal(3001, 1e-3);
        // Huge inputs make y² and y⁴ overflow, which takes the scaled sums of `stats`.
        let huge: Vec<f64> = u.iter().map(|v| v * 1e90).collect();
        for u in [&u, &huge] {
            let y = f.run(u);
            for from in [0, 1, 700, 3000, 3001, 5000] {
                let want = stats(y.get(from..).unwrap_or(&[]), f.dt());
                let got = weighted_stats(&f, u, from);
                assert_eq!(
                    (got.0.to_bits(), got.1.to_bits(), got.2.to_bits()),
                    (want.0.to_bits(), want.1.to_bits(), want.2.to_bits()),
                    "from {from}: {got:?} vs {want:?}"
                );
            }
        }
        assert!(weighted_stats(&f, &huge, 0).0.is_finite());
        assert_eq!(weighted_stats(&f, &[], 0), (0.0, 0.0, 0.0));
    }
}
