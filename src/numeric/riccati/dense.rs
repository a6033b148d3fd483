//! Small dense kernels of the first attempt on column-major slices (entry (i, j) of an n×n matrix at
//! `i + j·n`, as in a `DMatrix`): the Gauss–Jordan inverse of the sign iteration, the
//! Householder least squares of P from the sign, the Lyapunov equation of a Newton–Kleinman step on
//! its n(n+1)/2 symmetric unknowns, and the products of the residual. The same code natively and in
//! the wasm (so the same bits), with no allocation inside a loop: a 4-state design spends its time in
//! arithmetic, not in `DMatrix` temporaries.

/// The order of a kernel's matrices: a constant natively for the quarter car, so that its loops have
/// a fixed length and unroll, or a run-time value (the same code, so the same arithmetic and bits).
pub(super) trait Order: Copy {
    fn get(self) -> usize;
}

/// An order known at compile time (native only: the wasm runs every order at run time).
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
#[derive(Clone, Copy)]
pub(super) struct Fixed<const N: usize>;

impl<const N: usize> Order for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

impl Order for usize {
    #[inline(always)]
    fn get(self) -> usize {
        self
    }
}

/// Inverts `a` (column-major n×n) in place by Gauss–Jordan elimination with partial pivoting, with
/// `m` (length n) as scratch and `piv` for the row interchanges. Returns the determinant (the product of
/// the pivots, with the sign of the interchanges), or `None` when a pivot is exactly zero (the matrix is
/// singular).
pub(super) fn invert_in_place<O: Order>(
    order: O,
    a: &mut [f64],
    m: &mut [f64],
    piv: &mut [usize],
) -> Option<f64> {
    let n = order.get();
    let (a, m, piv) = (&mut a[..n * n], &mut m[..n], &mut piv[..n]);
    let mut det = 1.0;
    for k in 0..n {
        let (mut p, mut best) = (k, a[k + k * n].abs());
        for i in k + 1..n {
            if a[i + k * n].abs() > best {
                (p, best) = (i, a[i + k * n].abs());
            }
        }
        piv[k] = p;
        if best == 0.0 {
            return None;
        }
        if p != k {
            for col in a.chunks_exact_mut(n) {
                col.swap(k, p);
            }
            det = -det;
        }
        let pivot = a[k + k * n];
        det *= pivot;
        m.copy_from_slice(&a[k * n..(k + 1) * n]);
        m[k] = 0.0;
        for (j, col) in a.chunks_exact_mut(n).enumerate() {
            if j == k {
                for (x, &mi) in col.iter_mut().zip(m.iter()) {
                    *x = -mi / pivot;
                }
                col[k] = 1.0 / pivot;
            } else {
                let t = col[k] / pivot;
                for (x, &mi) in col.iter_mut().zip(m.iter()) {
                    *x -= mi * t;
                }
                col[k] = t;
            }
        }
    }
    // The row interchanges of A are column interchanges of A⁻¹, undone in reverse order.
    for k in (0..n).rev() {
        if piv[k] != k {
            for i in 0..n {
                a.swap(i + k * n, i + piv[k] * n);
            }
        }
    }
    Some(det)
}

/// X·Y into `out` (n×n, column-major).
pub(super) fn mul<O: Order>(order: O, x: &[f64], y: &[f64], out: &mut [f64]) {
    let n = order.get();
    let (x, y, out) = (&x[..n * n], &y[..n * n], &mut out[..n * n]);
    for (oj, yj) in out.chunks_exact_mut(n).zip(y.chunks_exact(n)) {
        oj.fill(0.0);
        for (xk, &f) in x.chunks_exact(n).zip(yj) {
            for (o, &v) in oj.iter_mut().zip(xk) {
                *o += v * f;
            }
        }
    }
}

/// Xᵀ·Y into `out` (n×n, column-major): each entry a dot product of two columns.
pub(super) fn mul_tn<O: Order>(order: O, x: &[f64], y: &[f64], out: &mut [f64]) {
    let n = order.get();
    let (x, y, out) = (&x[..n * n], &y[..n * n], &mut out[..n * n]);
    for (oj, yj) in out.chunks_exact_mut(n).zip(y.chunks_exact(n)) {
        for (o, xi) in oj.iter_mut().zip(x.chunks_exact(n)) {
            *o = xi.iter().zip(yj).fold(0.0, |acc, (a, b)| acc + a * b);
        }
    }
}

/// The 1-norm (largest column sum of absolute values) of an n×n column-major matrix.
pub(super) fn norm1<O: Order>(order: O, x: &[f64]) -> f64 {
    let n = order.get();
    x[..n * n]
        .chunks_exact(n)
        .map(|c| c.iter().fold(0.0, |acc, v| acc + v.abs()))
        .fold(0.0, f64::max)
}

