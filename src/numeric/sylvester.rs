//! Sylvester and Lyapunov equations by the Bartels–Stewart method on real Schur forms:
//! A X + X Bᵀ + C = 0, and its symmetric case F X + X Fᵀ + W = 0 (the stationary covariance of
//! x' = F x + g w). Cost O(n³) for the Schur forms and O(n²m + nm²) for the substitution, so it suits
//! the 15–20 states of a suspension with its road and comfort filters (the Kronecker form would be
//! O(n⁶)).
//!
//! With A = Ua Ta Uaᵀ and B = Ub Tb Ubᵀ (Ta, Tb quasi-upper-triangular: 1×1 blocks for real
//! eigenvalues, 2×2 for complex pairs), Y = Uaᵀ X Ub solves Ta Y + Y Tbᵀ = −Uaᵀ C Ub. Its column blocks
//! are found from the last to the first, and within each, its row blocks from the last to the first:
//! every step is a Sylvester equation of at most 2×2 by 2×2, solved as a 4×4 linear system with partial
//! pivoting. The equation has a unique solution exactly when no eigenvalue of A is the negative of an
//! eigenvalue of B; a step whose system is singular to working precision is reported as an error.

use nalgebra::DMatrix;

use crate::error::{Error, Result};
use crate::numeric::all_finite;

/// The real Schur form M = U T Uᵀ of a square matrix, with its diagonal blocks.
#[derive(Debug, Clone)]
pub struct RealSchur {
    pub u: DMatrix<f64>,
    pub t: DMatrix<f64>,
    /// (first row, size) of each diagonal block, size 1 or 2, in order.
    blocks: Vec<(usize, usize)>,
}

impl RealSchur {
    /// The real Schur form of `m`.
    pub fn new(m: &DMatrix<f64>) -> Result<RealSchur> {
        if !m.is_square() || !all_finite(m) {
            return Err(Error::Numerical {
                what: "Schur form".into(),
                reason: "the matrix is not square or has non-finite entries".into(),
            });
        }
        let n = m.nrows();
        let schur = nalgebra::Schur::try_new(m.clone(), f64::EPSILON, 10_000).ok_or_else(|| {
            Error::NotConverged {
                what: "Schur form".into(),
                iterations: 10_000,
                residual: f64::NAN,
            }
        })?;
        let (u, mut t) = schur.unpack();
        // Clean the strictly lower part: zero below the first subdiagonal, and a subdiagonal entry
        // that is negligible beside its diagonal neighbours (nalgebra deflates at this level).
        let mut blocks = Vec::with_capacity(n);
        for j in 0..n {
            for i in (j + 2)..n {
                t[(i, j)] = 0.0;
            }
        }
        let mut i = 0;
        while i < n {
            let two = i + 1 < n && {
                let sub = t[(i + 1, i)];
                let near = t[(i, i)].abs() + t[(i + 1, i + 1)].abs();
                sub != 0.0 && sub.abs() > f64::EPSILON * near
            };
            if two {
                blocks.push((i, 2));
                i += 2;
            } else {
                if i + 1 < n {
                    t[(i + 1, i)] = 0.0;
                }
                blocks.push((i, 1));
                i += 1;
            }
        }
        Ok(RealSchur { u, t, blocks })
    }

    /// The largest real part and the largest modulus of the eigenvalues (from the diagonal blocks;
    /// NaN for a matrix with no eigenvalue).
    pub fn spectrum_extent(&self) -> (f64, f64) {
        let t = &self.t;
        let mut rightmost = f64::NAN;
        let mut largest = 0.0f64;
        for &(i, size) in &self.blocks {
            let (re, modulus) = if size == 1 {
                (t[(i, i)], t[(i, i)].abs())
            } else {
                // A 2×2 block [[a, b], [c, d]]: λ = m ± √disc, m = (a + d)/2, disc = ((a − d)/2)² + bc;
                // a complex pair (disc < 0) has Re = m and |λ|² = det.
                let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
                let (m, h) = (0.5 * (a + d), 0.5 * (a - d));
                let disc = h * h + b * c;
                if disc >= 0.0 {
                    let root = disc.sqrt();
                    (m + root, (m + root).abs().max((m - root).abs()))
                } else {
                    (m, (a * d - b * c).abs().sqrt())
                }
            };
            rightmost = if rightmost.is_nan() {
                re
            } else {
                rightmost.max(re)
            };
            largest = largest.max(modulus);
        }
        (rightmost, largest)
    }

    /// The order of the matrix.
    pub fn order(&self) -> usize {
        self.t.nrows()
    }
}

