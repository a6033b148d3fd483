//! LQR design for the quarter car: u = Fa = −K x minimising ∫ xᵀQx + R·Fa² dt (eq. 9–13), with
//! Q = diag(q) and the gain always designed on the nominal vehicle.
//!
//! Output weighting (Bryson's rule, `lqr.weighting = "output"`): J = ∫ yᵀ W y + Fa²/F_max² dt with
//! y = [a, x1, x3] = C x + D Fa (a = zs'' = x2' depends on the force) and W = diag(1/a_max², 1/t_max²,
//! 1/d_max²). Then Q = CᵀWC, N = CᵀWD, R = DᵀWD + 1/F_max², and the CARE has a cross term
//! ([`crate::numeric::riccati::care_cross`]).

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use crate::core::plant::Plant;
use crate::core::scenario::{LqrConfig, Vehicle, Weighting};
use crate::error::{Error, Result};
use crate::numeric::eigen::eigenvalues;
use crate::numeric::memo;
use crate::numeric::riccati::{care, care_cross};

/// An LQR design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LqrDesign {
    /// K = R⁻¹BᵀP, over [x1, x2, x3, x4].
    pub k: [f64; 4],
    /// The Riccati solution P (row-major 4×4).
    pub p: [[f64; 4]; 4],
    /// Eigenvalues of A − BK on the design vehicle, as [re, im].
    pub closed_loop_poles: Vec<[f64; 2]>,
    /// Eigenvalues of A, as [re, im].
    pub open_loop_poles: Vec<[f64; 2]>,
    /// Relative residual of the Riccati equation.
    pub relative_residual: f64,
}

pub(crate) fn pairs(v: &[Complex<f64>]) -> Vec<[f64; 2]> {
    v.iter().map(|z| [z.re, z.im]).collect()
}

/// Eq. (4) has open-loop modes on the imaginary axis in exactly two cases: with no suspension spring
/// (ks = 0) the travel x1 is a free integrator (a pole at 0, eigenvector x1 alone), and with no damping
/// (bs = bus = 0) both modes are undamped oscillations (each moving every state). A mode on the axis that
/// Q does not weight makes a stabilising Riccati solution impossible: the cost does not see it, so the
/// optimal gain leaves it where it is. (Every other mode is asymptotically stable, and every mode can
/// be moved by the actuator force, so no other weights leave the design without a solution.) The
/// reason, naming the weight to give, or `None`.
fn unweighted_free_mode(vehicle: &Vehicle, q: &[f64]) -> Option<String> {
    if vehicle.suspension_stiffness == 0.0 && q[0] == 0.0 {
        return Some(
            "with no suspension spring (vehicle.suspension_stiffness = 0) the suspension travel is \
             a free integrator, a pole at 0 that only lqr.q.0 weights; give lqr.q.0 a weight above 0"
                .into(),
        );
    }
    if vehicle.suspension_damping == 0.0
        && vehicle.tyre_damping == 0.0
        && q.iter().all(|&w| w == 0.0)
    {
        return Some(
            "with no damping (vehicle.suspension_damping = vehicle.tyre_damping = 0) both modes \
             are undamped oscillations that Q = 0 does not weight; give a weight in lqr.q above 0"
                .into(),
        );
    }
    None
}

/// The plant's poles as pairs, remembered for the last few plants ([`memo::last`]): a map of designs
/// or a locus over Q and R solves many designs on one plant.
fn open_loop_poles(a: &DMatrix<f64>) -> Result<Vec<[f64; 2]>> {
    thread_local! {
        static LAST: memo::Slot<Result<Vec<[f64; 2]>>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    memo::last(&LAST, &[a], || Ok(pairs(&eigenvalues(a)?)))
}

/// Designs the LQR gain for `vehicle` with weights `cfg`.
pub fn design(vehicle: &Vehicle, cfg: &LqrConfig) -> Result<LqrDesign> {
    if cfg.q.len() != 4 {
        return Err(Error::Parse {
            field: "lqr.q".into(),
            message: format!("needs exactly 4 weights, got {}", cfg.q.len()),
        });
    }
    for (i, &q) in cfg.q.iter().enumerate() {
        if !q.is_finite() {
            return Err(Error::NotFinite {
                field: format!("lqr.q.{i}"),
                value: q,
            });
        }
        if q < 0.0 {
            return Err(Error::QNotPsd { index: i, value: q });
        }
    }
    if !cfg.r.is_finite() {
        return Err(Error::NotFinite {
            field: "lqr.r".into(),
            value: cfg.r,
        });
    }
    if cfg.r <= 0.0 {
        return Err(Error::NotPositive {
            field: "lqr.r".into(),
            value: cfg.r,
        });
    }
    // Output weighting weights the travel, the tyre deflection and the body acceleration, which see
    // every mode; only the paper's state weights can leave one unweighted.
    if cfg.weighting == Weighting::State {
        if let Some(reason) = unweighted_free_mode(vehicle, &cfg.q) {
            return Err(Error::NoStabilisingSolution { reason });
        }
    }
    let plant = Plant::new(vehicle);
    let a = DMatrix::from_iterator(4, 4, plant.a.iter().cloned());
    let b = DMatrix::from_column_slice(4, 1, plant.b_force.as_slice());
    let sol = match cfg.weighting {
        Weighting::State => {
            let q = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&cfg.q));
            let r = DMatrix::from_element(1, 1, cfg.r);
            care(&a, &b, &q, &r)?
        }
        Weighting::Output => {
            let (q, r, n) = output_weights(&plant, cfg)?;
            care_cross(&a, &b, &q, &r, &n)?
        }
    };
    let k: [f64; 4] = std::array::from_fn(|i| sol.k[(0, i)]);
    let p: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| sol.p[(i, j)]));
    Ok(LqrDesign {
        k,
        p,
        closed_loop_poles: pairs(&sol.closed_loop_eigenvalues),
        open_loop_poles: open_loop_poles(&a)?,
        relative_residual: sol.relative_residual,
    })
}

