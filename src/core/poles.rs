//! Poles and zeros of each closed-loop suspension (the paper's Figs. 4–6).
//!
//! Poles are the eigenvalues of the closed-loop matrix, each with its damping ratio and natural
//! frequency. Zeros are the invariant zeros of the map from road displacement zr to travel, body
//! acceleration and body displacement, computed on the realisation itself (see [`crate::numeric::zeros::siso_zeros`]).
//!
//! Cancellations: we report the zeros of the realisation as they are, including those that cancel a
//! pole (a non-minimal state gives a zero on top of its pole). Each zero that lies within
//! [`CANCEL_TOL`] (relative) of a pole is marked `cancels_pole`, and the map draws it as such; the
//! poles list is never pruned, because an unobservable unstable mode is still unstable.

use nalgebra::{Complex, DVector};
use serde::Serialize;

use crate::core::closed_loop::ClosedLoop;
use crate::core::Output;
use crate::error::Result;
use crate::numeric::eigen::{damping, eigenvalues};
use crate::numeric::zeros::siso_zeros;

/// Relative distance below which a zero is said to cancel a pole.
pub const CANCEL_TOL: f64 = 1e-6;

/// A pole with its modal data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    pub re: f64,
    pub im: f64,
    /// ζ = −Re/|p| (1 for a real stable pole, negative when unstable).
    pub damping_ratio: f64,
    /// ωn = |p|, rad/s.
    pub natural_frequency: f64,
}

impl Pole {
    /// The pole at the eigenvalue `p`, with its damping ratio and natural frequency.
    pub fn at(p: Complex<f64>) -> Pole {
        let (damping_ratio, natural_frequency) = damping(p);
        Pole {
            re: p.re,
            im: p.im,
            damping_ratio,
            natural_frequency,
        }
    }
}

/// A zero, and whether it sits on a pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Zero {
    pub re: f64,
    pub im: f64,
    pub cancels_pole: bool,
}

/// The stability of a closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// All poles have Re < 0.
    Stable,
    /// No pole has Re > 0, but some lie on the imaginary axis (within rounding), e.g. a free integrator.
    Marginal,
    /// A pole has Re > 0.
    Unstable,
}

/// Poles and zeros of one suspension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleZero {
    pub poles: Vec<Pole>,
    /// Zeros from zr to each of the paper's three outputs, in [`Output::PAPER`] order; `None` when the
    /// transfer function is identically zero. Empty where the zeros were not asked for
    /// ([`poles_only`]).
    pub zeros: Vec<(Output, Option<Vec<Zero>>)>,
    pub stability: Stability,
    /// The pole with the smallest damping ratio.
    pub least_damped: Option<Pole>,
}

impl PoleZero {
    /// Zeros for one output (empty if the transfer function is zero).
    pub fn zeros_of(&self, o: Output) -> &[Zero] {
        self.zeros
            .iter()
            .find(|(k, _)| *k == o)
            .and_then(|(_, z)| z.as_deref())
            .unwrap_or(&[])
    }
}

/// The poles of a closed loop, its stability and least damped pole, without the zeros (`zeros` is
/// empty): what a run of [`crate::core::analysis::Analysis::figures`] needs, which prints no zeros.
pub fn poles_only(cl: &ClosedLoop) -> Result<PoleZero> {
    let ev = eigenvalues(&cl.a)?;
    Ok(with_poles(&ev, scale_of(&ev), Vec::new()))
}

