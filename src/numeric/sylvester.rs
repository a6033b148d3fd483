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

use nalgebra::{DMatrix, DVector};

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
        let (u, t) =
            crate::numeric::schur::real_schur(m.clone()).ok_or_else(|| Error::NotConverged {
                what: "Schur form".into(),
                iterations: 10_000,
                residual: f64::NAN,
            })?;
        Ok(RealSchur::from_parts(u, t))
    }

    /// The form of a real Schur decomposition (U, T) as nalgebra leaves it, with T's strictly lower
    /// part cleaned: zero below the first subdiagonal, and a subdiagonal entry that is negligible beside
    /// its diagonal neighbours (nalgebra deflates at this level) set to zero.
    pub(crate) fn from_parts(u: DMatrix<f64>, mut t: DMatrix<f64>) -> RealSchur {
        debug_assert!(t.is_square() && u.shape() == t.shape());
        let n = t.nrows();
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
        RealSchur { u, t, blocks }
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

    /// The real Schur form of the bordered matrix [[M, f], [0, corner]] (M this form's matrix): with
    /// M = U T Uᵀ it is diag(U, 1) · [[T, Uᵀf], [0, corner]] · diag(U, 1)ᵀ, so no iteration is needed.
    pub(crate) fn bordered(&self, f: &DVector<f64>, corner: f64) -> RealSchur {
        let n = self.order();
        debug_assert_eq!(f.len(), n);
        let mut u = DMatrix::<f64>::zeros(n + 1, n + 1);
        u.view_mut((0, 0), (n, n)).copy_from(&self.u);
        u[(n, n)] = 1.0;
        let mut t = DMatrix::<f64>::zeros(n + 1, n + 1);
        t.view_mut((0, 0), (n, n)).copy_from(&self.t);
        t.view_mut((0, n), (n, 1)).copy_from(&self.u.tr_mul(f));
        t[(n, n)] = corner;
        let mut blocks = self.blocks.clone();
        blocks.push((n, 1));
        RealSchur { u, t, blocks }
    }
}

/// Solves the K×K system `m·x = r` (K ≤ 4, row-major `m`) by Gaussian elimination with partial
/// pivoting, in place. Returns `None` when it is singular to working precision. K is fixed at compile
/// time (the blocks of a real Schur form give K = 1, 2 or 4), so the loops unroll.
fn solve_small<const K: usize>(m: &mut [f64; 16], r: &mut [f64; 4]) -> Option<()> {
    let scale = m[..K * K].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..K {
        let piv = (col..K)
            .max_by(|&a, &b| m[a * K + col].abs().total_cmp(&m[b * K + col].abs()))
            .unwrap_or(col);
        if m[piv * K + col].abs() <= 64.0 * f64::EPSILON * scale {
            return None;
        }
        if piv != col {
            for j in 0..K {
                m.swap(piv * K + j, col * K + j);
            }
            r.swap(piv, col);
        }
        for row in (col + 1)..K {
            let f = m[row * K + col] / m[col * K + col];
            if f != 0.0 {
                for j in col..K {
                    m[row * K + j] -= f * m[col * K + j];
                }
                r[row] -= f * r[col];
            }
        }
    }
    for row in (0..K).rev() {
        let mut acc = r[row];
        for j in (row + 1)..K {
            acc -= m[row * K + j] * r[j];
        }
        r[row] = acc / m[row * K + row];
    }
    Some(())
}