/// Q, R and N of output weighting (see the module docs).
pub fn output_weights(
    plant: &Plant,
    cfg: &LqrConfig,
) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let l = &cfg.limits;
    for (key, value) in l.entries() {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::NotPositive {
                field: key.into(),
                value,
            });
        }
        // Its weight 1/limit² must be a positive number too (not ∞ below ~1e-154, not 0 above ~1e154).
        let w = 1.0 / (value * value);
        if !(w.is_finite() && w > 0.0) {
            return Err(Error::OutOfRange {
                field: key.into(),
                value,
                range: "between 1e-150 and 1e150 (its weight 1/limit² must be a finite, non-zero number)"
                    .into(),
            });
        }
    }
    // y = [a, x1, x3] = C x + D Fa.
    let mut c = DMatrix::<f64>::zeros(3, 4);
    for j in 0..4 {
        c[(0, j)] = plant.a[(1, j)];
    }
    c[(1, 0)] = 1.0;
    c[(2, 2)] = 1.0;
    let d = DMatrix::from_column_slice(3, 1, &[plant.b_force[1], 0.0, 0.0]);
    let w = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[
        1.0 / (l.body_accel * l.body_accel),
        1.0 / (l.travel * l.travel),
        1.0 / (l.tyre_defl * l.tyre_defl),
    ]));
    let q = c.transpose() * &w * &c;
    let n = c.transpose() * &w * &d;
    let r = d.transpose() * &w * &d + DMatrix::from_element(1, 1, 1.0 / (l.force * l.force));
    Ok(((&q + q.transpose()) * 0.5, r, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_that_leave_a_mode_on_the_axis_are_named() {
        // No spring and no travel weight: the free travel has no stabilising gain; the message says
        // which weight to give, on one line.
        let free = Vehicle {
            suspension_stiffness: 0.0,
            ..Vehicle::default()
        };
        let cfg = LqrConfig {
            q: vec![0.0, 1e8, 1.0, 1.0],
            ..LqrConfig::default()
        };
        let e = design(&free, &cfg).unwrap_err();
        assert!(matches!(e, Error::NoStabilisingSolution { .. }), "{e:?}");
        let msg = e.to_string();
        assert!(msg.contains("lqr.q.0") && !msg.contains('\n'), "{msg}");
        // Weighted, it has a gain that moves the pole at 0 into the left half-plane.
        let cfg = LqrConfig {
            q: vec![1e4, 1e8, 1.0, 1.0],
            ..LqrConfig::default()
        };
        let d = design(&free, &cfg).unwrap();
        assert!(d.closed_loop_poles.iter().all(|p| p[0] < 0.0), "{d:?}");
        assert!(d.open_loop_poles.iter().any(|p| p[0] == 0.0 && p[1] == 0.0));
        // No damping and no weights at all.
        let undamped = Vehicle {
            suspension_damping: 0.0,
            tyre_damping: 0.0,
            ..Vehicle::default()
        };
        let cfg = LqrConfig {
            q: vec![0.0; 4],
            ..LqrConfig::default()
        };
        let msg = design(&undamped, &cfg).unwrap_err().to_string();
        assert!(msg.contains("lqr.q") && msg.contains("undamped"), "{msg}");
        // Zero weights on the damped car of the paper: no control at all, exactly.
        let d = design(&Vehicle::default(), &cfg).unwrap();
        assert_eq!(d.k, [0.0; 4]);
        assert_eq!(d.closed_loop_poles, d.open_loop_poles);
    }
}