/// The pole/zero data of a closed loop.
pub fn analyse(cl: &ClosedLoop) -> Result<PoleZero> {
    let ev = eigenvalues(&cl.a)?;
    let scale = scale_of(&ev);
    // zr → y with x~ = z − b_rate·zr:  x~' = A x~ + (A b_rate + b_disp) zr,  y = C x~ + (C b_rate + d) zr.
    let b = &cl.a * &cl.b_rate + &cl.b_disp;
    let mut zeros = Vec::new();
    for o in Output::PAPER {
        let c: DVector<f64> = cl.c.row(o.index()).transpose();
        let cb = c.dot(&cl.b_rate);
        let d = cb + cl.d_disp[o.index()];
        let d_scale = c.abs().dot(&cl.b_rate.abs()) + cl.d_disp[o.index()].abs();
        let z = siso_zeros(&cl.a, &b, &c, d, d_scale)?.map(|zs| {
            zs.into_iter()
                .map(|z: Complex<f64>| Zero {
                    re: z.re,
                    im: z.im,
                    // Relative to the size of the pair, with a floor at rounding level of the
                    // loop's largest pole (so a pole and a zero both at the origin count).
                    cancels_pole: ev.iter().any(|p| {
                        (p - z).norm() <= CANCEL_TOL * p.norm().max(z.norm()).max(1e-3 * scale)
                    }),
                })
                .collect()
        });
        zeros.push((o, z));
    }
    Ok(with_poles(&ev, scale, zeros))
}

/// The size of a loop's poles, at least 1: what rounding is relative to.
fn scale_of(ev: &[Complex<f64>]) -> f64 {
    ev.iter().map(|p| p.norm()).fold(1.0, f64::max)
}

/// The poles `ev` (of size `scale`, [`scale_of`]) with their stability and least damped pole, and
/// `zeros`.
fn with_poles(
    ev: &[Complex<f64>],
    scale: f64,
    zeros: Vec<(Output, Option<Vec<Zero>>)>,
) -> PoleZero {
    let poles: Vec<Pole> = ev.iter().map(|p| Pole::at(*p)).collect();
    // A pole within rounding of the axis counts as on it.
    let axis_tol = 1e-9 * scale;
    let stability = if poles.iter().any(|p| p.re > axis_tol) {
        Stability::Unstable
    } else if poles.iter().any(|p| p.re >= -axis_tol) {
        Stability::Marginal
    } else {
        Stability::Stable
    };
    let least_damped = poles
        .iter()
        .filter(|p| p.natural_frequency > axis_tol)
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .copied();
    PoleZero {
        poles,
        zeros,
        stability,
        least_damped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::closed_loop;
    use crate::core::lqr;
    use crate::core::scenario::Preset;
    use crate::core::Suspension;

    /// `poles_only` is `analyse` without the zeros: the same poles, stability and least damped
    /// pole, bit for bit, on every preset's loops and on gains that put poles far out.
    #[test]
    fn the_poles_alone_are_those_of_the_whole_analysis() {
        let mut scenarios: Vec<_> = Preset::ALL.iter().map(|p| p.scenario()).collect();
        let mut stiff = crate::core::scenario::Scenario::default();
        stiff.pid.body.kp = 1e9;
        stiff.pid.body.kd = 1e6;
        scenarios.push(stiff);
        let mut loops = 0;
        for s in &scenarios {
            let k = lqr::design(&s.vehicle, &s.lqr).expect("an LQR design").k;
            for which in Suspension::ALL {
                let cl = closed_loop::build(s, which, &k);
                let (Ok(whole), Ok(alone)) = (analyse(&cl), poles_only(&cl)) else {
                    panic!("{which:?}: the poles of a preset's loop");
                };
                assert!(alone.zeros.is_empty());
                let bits = |p: &PoleZero| -> Vec<[u64; 4]> {
                    p.poles
                        .iter()
                        .chain(&p.least_damped)
                        .map(|q| {
                            [q.re, q.im, q.damping_ratio, q.natural_frequency].map(f64::to_bits)
                        })
                        .collect()
                };
                assert_eq!(bits(&alone), bits(&whole), "{which:?}");
                assert_eq!(alone.stability, whole.stability);
                assert_eq!(alone.least_damped.is_some(), whole.least_damped.is_some());
                loops += 1;
            }
        }
        assert!(loops >= 3 * Preset::ALL.len());
    }
}
