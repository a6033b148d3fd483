//! Linear time-invariant tools: eigenvalues, exact zero-order-hold discretisation by the matrix
//! exponential, and invariant zeros of single-input single-output systems.

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::{Error, Result};

/// Largest matrix entry (in magnitude) that balancing handles: a row or column norm of up to ~10 such
/// entries stays finite.
const MAX_ENTRY: f64 = 1e150;

/// Largest 1-norm of A·dt that [`discretise`] accepts (its 10th power stays finite).
const MAX_EXP_NORM: f64 = 1e30;

/// Eigenvalues of a real square matrix, balanced first (an exact diagonal similarity by powers of 2),
/// then a real Schur form. Sorted by real part, then imaginary part.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    if m.is_empty() {
        return Ok(Vec::new());
    }
    if !m.iter().all(|v| v.is_finite()) {
        return Err(Error::Numerical {
            what: "eigenvalues".into(),
            reason: "the matrix has non-finite entries".into(),
        });
    }
    // nalgebra's balancing loops forever once a row or column norm overflows (|entry| above ~1e154).
    if m.iter().any(|v| v.abs() > MAX_ENTRY) {
        return Err(Error::Numerical {
            what: "eigenvalues".into(),
            reason: format!("the matrix has entries larger than {MAX_ENTRY:e} in magnitude"),
        });
    }
    let mut b = m.clone();
    if b.nrows() > 1 {
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    }
    let schur =
        nalgebra::Schur::try_new(b, f64::EPSILON, 10_000).ok_or_else(|| Error::NotConverged {
            what: "eigenvalue (Schur) iteration".into(),
            iterations: 10_000,
            residual: f64::NAN,
        })?;
    let mut ev: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().cloned().collect();
    if ev.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(Error::Numerical {
            what: "eigenvalues".into(),
            reason: "non-finite result".into(),
        });
    }
    sort_complex(&mut ev);
    Ok(ev)
}

/// Sorts by real part, then imaginary part; conjugate pairs are listed negative imaginary first.
pub fn sort_complex(v: &mut [Complex<f64>]) {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
}

/// Exact discretisation of x' = A x + B u with u held over each step of length dt:
/// returns (Φ, Γ) = (e^{A dt}, ∫₀^dt e^{A s} ds B), from one exponential of [[A, B], [0, 0]]·dt.
pub fn discretise(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    dt: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let m = b.ncols();
    let mut big = DMatrix::<f64>::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    big.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    if !big.iter().all(|v| v.is_finite()) {
        return Err(Error::Numerical {
            what: "discretisation".into(),
            reason: "non-finite system matrix".into(),
        });
    }
    // nalgebra's scaling and squaring forms powers up to the 10th of the matrix to choose its scaling;
    // if they overflow it squares u64::MAX times (a hang). A norm of at most 1e30 keeps them finite.
    let norm1 = big
        .column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if norm1 > MAX_EXP_NORM {
        return Err(Error::Numerical {
            what: "discretisation".into(),
            reason: format!(
                "the system is too stiff for dt = {dt}: ‖A·dt‖₁ = {norm1:e} exceeds {MAX_EXP_NORM:e}"
            ),
        });
    }
    let e = big.exp();
    if !e.iter().all(|v| v.is_finite()) {
        return Err(Error::Numerical {
            what: "discretisation".into(),
            reason: format!("the matrix exponential overflowed at dt = {dt}"),
        });
    }
    Ok((
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    ))
}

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
        let dg = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a_work);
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

/// Damping ratio and natural frequency (rad/s) of a pole.
pub fn damping(p: Complex<f64>) -> (f64, f64) {
    let wn = p.norm();
    if wn == 0.0 {
        // A pole at the origin: ζ = −cos(arg p) = −1, as MATLAB's damp() reports it.
        (-1.0, 0.0)
    } else {
        (-p.re / wn, wn)
    }
}