/// The P×Q block Y_IJ of [`solve_triangular`] (rows `i0..i0+P`, columns `j0..j0+Q`), once the blocks
/// below it in its columns are found and the columns to its right moved to the right-hand side. P and
/// Q (1 or 2) are fixed at compile time; the arithmetic is the same for every size, in the same order.
fn solve_block<const P: usize, const Q: usize, const K: usize>(
    ta: &[f64],
    tb: &[f64],
    ds: &mut [f64],
    (n, m): (usize, usize),
    (i0, j0): (usize, usize),
) -> Option<()> {
    // R = D_IJ − Σ_{l ≥ i0+P} Ta_{I,l} Y_{l,J}.
    let mut r = [0.0; 4];
    for ii in 0..P {
        for jj in 0..Q {
            let col = &ds[(j0 + jj) * n..(j0 + jj + 1) * n];
            let mut acc = col[i0 + ii];
            for (l, &y) in col.iter().enumerate().skip(i0 + P) {
                acc -= ta[(i0 + ii) + l * n] * y;
            }
            // vec index: column-major over the P×Q block.
            r[jj * P + ii] = acc;
        }
    }
    // (I_Q ⊗ Ta_II + Tb_JJ ⊗ I_P) vec(Y) = vec(R), since (Y Tb_JJᵀ)_{i,j} = Σ_l Y_{i,l} Tb_{j,l}.
    let mut mm = [0.0; 16];
    for jj in 0..Q {
        for ii in 0..P {
            let row = jj * P + ii;
            for ll in 0..P {
                mm[row * K + jj * P + ll] += ta[(i0 + ii) + (i0 + ll) * n];
            }
            for ll in 0..Q {
                mm[row * K + ll * P + ii] += tb[(j0 + jj) + (j0 + ll) * m];
            }
        }
    }
    solve_small::<K>(&mut mm, &mut r)?;
    for ii in 0..P {
        for jj in 0..Q {
            ds[(i0 + ii) + (j0 + jj) * n] = r[jj * P + ii];
        }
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
            let dims = (n, m);
            let at = (i0, j0);
            let solved = match (p, q) {
                (1, 1) => solve_block::<1, 1, 1>(ta, tb, ds, dims, at),
                (2, 1) => solve_block::<2, 1, 2>(ta, tb, ds, dims, at),
                (1, 2) => solve_block::<1, 2, 2>(ta, tb, ds, dims, at),
                // (2, 2): `RealSchur::new` makes blocks of size 1 or 2 only.
                _ => solve_block::<2, 2, 4>(ta, tb, ds, dims, at),
            };
            solved.ok_or_else(|| Error::Numerical {
                what: "Sylvester equation".into(),
                reason:
                    "an eigenvalue of one matrix is the negative of an eigenvalue of the other \
                         (for a covariance: the system is not asymptotically stable)"
                        .into(),
            })?;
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

/// The bilinear forms `left[i]ᵀ X w` of the solution X of A X + X Bᵀ + c mᵀ = 0 (C of rank one),
/// without forming X: with X = Ua Y Ubᵀ, Y solves Ta Y + Y Tbᵀ = −(Uaᵀc)(Ubᵀm)ᵀ, and each form is
/// (Uaᵀ left[i])ᵀ Y (Ubᵀ w). Every vector is given in its matrix's Schur basis: `ua_c` = Uaᵀc and
/// `ua_left` = Uaᵀ left (which a caller with a fixed A computes once), `ub_m` = Ubᵀm and `ub_w` = Ubᵀw.
pub fn rank_one_forms<const L: usize>(
    a: &RealSchur,
    b: &RealSchur,
    ua_c: &DVector<f64>,
    ub_m: &DVector<f64>,
    ua_left: [&DVector<f64>; L],
    ub_w: &DVector<f64>,
) -> Result<[f64; L]> {
    let (n, k) = (a.order(), b.order());
    let fits = ua_c.len() == n
        && ub_m.len() == k
        && ub_w.len() == k
        && ua_left.iter().all(|l| l.len() == n);
    if !fits {
        return Err(Error::Numerical {
            what: "Sylvester equation".into(),
            reason: "the vectors do not fit the matrices".into(),
        });
    }
    let mut d = DMatrix::<f64>::from_fn(n, k, |i, j| -(ua_c[i] * ub_m[j]));
    solve_triangular(a, b, &mut d)?;
    let yw = &d * ub_w;
    let forms = ua_left.map(|l| l.dot(&yw));
    if forms.iter().any(|f| !f.is_finite()) {
        return Err(Error::Numerical {
            what: "Sylvester equation".into(),
            reason: "non-finite solution".into(),
        });
    }
    Ok(forms)
}

/// Solves F X + X Fᵀ + W = 0 (W symmetric) in F's Schur basis: given D = UᵀWU, the symmetric Y with
/// T Y + Y Tᵀ + D = 0, so that X = U Y Uᵀ. A caller that needs only forms of X, rᵀXs = (Uᵀr)ᵀ Y (Uᵀs),
/// saves the two products each way of [`lyapunov_schur`].
pub fn lyapunov_in_basis(f: &RealSchur, d: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    if d.shape() != (f.order(), f.order()) {
        return Err(Error::Numerical {
            what: "Lyapunov equation".into(),
            reason: "W does not fit F".into(),
        });
    }
    let mut y = -d;
    solve_triangular(f, f, &mut y)?;
    let y = (&y + y.transpose()) * 0.5;
    if !all_finite(&y) {
        return Err(Error::Numerical {
            what: "Lyapunov equation".into(),
            reason: "non-finite solution".into(),
        });
    }
    Ok(y)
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
    fn lyapunov_in_the_schur_basis_gives_the_closed_form_through_forms() {
        // The oscillator above (lightly and heavily damped: complex and real blocks), its variances
        // as forms eᵢᵀXeᵢ = (Uᵀeᵢ)ᵀ Y (Uᵀeᵢ) of the solution in the Schur basis.
        for (z, om) in [(0.1, 7.0), (3.0, 2.0)] {
            let f = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -om * om, -2.0 * z * om]);
            let w = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
            let s = RealSchur::new(&f).unwrap();
            let y = lyapunov_in_basis(&s, &(s.u.transpose() * &w * &s.u)).unwrap();
            assert_eq!(y, y.transpose());
            let form = |i: usize| {
                let e = s.u.row(i).transpose();
                e.dot(&(&y * &e))
            };
            let (vx, vv) = (1.0 / (4.0 * z * om.powi(3)), 1.0 / (4.0 * z * om));
            assert!((form(0) - vx).abs() <= 1e-14 * vx, "ζ = {z}: {}", form(0));
            assert!((form(1) - vv).abs() <= 1e-14 * vv, "ζ = {z}: {}", form(1));
        }
        let s = RealSchur::new(&DMatrix::from_element(1, 1, -1.0)).unwrap();
        assert!(lyapunov_in_basis(&s, &DMatrix::zeros(2, 2)).is_err());
    }

    /// A deterministic xorshift generator of numbers in [−½, ½).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// A pseudo-random stable n×n A and m×m B with complex pairs and a wide spread of scales,
    /// shifted so that no λ + μ = 0.
    fn stable_pair(
        next: &mut impl FnMut() -> f64,
        n: usize,
        m: usize,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut a = DMatrix::from_fn(n, n, |_, _| next() * 4.0);
        let mut b = DMatrix::from_fn(m, m, |_, _| next() * 40.0);
        for i in 0..n {
            a[(i, i)] -= 3.0;
        }
        for i in 0..m {
            b[(i, i)] -= 30.0;
        }
        (a, b)
    }

    #[test]
    fn random_stable_systems_have_small_residuals() {
        let mut next = uniform(0x2545F4914F6CDD1D);
        for (n, m) in [(3, 3), (7, 8), (16, 16), (8, 5)] {
            let (a, b) = stable_pair(&mut next, n, m);
            let c = DMatrix::from_fn(n, m, |_, _| next());
            let r = residual_sylvester(&a, &b, &c);
            assert!(r < 1e-14, "{n}×{m}: relative residual {r:e}");
        }
    }

    #[test]
    fn rank_one_forms_equal_the_forms_of_the_full_solution() {
        // Against u·(X w) with X from `sylvester` on the explicit C = c mᵀ (a different order of
        // operations), on stable pairs with real and complex blocks.
        let mut next = uniform(0x9E3779B97F4A7C15);
        for (n, m) in [(1, 1), (8, 5), (8, 9), (4, 6)] {
            let (a, b) = stable_pair(&mut next, n, m);
            let vec = |k: usize, f: &mut dyn FnMut() -> f64| DVector::from_fn(k, |_, _| f());
            let (c, u1, u2) = (vec(n, &mut next), vec(n, &mut next), vec(n, &mut next));
            let (mv, w) = (vec(m, &mut next), vec(m, &mut next));
            let (sa, sb) = (RealSchur::new(&a).unwrap(), RealSchur::new(&b).unwrap());
            let x = sylvester(&sa, &sb, &(&c * mv.transpose())).unwrap();
            let xw = &x * &w;
            let want = [u1.dot(&xw), u2.dot(&xw)];
            let (uc, uu1, uu2) = (sa.u.tr_mul(&c), sa.u.tr_mul(&u1), sa.u.tr_mul(&u2));
            let (um, uw) = (sb.u.tr_mul(&mv), sb.u.tr_mul(&w));
            let got = rank_one_forms(&sa, &sb, &uc, &um, [&uu1, &uu2], &uw).unwrap();
            // Relative to the size of the terms the form sums, |u|·|X|·|w|.
            for (k, (g, e)) in got.iter().zip(want).enumerate() {
                let size = [&u1, &u2][k].norm() * x.norm() * w.norm();
                assert!(
                    (g - e).abs() <= 1e-13 * size,
                    "{n}×{m}, form {k}: {g} vs {e}"
                );
            }
        }
        // Vectors that do not fit give an error, not a panic.
        let s1 = RealSchur::new(&DMatrix::from_element(1, 1, -1.0)).unwrap();
        let v2 = DVector::from_element(2, 1.0);
        let v1 = DVector::from_element(1, 1.0);
        assert!(rank_one_forms(&s1, &s1, &v2, &v1, [&v1], &v1).is_err());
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
    fn a_bordered_form_is_a_real_schur_form_of_the_bordered_matrix() {
        // [[M, f], [0, c]] = U T Uᵀ with U orthogonal and T quasi-upper-triangular, and its
        // Lyapunov solution that of the bordered matrix's own Schur form.
        let mut next = uniform(0x5DEECE66D);
        for n in [1, 4, 7] {
            let (m, _) = stable_pair(&mut next, n, 1);
            let f = DVector::from_fn(n, |_, _| next());
            let mut big = DMatrix::<f64>::zeros(n + 1, n + 1);
            big.view_mut((0, 0), (n, n)).copy_from(&m);
            big.view_mut((0, n), (n, 1)).copy_from(&f);
            big[(n, n)] = -3.0;
            let s = RealSchur::new(&m).unwrap().bordered(&f, -3.0);
            let back = &s.u * &s.t * s.u.transpose();
            assert!((&back - &big).norm() <= 1e-14 * big.norm(), "n = {n}");
            let gram = s.u.transpose() * &s.u;
            assert!((gram - DMatrix::<f64>::identity(n + 1, n + 1)).norm() <= 1e-14);
            assert_eq!(s.blocks.last(), Some(&(n, 1)));
            assert!((0..=n).all(|j| ((j + 2)..=n).all(|i| s.t[(i, j)] == 0.0)));
            let w = DMatrix::from_fn(n + 1, n + 1, |i, j| if i == j { 1.0 } else { 0.0 });
            let (x, y) = (
                lyapunov_schur(&s, &w).unwrap(),
                lyapunov_schur(&RealSchur::new(&big).unwrap(), &w).unwrap(),
            );
            assert!((&x - &y).norm() <= 1e-12 * y.norm(), "n = {n}");
        }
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
