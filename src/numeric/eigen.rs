//! Eigenvalues of real matrices (balanced, then a real Schur form), their order, and the damping of a
//! pole.

use std::rc::Rc;

use nalgebra::{Complex, DMatrix, DVector};

use crate::error::{Error, Result};
use crate::numeric::memo;

/// Largest matrix entry (in magnitude) that balancing handles: a row or column norm of up to ~10 such
/// entries stays finite.
pub const MAX_ENTRY: f64 = 1e150;

/// The balanced real Schur form of a matrix M: D⁻¹ M D = U T Uᵀ, D an exact diagonal similarity by
/// powers of 2 (Parlett–Reinsch balancing), U orthogonal and T quasi-upper-triangular as nalgebra leaves
/// it; and the eigenvalues read from T, sorted (see [`eigenvalues`]).
#[derive(Debug)]
pub struct BalancedSchur {
    pub d: DVector<f64>,
    pub u: DMatrix<f64>,
    pub t: DMatrix<f64>,
    pub eigenvalues: Vec<Complex<f64>>,
}

/// [`BalancedSchur`] of a non-empty square matrix, remembered for the last few matrices
/// ([`memo::last`]): an LQR design's acceptance test finds the closed loop's, and the random-road
/// figures that follow on the same loop (bit for bit) use it again.
pub fn balanced_schur(m: &DMatrix<f64>) -> Result<Rc<BalancedSchur>> {
    thread_local! {
        static LAST: memo::Slot<Result<Rc<BalancedSchur>>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    memo::last(&LAST, &[m], || compute_balanced_schur(m).map(Rc::new))
}

fn compute_balanced_schur(m: &DMatrix<f64>) -> Result<BalancedSchur> {
    if m.is_empty() || !m.is_square() {
        return Err(Error::Numerical {
            what: "eigenvalues".into(),
            reason: "the matrix is empty or not square".into(),
        });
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
    let d = if b.nrows() > 1 {
        super::schur::balance(&mut b)
    } else {
        DVector::from_element(1, 1.0)
    };
    let (u, t) = super::schur::real_schur(b).ok_or_else(|| Error::NotConverged {
        what: "eigenvalue (Schur) iteration".into(),
        iterations: 10_000,
        residual: f64::NAN,
    })?;
    let mut ev = block_eigenvalues(&t);
    if ev.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(Error::Numerical {
            what: "eigenvalues".into(),
            reason: "non-finite result".into(),
        });
    }
    sort_complex(&mut ev);
    Ok(BalancedSchur {
        d,
        u,
        t,
        eigenvalues: ev,
    })
}

/// Eigenvalues of a real square matrix, balanced first (an exact diagonal similarity by powers of 2),
/// then a real Schur form ([`balanced_schur`]). Sorted by real part, then imaginary part.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    if m.is_empty() {
        return Ok(Vec::new());
    }
    Ok(balanced_schur(m)?.eigenvalues.clone())
}

/// The eigenvalues of the diagonal blocks of a real quasi-upper-triangular T (nalgebra's real Schur
/// form: a 1×1 block wherever the subdiagonal entry is exactly zero, else a 2×2 block).
///
/// nalgebra's `Schur::complex_eigenvalues` assumes every 2×2 block it leaves has a complex pair, and
/// takes √ of a negative number (NaN) for a block whose eigenvalues are real (nalgebra issue #655).
/// Here a block with a complex pair (discriminant ≤ 0) is evaluated exactly as nalgebra does, so every
/// result that was finite before keeps its bits; a block with real eigenvalues gets LAPACK dlanv2's
/// cancellation-free formula.
fn block_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut m = 0;
    while m < n {
        if m + 1 == n || t[(m + 1, m)] == 0.0 {
            out.push(Complex::new(t[(m, m)], 0.0));
            m += 1;
        } else {
            let (l1, l2) =
                eigenvalues_2x2(t[(m, m)], t[(m, m + 1)], t[(m + 1, m)], t[(m + 1, m + 1)]);
            out.push(l1);
            out.push(l2);
            m += 2;
        }
    }
    out
}

