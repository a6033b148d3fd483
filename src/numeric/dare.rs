//! The discrete algebraic Riccati equation, with a cross term:
//!
//! ```text
//! ΦᵀPΦ − P − (ΦᵀPΓ + N)(R + ΓᵀPΓ)⁻¹(ΓᵀPΦ + Nᵀ) + Q = 0,   K = (R + ΓᵀPΓ)⁻¹(ΓᵀPΦ + Nᵀ)
//! ```
//!
//! the optimal gain of u_k = −K x_k for x_(k+1) = Φ x_k + Γ u_k and the cost Σ xᵀQx + 2xᵀNu + uᵀRu.
//!
//! Method: the cross term is removed (Φ̃ = Φ − ΓR⁻¹Nᵀ, Q̃ = Q − NR⁻¹Nᵀ); the structure-preserving
//! doubling algorithm (SDA: A_(k+1) = A_k(I + G_kH_k)⁻¹A_k, G_(k+1) = G_k + A_k(I + G_kH_k)⁻¹G_kA_kᵀ,
//! H_(k+1) = H_k + A_kᵀ(I + H_kG_k)⁻¹H_kA_k from A_0 = Φ̃, G_0 = ΓR⁻¹Γᵀ, H_0 = Q̃, with H_k → P)
//! gives a first P, quadratically convergent, with no eigenvector computation; Newton–Hewer steps in
//! correction form (ΔP from the Stein equation A_clᵀ ΔP A_cl − ΔP + Res(P) = 0 in the closed loop,
//! Kronecker form) then refine it while the residual falls.
//!
//! The same checks as the CARE of [`crate::numeric::riccati`]: finite data; R symmetric positive
//! definite (it names `lqr.r`); Q̃ positive semi-definite; (Φ, Γ) stabilisable (PBH on every eigenvalue
//! with |λ| ≥ 1, on a scale-free problem); convergence of the doubling; and acceptance only of a P
//! whose closed loop Φ − ΓK has spectral radius below 1 and whose relative residual
//! ‖Res(P)‖₁ / (‖ΦᵀPΦ‖₁ + ‖P‖₁ + ‖(ΦᵀPΓ + N)K‖₁ + ‖Q‖₁) is at most [`ACCEPT_RESIDUAL`].

use nalgebra::DMatrix;

use crate::error::{Error, Result};
use crate::numeric::all_finite;
use crate::numeric::eigen::eigenvalues;
use crate::numeric::riccati::{norm1, pbh_smallest};

/// Largest relative residual of an accepted solution.
pub const ACCEPT_RESIDUAL: f64 = 1e-9;

/// Doubling steps before giving up (each squares the closed loop's decay).
const MAX_DOUBLING: usize = 80;

/// Newton–Hewer refinement steps at most.
const MAX_NEWTON: usize = 6;

/// The solution of a DARE.
#[derive(Debug, Clone, PartialEq)]
pub struct DareSolution {
    /// The stabilising solution P (symmetric, positive semi-definite).
    pub p: DMatrix<f64>,
    /// The optimal gain K.
    pub k: DMatrix<f64>,
    /// The relative residual of the module docs.
    pub relative_residual: f64,
    /// Doubling steps used.
    pub doubling_steps: usize,
    /// The spectral radius of Φ − ΓK.
    pub spectral_radius: f64,
}

fn numerical(reason: &str) -> Error {
    Error::Numerical {
        what: "discrete Riccati equation".into(),
        reason: reason.into(),
    }
}