/// The least-squares solution X of L X = R (L and R 2n×n, column-major, overwritten) by Householder
/// QR, or `None` when L is nearly rank-deficient or a result is not finite: a column whose part
/// independent of the columns before it (|r_kk|) is at most 1e-8 of its norm or at most 1e-12, so that
/// the caller's SVD, which drops singular values up to 1e-14, decides those cases as it did alone.
pub(super) fn least_squares<O: Order>(order: O, l: &mut [f64], r: &mut [f64]) -> Option<Vec<f64>> {
    let n = order.get();
    let m = 2 * n;
    let (l, r) = (&mut l[..m * n], &mut r[..m * n]);
    for k in 0..n {
        let column_norm = l[k * m..(k + 1) * m]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        let x = &l[k * m + k..(k + 1) * m];
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let alpha = if x[0] >= 0.0 { -norm } else { norm };
        if !(norm.is_finite() && norm > 1e-12 && norm > 1e-8 * column_norm) {
            return None;
        }
        // v = x − αe1 (stored in place of x), H = I − v vᵀ / (vᵀv), vᵀv = 2(‖x‖² − αx0) = −2α v0.
        l[k * m + k] -= alpha;
        let vtv = -alpha * l[k * m + k];
        let (left, right) = l.split_at_mut((k + 1) * m);
        let v = &left[k * m + k..];
        let reflect = |c: &mut [f64]| {
            let f = v.iter().zip(&c[k..]).map(|(a, b)| a * b).sum::<f64>() / vtv;
            for (ci, &vi) in c[k..].iter_mut().zip(v) {
                *ci -= f * vi;
            }
        };
        right.chunks_exact_mut(m).for_each(reflect);
        r.chunks_exact_mut(m).for_each(reflect);
        l[k * m + k] = alpha;
    }
    // R X = (Qᵀ R)[0..n], by back substitution, column by column.
    let mut out = vec![0.0; n * n];
    for (oj, rj) in out.chunks_exact_mut(n).zip(r.chunks_exact(m)) {
        oj.copy_from_slice(&rj[..n]);
        for k in (0..n).rev() {
            oj[k] /= l[k + k * m];
            let xk = oj[k];
            for (xi, &u) in oj[..k].iter_mut().zip(&l[k * m..k * m + k]) {
                *xi -= u * xk;
            }
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The index of the unknown X_kl = X_lk (k ≤ l) among the n(n+1)/2 of a symmetric matrix.
fn packed(k: usize, l: usize) -> usize {
    let (k, l) = if k <= l { (k, l) } else { (l, k) };
    l * (l + 1) / 2 + k
}

/// The order n(n+1)/2 of the symmetric unknowns of an n×n Lyapunov equation (a constant when n is).
#[derive(Clone, Copy)]
struct Packed<O>(O);

impl<O: Order> Order for Packed<O> {
    #[inline(always)]
    fn get(self) -> usize {
        let n = self.0.get();
        n * (n + 1) / 2
    }
}

/// y = M·x for an m×m column-major M.
fn mul_vec<O: Order>(order: O, big: &[f64], x: &[f64], y: &mut [f64]) {
    let m = order.get();
    y[..m].fill(0.0);
    for (c, &xc) in big[..m * m].chunks_exact(m).zip(&x[..m]) {
        for (yi, &v) in y[..m].iter_mut().zip(c) {
            *yi += v * xc;
        }
    }
}

/// Solves Fᵀ X + X F = −W for symmetric W (n×n, column-major) on the n(n+1)/2 unknowns of the
/// symmetric X: the equations (i ≤ j) Σ_k F_ki X_kj + X_ik F_kj = −W_ij, by the inverse of their
/// matrix M ([`invert_in_place`]) and one step of iterative refinement (x += M⁻¹(−w − M x)). `None`
/// when M is singular (λi + λj = 0 for two eigenvalues of F) or the solution is not finite.
pub(super) fn lyapunov_symmetric<O: Order>(order: O, f: &[f64], w: &[f64]) -> Option<Vec<f64>> {
    let n = order.get();
    let packed_order = Packed(order);
    let m = packed_order.get();
    // One buffer: M, M⁻¹, the right-hand side, x, r and the inverse's scratch.
    let mut work = vec![0.0; 2 * m * m + 5 * m];
    let (big, rest) = work.split_at_mut(m * m);
    let (inv, rest) = rest.split_at_mut(m * m);
    let (rhs, rest) = rest.split_at_mut(m);
    let (x, rest) = rest.split_at_mut(m);
    let (r, scratch) = rest.split_at_mut(m);
    for j in 0..n {
        for i in 0..=j {
            let row = packed(i, j);
            rhs[row] = -w[i + j * n];
            for k in 0..n {
                big[row + packed(k, j) * m] += f[k + i * n];
                big[row + packed(i, k) * m] += f[k + j * n];
            }
        }
    }
    inv.copy_from_slice(big);
    let mut piv = vec![0; m];
    invert_in_place(packed_order, inv, scratch, &mut piv)?;
    mul_vec(packed_order, inv, rhs, x);
    // One step of iterative refinement: r = rhs − M x, x += M⁻¹ r.
    mul_vec(packed_order, big, x, r);
    for (ri, &b) in r.iter_mut().zip(rhs.iter()) {
        *ri = b - *ri;
    }
    mul_vec(packed_order, inv, r, rhs);
    for (xi, d) in x.iter_mut().zip(rhs.iter()) {
        *xi += d;
    }
    let mut out = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            out[i + j * n] = x[packed(i, j)];
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn pseudo_random(n: usize, seed: &mut u64) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |_, _| {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
    }

    #[test]
    fn the_inverse_and_determinant_agree_with_the_matrix() {
        let mut seed = 0x9E3779B97F4A7C15u64;
        for n in [1, 3, 8, 11] {
            let a = pseudo_random(n, &mut seed);
            let mut inv = a.as_slice().to_vec();
            let (mut m, mut piv) = (vec![0.0; n], vec![0; n]);
            let det = invert_in_place(n, &mut inv, &mut m, &mut piv).unwrap();
            let inv = DMatrix::from_column_slice(n, n, &inv);
            let err = (&a * &inv - DMatrix::identity(n, n)).norm();
            assert!(err <= 1e-12 * a.norm() * inv.norm(), "{n}: {err:e}");
            let reference = a.clone().lu().determinant();
            assert!((det - reference).abs() <= 1e-13 * reference.abs(), "{n}");
        }
        // A zero column: singular, for both kernels.
        let mut z = vec![1.0, 2.0, 0.0, 0.0];
        assert!(invert_in_place(Fixed::<2>, &mut z, &mut [0.0; 2], &mut [0; 2]).is_none());
    }

    #[test]
    fn least_squares_meets_the_normal_equations() {
        let mut seed = 0x2545F4914F6CDD1Du64;
        for n in [1, 2, 4, 6] {
            let l = DMatrix::from_fn(2 * n, n, |i, j| {
                pseudo_random(1, &mut seed)[0] + (i == j) as u8 as f64
            });
            let r = DMatrix::from_fn(2 * n, n, |_, _| pseudo_random(1, &mut seed)[0]);
            let (mut ls, mut rs) = (l.as_slice().to_vec(), r.as_slice().to_vec());
            let x = DMatrix::from_column_slice(n, n, &least_squares(n, &mut ls, &mut rs).unwrap());
            // The residual is orthogonal to the columns of L.
            let normal = l.transpose() * (&l * &x - &r);
            assert!(
                normal.norm() <= 1e-13 * l.norm() * (l.norm() * x.norm() + r.norm()),
                "{n}"
            );
        }
        // A rank-deficient L is left to the caller.
        let (mut l, mut r) = (vec![1.0, 1.0, 0.0, 0.0, 2.0, 2.0, 0.0, 0.0], vec![1.0; 8]);
        assert!(least_squares(2, &mut l, &mut r).is_none());
    }

    #[test]
    fn the_symmetric_lyapunov_solve_has_a_small_residual() {
        let mut seed = 0x1234_5678_9ABC_DEF1u64;
        for n in [1, 2, 4, 7] {
            let mut f = pseudo_random(n, &mut seed);
            for i in 0..n {
                f[(i, i)] -= 2.0;
            }
            let w0 = pseudo_random(n, &mut seed);
            let w = &w0 + w0.transpose();
            let x = lyapunov_symmetric(n, f.as_slice(), w.as_slice()).unwrap();
            let x = DMatrix::from_column_slice(n, n, &x);
            let r = f.transpose() * &x + &x * &f + &w;
            let scale = 2.0 * f.norm() * x.norm() + w.norm();
            assert!(r.norm() <= 1e-15 * scale, "{n}: {:e}", r.norm() / scale);
            assert_eq!(x, x.transpose());
        }
        // F = diag(1, −1): λ1 + λ2 = 0, singular.
        let f = [1.0, 0.0, 0.0, -1.0];
        assert!(lyapunov_symmetric(2, &f, &[1.0, 0.0, 0.0, 1.0]).is_none());
    }
}