/// The eigenvalues of [[a, b], [c, d]].
///
/// With p = (a − d)/2 the eigenvalues are (a + d)/2 ± √(p² + bc). For p² + bc ≤ 0 (a complex or double
/// pair) this is nalgebra's own evaluation, operation for operation. For p² + bc > 0 (two real
/// eigenvalues) it is dlanv2's: z = p + sign(p)·√(p² + bc) (no cancellation: both terms have one sign),
/// λ₁ = d + z, λ₂ = d − bc/z, with p² + bc formed after scaling by max(|p|, |b|, |c|) so that it
/// neither overflows nor underflows.
fn eigenvalues_2x2(a: f64, b: f64, c: f64, d: f64) -> (Complex<f64>, Complex<f64>) {
    let val = (a - d) * 0.5;
    let discr = c * b + val * val;
    if discr.is_nan() || discr <= 0.0 {
        let sqrt_discr = Complex::new(0.0, (-discr).sqrt());
        let half_tra = (d + a) * 0.5;
        return (
            Complex::new(half_tra, 0.0) + sqrt_discr,
            Complex::new(half_tra, 0.0) - sqrt_discr,
        );
    }
    let p = val;
    let bcmax = b.abs().max(c.abs());
    let bcmis = b.abs().min(c.abs()) * 1f64.copysign(b) * 1f64.copysign(c);
    let scale = p.abs().max(bcmax);
    let zs = (p / scale) * p + (bcmax / scale) * bcmis;
    let root = scale.sqrt() * zs.max(0.0).sqrt();
    let z = p + root.copysign(p);
    if z == 0.0 || !z.is_finite() {
        // Only if the scaled discriminant rounded to 0 with p = 0: a double eigenvalue.
        let half_tra = (d + a) * 0.5;
        return (Complex::new(half_tra, 0.0), Complex::new(half_tra, 0.0));
    }
    (
        Complex::new(d + z, 0.0),
        Complex::new(d - (bcmax / z) * bcmis, 0.0),
    )
}