/// Solves the at most 4×4 system `m·x = r` (row-major `m` of size k×k) by Gaussian elimination with
/// partial pivoting. Returns `None` when it is singular to working precision.
fn solve_small(m: &mut [f64; 16], r: &mut [f64; 4], k: usize) -> Option<()> {
    let scale = m[..k * k].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..k {
        let piv = (col..k)
            .max_by(|&a, &b| m[a * k + col].abs().total_cmp(&m[b * k + col].abs()))
            .unwrap_or(col);
        if m[piv * k + col].abs() <= 64.0 * f64::EPSILON * scale {
            return None;
        }
        if piv != col {
            for j in 0..k {
                m.swap(piv * k + j, col * k + j);
            }
            r.swap(piv, col);
        }
        for row in (col + 1)..k {
            let f = m[row * k + col] / m[col * k + col];
            if f != 0.0 {
                for j in col..k {
                    m[row * k + j] -= f * m[col * k + j];
                }
                r[row] -= f * r[col];
            }
        }
    }
    for row in (0..k).rev() {
        let mut acc = r[row];
        for j in (row + 1)..k {
            acc -= m[row * k + j] * r[j];
        }
        r[row] = acc / m[row * k + row];
    }
    Some(())
}

/// Solves Ta Y + Y Tbᵀ = D in place (D becomes Y), Ta and Tb quasi-upper-triangular.
///
/// The loops run on the column-major slices of the matrices (index i + j·rows), in the order of the
/// method, so the result is the same to the bit as with indexed access, at a fraction of the cost.
fn solve_triangular(a: &RealSchur, b: &RealSchur, d: &mut DMatrix<f64>) -> Result<()> {
    let n = a.t.nrows();
    let m = b.order();
    let (ta, tb) = (a.t.as_slice(), b.t.as_slice());
    let ds = d.as_mut_slice();
    for &(j0, q) in b.blocks.iter().rev() {
        // Move the columns already found to the right-hand side: D_J −= Σ_{k ≥ j0+q} Y_k Tb_{J,k}.
        {
            let (left, right) = ds.split_at_mut((j0 + q) * n);
            for k in (j0 + q)..m {
                let yk = &right[(k - j0 - q) * n..(k - j0 - q + 1) * n];
                for jj in 0..q {
                    let f = tb[(j0 + jj) + k * m];
                    if f != 0.0 {
                        let dj = &mut left[(j0 + jj) * n..(j0 + jj + 1) * n];
                        for (dji, &y) in dj.iter_mut().zip(yk) {
                            *dji -= y * f;
                        }
                    }
                }
            }
        }
        for &(i0, p) in a.blocks.iter().rev() {
            // The rows below this block are found: R = D_IJ − Σ_{l ≥ i0+p} Ta_{I,l} Y_{l,J}.
            let mut r = [0.0; 4];
            for ii in 0..p {
                for jj in 0..q {
                    let col = &ds[(j0 + jj) * n..(j0 + jj + 1) * n];
                    let mut acc = col[i0 + ii];
                    for (l, &y) in col.iter().enumerate().skip(i0 + p) {
                        acc -= ta[(i0 + ii) + l * n] * y;
                    }
                    // vec index: column-major over the p×q block.
                    r[jj * p + ii] = acc;
                }
            }
            // (I_q ⊗ Ta_II + Tb_JJ ⊗ I_p) vec(Y) = vec(R), since (Y Tb_JJᵀ)_{i,j} = Σ_l Y_{i,l} Tb_{j,l}.
            let k = p * q;
            let mut mm = [0.0; 16];
            for jj in 0..q {
                for ii in 0..p {
                    let row = jj * p + ii;
                    for ll in 0..p {
                        mm[row * k + jj * p + ll] += ta[(i0 + ii) + (i0 + ll) * n];
                    }
                    for ll in 0..q {
                        mm[row * k + ll * p + ii] += tb[(j0 + jj) + (j0 + ll) * m];
                    }
                }
            }
            solve_small(&mut mm, &mut r, k).ok_or_else(|| Error::Numerical {
                what: "Sylvester equation".into(),
                reason:
                    "an eigenvalue of one matrix is the negative of an eigenvalue of the other \
                         (for a covariance: the system is not asymptotically stable)"
                        .into(),
            })?;
            for ii in 0..p {
                for jj in 0..q {
                    ds[(i0 + ii) + (j0 + jj) * n] = r[jj * p + ii];
                }
            }
        }
    }
    Ok(())
}

/// Solves A X + X Bᵀ + C = 0 for X (A n×n, B m×m, C n×m), given the real Schur forms of A and B.
pub fn sylvester(a: &RealSchur, b: &RealSchur, c: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    if c.nrows() != a.order() || c.ncols() != b.order() {
        return Err(Error::Numerical {
            what: "Sylvester equation".into(),
            reason: format!(
                "C is {}×{}, not {}×{}",
                c.nrows(),
                c.ncols(),
                a.order(),
                b.order()
            ),
        });
    }
    let mut d = -(a.u.transpose() * c * &b.u);
    solve_triangular(a, b, &mut d)?;
    let x = &a.u * d * b.u.transpose();
    if !all_finite(&x) {
        return Err(Error::Numerical {
            what: "Sylvester equation".into(),
            reason: "non-finite solution".into(),
        });
    }
    Ok(x)
}

