//! Invariant zeros of single-input single-output systems, from the Rosenbrock pencil (no polynomial).

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::Result;
use crate::numeric::eigen::{eigenvalues, MAX_ENTRY};

/// Invariant zeros of the SISO system (A, b, c, d): the values of s at which the Rosenbrock matrix
/// [[A − sI, b], [c, d]] loses rank, i.e. the roots of the numerator of c(sI − A)⁻¹b + d written over
/// det(sI − A). Cancelled (uncontrollable or unobservable) modes are included, as in MATLAB's `tzero`
/// of a SISO realisation.
///
/// Method (no polynomial is ever formed): the state is first balanced (an exact diagonal similarity).
/// While d is negligible, an orthogonal (Householder) change of state maps b onto the last coordinate,
/// and the Rosenbrock pencil deflates to the pencil of a system one order lower whose feedthrough is the
/// new last entry of c. Once d is not negligible, the zeros are the eigenvalues of A − b d⁻¹ c, an
/// ordinary eigenproblem. "Negligible" means at the rounding level of the numbers that formed d:
/// `d_scale` (the magnitude of the terms summed into `d` by the caller) at the first level, ‖c‖ after.
/// Returns `None` when the transfer function is identically zero.
pub fn siso_zeros(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &DVector<f64>,
    d: f64,
    d_scale: f64,
) -> Result<Option<Vec<Complex<f64>>>> {
    const ROUNDING: f64 = 64.0 * f64::EPSILON;
    let mut a_work = a.clone();
    let mut b_work = b.clone();
    let mut c_work = c.clone();
    if a_work.nrows() > 1 && a_work.iter().all(|v| v.is_finite() && v.abs() <= MAX_ENTRY) {
        // A_bal = D⁻¹ A D, so b_bal = D⁻¹ b and c_bal = c D; the zeros do not change.
        let dg = crate::numeric::schur::balance(&mut a_work);
        for i in 0..dg.len() {
            b_work[i] /= dg[i];
            c_work[i] *= dg[i];
        }
    }
    let mut d_work = d;
    let mut d_tol = ROUNDING * d_scale.abs().max(d.abs());
    loop {
        let n = a_work.nrows();
        if d_work.abs() > d_tol {
            if n == 0 {
                return Ok(Some(Vec::new()));
            }
            let m = &a_work - (&b_work * c_work.transpose()) / d_work;
            return eigenvalues(&m).map(Some);
        }
        let bn = b_work.norm();
        let cn = c_work.norm();
        if n == 0 || bn == 0.0 || cn == 0.0 {
            return Ok(None);
        }
        // Householder H with H b = β e_n (H symmetric and orthogonal).
        let mut v = b_work.clone();
        let beta = if b_work[n - 1] >= 0.0 { -bn } else { bn };
        v[n - 1] -= beta;
        let vn2 = v.norm_squared();
        let h = if vn2 == 0.0 {
            DMatrix::<f64>::identity(n, n)
        } else {
            DMatrix::<f64>::identity(n, n) - (&v * v.transpose()) * (2.0 / vn2)
        };
        let at = &h * &a_work * &h;
        let ct = &h * &c_work; // (c H)ᵀ = H cᵀ
        let k = n - 1;
        let a_norm = a_work.norm();
        a_work = at.view((0, 0), (k, k)).into_owned();
        b_work = at.view((0, k), (k, 1)).column(0).into_owned();
        c_work = ct.rows(0, k).into_owned();
        d_work = ct[k];
        d_tol = ROUNDING * cn;
        if b_work.norm() <= ROUNDING * a_norm {
            b_work.fill(0.0);
        }
        if c_work.norm() <= ROUNDING * cn {
            c_work.fill(0.0);
        }
    }
}