/// Sorts by real part, then imaginary part; conjugate pairs are listed negative imaginary first.
pub fn sort_complex(v: &mut [Complex<f64>]) {
    super::sort_by(v, |a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (4)'s A for masses ms, mus, suspension stiffness ks and damping bs, tyre stiffness kus (no
    /// tyre damping). The numeric layer does not see `core::plant`, so the tests write it here.
    fn quarter_car(ms: f64, mus: f64, ks: f64, bs: f64, kus: f64) -> DMatrix<f64> {
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 1.0, 0.0, -1.0,
            -ks / ms, -bs / ms, 0.0, bs / ms,
            0.0, 0.0, 0.0, 1.0,
            ks / mus, bs / mus, -kus / mus, -bs / mus,
        ]);
        a
    }

    #[test]
    fn the_balanced_schur_form_reconstructs_the_matrix_and_is_remembered() {
        // The paper's plant, whose entries span 1 to 4000 (so D is not the identity).
        let m = quarter_car(234.0, 43.0, 26000.0, 1544.0, 100000.0);
        let s = balanced_schur(&m).unwrap();
        let d = DMatrix::from_diagonal(&s.d);
        let d_inv = DMatrix::from_diagonal(&s.d.map(|v| 1.0 / v));
        let back = &d * &s.u * &s.t * s.u.transpose() * &d_inv;
        assert!((&back - &m).norm() <= 1e-13 * m.norm());
        assert!(s.d.iter().all(|v| v.log2().fract() == 0.0), "{}", s.d);
        assert!(s.d.iter().any(|&v| v != 1.0), "{}", s.d);
        assert_eq!(s.eigenvalues, eigenvalues(&m).unwrap());
        // The same bits give the value kept; other bits (even −0.0 for 0.0) a new one.
        assert!(Rc::ptr_eq(&s, &balanced_schur(&m.clone()).unwrap()));
        let mut other = m.clone();
        other[(0, 0)] = -0.0;
        assert!(!Rc::ptr_eq(&s, &balanced_schur(&other).unwrap()));
        // Not square, empty or not finite: an error, not a panic.
        assert!(balanced_schur(&DMatrix::zeros(2, 3)).is_err());
        assert!(balanced_schur(&DMatrix::zeros(0, 0)).is_err());
        assert!(balanced_schur(&DMatrix::from_element(2, 2, f64::NAN)).is_err());
    }

    #[test]
    fn a_real_pair_in_a_2x2_block_is_found_not_nan() {
        // Matrices of the fuzz campaign (in the invariant-zero step of a PID loop) whose real Schur
        // form, as nalgebra leaves it, has a 2×2 block with real eigenvalues: nalgebra's
        // `complex_eigenvalues` gives NaN for them (nalgebra issue #655).
        #[rustfmt::skip]
        let cases: [(usize, &[f64]); 3] = [
            (3, &[-12478.132573805566, 0.5000005573433178, -0.0010025932278201698,
                  62.338922687685056, -0.0024979295502482787, 5.0088089180492505e-6,
                  199650.16114771727, -8.917493085815932e-6, 0.016041491645122714]),
            (4, &[-1582.6115847665671, 0.0, 0.0, -100.76835604510059,
                  0.0, 0.0, 0.0, 0.0,
                  3165.2231695331343, 8.0, 0.0, 201.53671209020118,
                  0.5, 0.0, 0.25, 0.0]),
            (3, &[-8442.511221626382, 0.0, -8442.511221626382,
                  0.0, 0.0, 0.0,
                  8442.511221626382, 64.0, 8442.511221626382]),
        ];
        // The isolated eigenvalue of each (mpmath, 50 digits); the others are a double or triple
        // eigenvalue at 0 to within rounding, which perturbations of ε‖M‖ move by up to √(ε)‖M‖.
        let isolated = [-12478.119030243472, -1582.6115847665671, 0.0];
        for ((n, entries), lone) in cases.into_iter().zip(isolated) {
            let m = DMatrix::from_row_slice(n, n, entries);
            let ev = eigenvalues(&m).unwrap();
            assert_eq!(ev.len(), n);
            let size = m.norm();
            for z in &ev {
                assert!(z.re.is_finite() && z.im.is_finite(), "{ev:?}");
            }
            if lone != 0.0 {
                assert!((ev[0].re - lone).abs() <= 1e-9 * lone.abs(), "{ev:?}");
                assert_eq!(ev[0].im, 0.0);
            }
            let near_zero = if lone != 0.0 { &ev[1..] } else { &ev[..] };
            for z in near_zero {
                assert!(z.norm() <= f64::EPSILON.sqrt() * size, "{ev:?}");
            }
            // The trace is their sum.
            let sum: f64 = ev.iter().map(|z| z.re).sum();
            assert!(
                (sum - m.trace()).abs() <= 1e-12 * size,
                "{sum} vs {}",
                m.trace()
            );
        }
    }

    #[test]
    fn blocks_have_the_closed_form_eigenvalues_and_complex_pairs_keep_nalgebras_bits() {
        // Real: [[1, 2], [3, 4]] has (5 ± √33)/2; dlanv2's form has no cancellation in the small one.
        let (l1, l2) = eigenvalues_2x2(1.0, 2.0, 3.0, 4.0);
        let root = 33f64.sqrt();
        assert!(
            (l1.re - (5.0 - root) / 2.0).abs() <= 4.0 * f64::EPSILON,
            "{l1}"
        );
        assert!(
            (l2.re - (5.0 + root) / 2.0).abs() <= 8.0 * f64::EPSILON,
            "{l2}"
        );
        assert_eq!((l1.im, l2.im), (0.0, 0.0));
        // [[1, 1], [1e-20, 1]]: 1 ± 1e-10, which the trace-determinant form loses entirely.
        let (l1, l2) = eigenvalues_2x2(1.0, 1.0, 1e-20, 1.0);
        assert_eq!((l1.re, l2.re), (1.0 + 1e-10, 1.0 - 1e-10));
        // A complex pair: the same bits as nalgebra's `complex_eigenvalues`, on a quarter car.
        let a = quarter_car(250.0, 40.0, 16000.0, 1000.0, 160000.0);
        let mut b = a.clone();
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
        let schur = nalgebra::Schur::try_new(b, f64::EPSILON, 10_000).unwrap();
        let mut theirs: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().cloned().collect();
        sort_complex(&mut theirs);
        let ours = eigenvalues(&a).unwrap();
        assert!(ours.iter().all(|z| z.im != 0.0), "{ours:?}");
        let bits = |v: &[Complex<f64>]| -> Vec<(u64, u64)> {
            v.iter().map(|z| (z.re.to_bits(), z.im.to_bits())).collect()
        };
        assert_eq!(bits(&ours), bits(&theirs));
    }
}