fn sym(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// Checks that (Φ, Γ) is stabilisable in discrete time: every eigenvalue with |λ| ≥ 1 − 1e-12 can be
/// moved by the input (PBH with Γ scaled to ‖Φ‖₁).
pub fn check_stabilisable_discrete(phi: &DMatrix<f64>, gamma: &DMatrix<f64>) -> Result<()> {
    let (pn, gn) = (norm1(phi), norm1(gamma));
    let mut g = gamma.clone();
    if pn > 0.0 && gn > 0.0 && (pn / gn).is_finite() {
        g *= pn / gn;
    }
    let scale = pn.max(f64::MIN_POSITIVE);
    for lambda in eigenvalues(phi)? {
        if lambda.norm() < 1.0 - 1e-12 {
            continue;
        }
        if pbh_smallest(phi, &g, lambda) <= 1e-10 * scale {
            return Err(Error::NotStabilisable {
                re: lambda.re,
                im: lambda.im,
            });
        }
    }
    Ok(())
}

/// The residual of the DARE (with the cross term) at P, its relative size and the gain K(P).
fn residual(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, f64, DMatrix<f64>)> {
    let pg = p * gamma;
    let s = r + gamma.transpose() * &pg;
    let s = sym(&s);
    let lhs = gamma.transpose() * p * phi + n.transpose();
    let k = s
        .clone()
        .cholesky()
        .ok_or_else(|| numerical("R + ΓᵀPΓ is not positive definite"))?
        .solve(&lhs);
    let ptp = phi.transpose() * p * phi;
    let cross = lhs.transpose() * &k;
    let res = sym(&(&ptp - p - &cross + q));
    let size = norm1(&ptp) + norm1(p) + norm1(&cross) + norm1(q);
    Ok((res.clone(), norm1(&res) / size.max(f64::MIN_POSITIVE), k))
}

/// Solves Aᵀ X A − X + W = 0 by the Kronecker form (a handful of states).
fn stein(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    // vec(AᵀXA) = (Aᵀ ⊗ Aᵀ) vec(X), column-major.
    let at = a.transpose();
    let mut big = at.kronecker(&at);
    for i in 0..n * n {
        big[(i, i)] -= 1.0;
    }
    let rhs = nalgebra::DVector::from_iterator(n * n, w.iter().map(|v| -v));
    let x = big.full_piv_lu().solve(&rhs).ok_or_else(|| {
        numerical("the Stein equation is singular (closed-loop eigenvalues λiλj = 1)")
    })?;
    Ok(sym(&DMatrix::from_column_slice(n, n, x.as_slice())))
}

fn spectral_radius(m: &DMatrix<f64>) -> Result<f64> {
    Ok(eigenvalues(m)?.iter().map(|z| z.norm()).fold(0.0, f64::max))
}

/// Solves the DARE without a cross term (N = 0).
pub fn dare(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DareSolution> {
    let n = DMatrix::zeros(phi.nrows(), gamma.ncols());
    dare_cross(phi, gamma, q, r, &n)
}

/// Solves the DARE with the cross term N (see the module docs).
pub fn dare_cross(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<DareSolution> {
    let dim = phi.nrows();
    for m in [phi, gamma, q, r, n] {
        if !all_finite(m) {
            return Err(numerical("non-finite entries in Φ, Γ, Q, R or N"));
        }
    }
    let r_chol = sym(r).cholesky().ok_or_else(|| Error::NotPositive {
        field: "lqr.r".into(),
        value: r[(0, 0)],
    })?;
    let r_inv_nt = r_chol.solve(&n.transpose());
    let phi_t = phi - gamma * &r_inv_nt;
    let q_t = sym(&(q - n * &r_inv_nt));
    // Q̃ positive semi-definite, to the rounding of its largest entry.
    let q_scale = norm1(&q_t).max(f64::MIN_POSITIVE);
    // (Its eigenvalues are real; the crate's general eigensolver keeps the wasm free of a second one.)
    let q_min = eigenvalues(&q_t)?
        .iter()
        .map(|z| z.re)
        .fold(f64::INFINITY, f64::min);
    if q_min < -1e-12 * q_scale {
        return Err(numerical(&format!(
            "Q − NR⁻¹Nᵀ must be positive semi-definite, its smallest eigenvalue is {q_min:e}"
        )));
    }
    check_stabilisable_discrete(phi, gamma)?;

    // The doubling.
    let eye = DMatrix::<f64>::identity(dim, dim);
    let mut a = phi_t.clone();
    let mut g = sym(&(gamma * r_chol.solve(&gamma.transpose())));
    let mut h = q_t.clone();
    let mut steps = 0;
    let mut converged = false;
    for it in 1..=MAX_DOUBLING {
        steps = it;
        let w = (&eye + &g * &h)
            .lu()
            .try_inverse()
            .ok_or_else(|| numerical("I + GH is singular in the doubling"))?;
        let wa = &w * &a;
        let wg = &w * &g;
        let h_next = sym(&(&h + a.transpose() * &h * &wa));
        let g_next = sym(&(&g + &a * &wg * a.transpose()));
        let a_next = &a * &wa;
        if !all_finite(&h_next) || !all_finite(&g_next) || !all_finite(&a_next) {
            return Err(Error::NoStabilisingSolution {
                reason: "the doubling of the discrete Riccati equation diverged".into(),
            });
        }
        let change = norm1(&(&h_next - &h));
        let size = norm1(&h_next);
        h = h_next;
        g = g_next;
        a = a_next;
        if change <= 1e-14 * size || size == 0.0 {
            converged = true;
            break;
        }
    }
    if !converged {
        let (_, rel, _) = residual(phi, gamma, q, r, n, &h)?;
        return Err(Error::NotConverged {
            what: "the discrete Riccati equation (doubling)".into(),
            iterations: MAX_DOUBLING,
            residual: rel,
        });
    }
    // Newton–Hewer refinement while the residual falls.
    let mut p = h;
    let (mut res, mut rel, mut k) = residual(phi, gamma, q, r, n, &p)?;
    for _ in 0..MAX_NEWTON {
        if rel <= f64::EPSILON {
            break;
        }
        let acl = phi - gamma * &k;
        let Ok(dp) = stein(&acl, &res) else { break };
        let candidate = sym(&(&p + dp));
        let (res_c, rel_c, k_c) = residual(phi, gamma, q, r, n, &candidate)?;
        if rel_c.is_nan() || rel_c >= rel {
            break;
        }
        (p, res, rel, k) = (candidate, res_c, rel_c, k_c);
    }
    let radius = spectral_radius(&(phi - gamma * &k))?;
    if radius.is_nan() || radius >= 1.0 {
        return Err(Error::NoStabilisingSolution {
            reason: format!(
                "the discrete closed loop has spectral radius {radius} (a mode on or outside the unit \
                 circle that Q does not weight)"
            ),
        });
    }
    if rel.is_nan() || rel > ACCEPT_RESIDUAL {
        return Err(Error::NotConverged {
            what: "the discrete Riccati equation".into(),
            iterations: steps,
            residual: rel,
        });
    }
    Ok(DareSolution {
        p,
        k,
        relative_residual: rel,
        doubling_steps: steps,
        spectral_radius: radius,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scalar_dare_matches_its_closed_form() {
        // x+ = a x + b u, cost q x² + r u²: b²P² + (r(1 − a²) − q b²)P − q r = 0.
        for (a, b, q, r) in [
            (1.2, 0.5, 2.0, 0.3),
            (0.9, 1.0, 1.0, 1.0),
            (-3.0, 0.1, 5.0, 7.0),
        ] {
            let m = |v: f64| DMatrix::from_element(1, 1, v);
            let sol = dare(&m(a), &m(b), &m(q), &m(r)).unwrap();
            let (qa, qb, qc) = (b * b, r * (1.0 - a * a) - q * b * b, -q * r);
            let p = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
            assert!(
                (sol.p[(0, 0)] - p).abs() <= 1e-12 * p,
                "{} vs {p}",
                sol.p[(0, 0)]
            );
            let k = a * b * p / (r + b * b * p);
            assert!((sol.k[(0, 0)] - k).abs() <= 1e-12 * k.abs());
            assert!(sol.spectral_radius < 1.0);
        }
    }

    #[test]
    fn bad_data_is_named() {
        let m = |v: f64| DMatrix::from_element(1, 1, v);
        let e = dare(&m(1.0), &m(1.0), &m(1.0), &m(0.0)).unwrap_err();
        assert_eq!(e.field().as_deref(), Some("lqr.r"));
        let e = dare(&m(1.0), &m(1.0), &m(-1.0), &m(1.0)).unwrap_err();
        assert!(e.to_string().contains("semi-definite"), "{e}");
        // An unstable mode the input cannot move.
        let e = dare(&m(2.0), &m(0.0), &m(1.0), &m(1.0)).unwrap_err();
        assert!(matches!(e, Error::NotStabilisable { .. }), "{e:?}");
        let e = dare(&m(f64::NAN), &m(1.0), &m(1.0), &m(1.0)).unwrap_err();
        assert!(e.to_string().contains("non-finite"), "{e}");
        // A mode on the unit circle that Q does not weight: no stabilising solution.
        let e = dare(&m(1.0), &m(1.0), &m(0.0), &m(1.0)).unwrap_err();
        assert!(
            matches!(
                e,
                Error::NoStabilisingSolution { .. } | Error::NotConverged { .. }
            ),
            "{e:?}"
        );
    }
}