/// Solves F X + X Fᵀ + W = 0 for symmetric W, given the real Schur form of F. The result is
/// symmetrised (the exact solution is symmetric).
pub fn lyapunov_schur(f: &RealSchur, w: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let x = sylvester(f, f, w)?;
    Ok((&x + x.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual_sylvester(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> f64 {
        let x = sylvester(&RealSchur::new(a).unwrap(), &RealSchur::new(b).unwrap(), c).unwrap();
        let r = a * &x + &x * b.transpose() + c;
        let scale = (a.norm() + b.norm()) * x.norm() + c.norm();
        r.norm() / scale
    }

    #[test]
    fn scalar_case_is_exact() {
        let a = DMatrix::from_element(1, 1, -2.0);
        let b = DMatrix::from_element(1, 1, -3.0);
        let c = DMatrix::from_element(1, 1, 10.0);
        let x = sylvester(
            &RealSchur::new(&a).unwrap(),
            &RealSchur::new(&b).unwrap(),
            &c,
        )
        .unwrap();
        // −2x − 3x + 10 = 0.
        assert_eq!(x[(0, 0)], 2.0);
    }

    #[test]
    fn lyapunov_of_a_damped_oscillator_matches_the_closed_form() {
        // x'' + 2ζω x' + ω² x = w (white, intensity 1): Var x = 1/(4ζω³), Var x' = 1/(4ζω).
        let (z, om) = (0.1, 7.0);
        let f = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -om * om, -2.0 * z * om]);
        let w = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
        let x = lyapunov_schur(&RealSchur::new(&f).unwrap(), &w).unwrap();
        let vx = 1.0 / (4.0 * z * om.powi(3));
        let vv = 1.0 / (4.0 * z * om);
        assert!((x[(0, 0)] - vx).abs() <= 1e-14 * vx, "{}", x[(0, 0)]);
        assert!((x[(1, 1)] - vv).abs() <= 1e-14 * vv, "{}", x[(1, 1)]);
        assert!(x[(0, 1)].abs() <= 1e-15 * vv);
    }

    #[test]
    fn random_stable_systems_have_small_residuals() {
        // Deterministic pseudo-random matrices with complex pairs and a wide spread of scales.
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (n, m) in [(3, 3), (7, 8), (16, 16), (8, 5)] {
            let mut a = DMatrix::from_fn(n, n, |_, _| next() * 4.0);
            let mut b = DMatrix::from_fn(m, m, |_, _| next() * 40.0);
            // Shift to make both stable, so no λ + μ = 0.
            for i in 0..n {
                a[(i, i)] -= 3.0;
            }
            for i in 0..m {
                b[(i, i)] -= 30.0;
            }
            let c = DMatrix::from_fn(n, m, |_, _| next());
            let r = residual_sylvester(&a, &b, &c);
            assert!(r < 1e-14, "{n}×{m}: relative residual {r:e}");
        }
    }

    #[test]
    fn the_spectrum_extent_reads_real_and_complex_blocks() {
        // Poles −1 ± 5j and −0.5, and a 2×2 block with the real eigenvalues 0.25 and −4.
        let m = DMatrix::from_row_slice(3, 3, &[-1.0, 5.0, 0.3, -5.0, -1.0, 0.2, 0.0, 0.0, -0.5]);
        let (re, modulus) = RealSchur::new(&m).unwrap().spectrum_extent();
        assert!((re + 0.5).abs() <= 1e-14, "{re}");
        assert!(
            (modulus - 26f64.sqrt()).abs() <= 1e-14 * 26f64.sqrt(),
            "{modulus}"
        );
        let mut s =
            RealSchur::new(&DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0])).unwrap();
        s.t = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 3.75, -2.75]);
        s.blocks = vec![(0, 2)];
        let (re, modulus) = s.spectrum_extent();
        assert!((re - 0.25).abs() <= 1e-15, "{re}");
        assert!((modulus - 4.0).abs() <= 1e-15, "{modulus}");
    }

    #[test]
    fn a_singular_equation_is_an_error_not_a_nan() {
        // A = diag(1, −2), B = diag(2): λ1 + μ = 3, λ2 + μ = 0.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -2.0]);
        let b = DMatrix::from_element(1, 1, 2.0);
        let c = DMatrix::from_element(2, 1, 1.0);
        let e = sylvester(
            &RealSchur::new(&a).unwrap(),
            &RealSchur::new(&b).unwrap(),
            &c,
        );
        assert!(matches!(e, Err(Error::Numerical { .. })), "{e:?}");
    }
}
