//! The first stabilising P: the sign function of the Hamiltonian by scaled Newton iteration, and P
//! from the sign by least squares.

use nalgebra::DMatrix;

use super::dense;
use crate::error::{Error, Result};

/// The relative change of Z at which the sign iteration stops. Newton's iteration converges
/// quadratically: a change of δ leaves an error of about δ², so at δ ≤ 1e-7 the next change would be
/// below 1e-13 (the test used before, one iteration later), and the Newton–Kleinman steps that follow
/// take P to working precision either way.
const SIGN_TOL: f64 = 1e-7;

/// The matrix sign function by scaled Newton iteration Z ← (Z/c + c·Z⁻¹)/2 with determinant scaling
/// c = |det Z|^(1/2n) ([`root`]). Returns the sign and the iteration count.
///
/// It stops when an iteration changes Z by at most [`SIGN_TOL`] of its size; with `stop_at_floor` also
/// when the relative change, once below 1e-6, no longer decreases (the rounding floor of an
/// ill-conditioned Hamiltonian: the Newton–Kleinman refinement that follows needs only a stabilising
/// start). Each iteration inverts Z by Gauss–Jordan elimination with partial pivoting on column-major
/// buffers allocated once ([`dense`]): the same code natively (where the 8×8 of the quarter car has a
/// fixed order and unrolls) and in the wasm, so the same bits.
pub(super) fn sign_function(
    h: &DMatrix<f64>,
    stop_at_floor: bool,
) -> Result<(DMatrix<f64>, usize)> {
    #[cfg(not(target_arch = "wasm32"))]
    if h.nrows() == 8 {
        return sign_iteration(dense::Fixed::<8>, h, stop_at_floor);
    }
    sign_iteration(h.nrows(), h, stop_at_floor)
}

fn sign_iteration<O: dense::Order>(
    order: O,
    h: &DMatrix<f64>,
    stop_at_floor: bool,
) -> Result<(DMatrix<f64>, usize)> {
    let n2 = order.get();
    let mut z = h.as_slice().to_vec();
    let (mut zinv, mut scratch, mut piv) = (vec![0.0; n2 * n2], vec![0.0; n2], vec![0; n2]);
    let mut last_change = f64::INFINITY;
    const MAX_IT: usize = 100;
    for it in 1..=MAX_IT {
        zinv.copy_from_slice(&z);
        let det =
            dense::invert_in_place(order, &mut zinv, &mut scratch, &mut piv).ok_or_else(|| {
                Error::NoStabilisingSolution {
                    reason: "the Hamiltonian is singular (an eigenvalue at 0)".into(),
                }
            })?;
        let c = if det.is_finite() && det != 0.0 {
            root(det.abs(), n2)
        } else {
            1.0
        };
        // Z ← (Z/c + c·Z⁻¹)/2, keeping |change| in Z⁻¹'s place; then the 1-norms of the change and of
        // the new Z.
        for (x, y) in z.iter_mut().zip(zinv.iter_mut()) {
            let next = (*x / c + *y * c) * 0.5;
            *y = (next - *x).abs();
            *x = next;
        }
        let (mut change, mut size, mut finite) = (0.0f64, 0.0f64, true);
        for (zj, dj) in z.chunks_exact(n2).zip(zinv.chunks_exact(n2)) {
            let (cs, ss) = zj
                .iter()
                .zip(dj)
                .fold((0.0, 0.0), |(cs, ss), (x, d)| (cs + d, ss + x.abs()));
            // Σ|next| is not finite exactly when an entry is not (or the column overflows).
            finite &= ss.is_finite();
            change = change.max(cs);
            size = size.max(ss);
        }
        if !finite {
            return Err(Error::NoStabilisingSolution {
                reason: "the sign iteration diverged".into(),
            });
        }
        let relative = change / size;
        if change <= SIGN_TOL * size {
            return Ok((DMatrix::from_vec(n2, n2, z), it));
        }
        if stop_at_floor && relative <= 1e-6 && relative >= last_change {
            return Ok((DMatrix::from_vec(n2, n2, z), it));
        }
        last_change = relative;
        // Once close, stop scaling is implicit: c → 1 as Z → sign(H).
    }
    Err(Error::NoStabilisingSolution {
        reason: "the Hamiltonian has eigenvalues on or near the imaginary axis".into(),
    })
}

/// x^(1/k) for a finite x > 0, from IEEE-exact operations only (square roots, products and quotients),
/// so the same bits natively and in the wasm: the wasm's `powf` (a port of fdlibm) differs from the
/// native libm's in the last bit for about one argument in ten, and the sign iteration's scaling then
/// changes the last bits of P and K. The scaling only speeds the iteration up, so it needs to be near
/// the root, not correctly rounded: for k = 2^j (the quarter car's 8) it is j square roots; otherwise
/// the square roots of the even part, then Newton's iteration for the odd part from the power of 2
/// nearest its root (decreasing after the first step, stopped when it no longer decreases).
fn root(x: f64, k: usize) -> f64 {
    let (mut x, mut k) = (x, k.max(1));
    while k % 2 == 0 {
        x = x.sqrt();
        k /= 2;
    }
    if k == 1 {
        return x;
    }
    let exponent = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let mut y = f64::from_bits(((1023 + exponent / k as i64) as u64) << 52);
    for it in 0..100 {
        let power = (1..k).fold(1.0, |p, _| p * y);
        let next = ((k - 1) as f64 * y + x / power) / k as f64;
        if !(next.is_finite() && next > 0.0) || (it > 0 && next >= y) {
            break;
        }
        y = next;
    }
    y
}

/// The Hamiltonian [[A, −G], [−Q, −Aᵀ]].
pub(super) fn hamiltonian(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for (j, col) in h.as_mut_slice().chunks_exact_mut(2 * n).enumerate() {
        let (top, bottom) = col.split_at_mut(n);
        if j < n {
            top.copy_from_slice(a.column(j).as_slice());
            for (x, &v) in bottom.iter_mut().zip(q.column(j).iter()) {
                *x = -v;
            }
        } else {
            for (x, &v) in top.iter_mut().zip(g.column(j - n).iter()) {
                *x = -v;
            }
            for (x, &v) in bottom.iter_mut().zip(a.row(j - n).iter()) {
                *x = -v;
            }
        }
    }
    h
}

/// P from W = sign(H): the least-squares solution of [W12; W22 + I] P = −[W11 + I; W21], symmetrised;
/// by Householder QR ([`dense::least_squares`]), or by an SVD that drops singular values up to 1e-14
/// where [W12; W22 + I] is nearly rank-deficient.
pub(super) fn p_from_sign(w: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>> {
    let m = 2 * n;
    let (w, mut l, mut r) = (
        w.as_slice(),
        w.as_slice()[m * n..].to_vec(),
        w.as_slice()[..m * n].to_vec(),
    );
    for k in 0..n {
        l[n + k + k * m] += 1.0;
        r[k + k * m] += 1.0;
    }
    r.iter_mut().for_each(|v| *v = -*v);
    let p = match with_order!(n, dense::least_squares(&mut l, &mut r)) {
        Some(p) => DMatrix::from_vec(n, n, p),
        None => {
            let lhs = DMatrix::from_fn(m, n, |i, j| {
                w[i + (n + j) * m] + if i == n + j { 1.0 } else { 0.0 }
            });
            let rhs = DMatrix::from_fn(m, n, |i, j| {
                -(w[i + j * m] + if i == j { 1.0 } else { 0.0 })
            });
            lhs.svd(true, true)
                .solve(&rhs, 1e-14)
                .map_err(|e| Error::Numerical {
                    what: "Riccati equation".into(),
                    reason: e.to_string(),
                })?
        }
    };
    Ok((&p + p.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_root_raised_to_k_is_x() {
        // powf(x, 1/k) is no reference: 1/k is rounded, an error of up to 4e-14 here.
        for k in [1, 2, 3, 5, 6, 8, 10, 14, 22] {
            for x in [
                1e-300, 3e-200, 1e-5, 0.7, 1.0, 2.0, 12345.678, 1e150, 1.7e308,
            ] {
                let y = super::root(x, k);
                let (mantissa, exponent) =
                    (y / 2f64.powi(y.log2().floor() as i32), y.log2().floor());
                // y^k = mantissa^k · 2^(k·exponent), compared with x in logarithms.
                let log2_yk = k as f64 * exponent + k as f64 * mantissa.log2();
                assert!((log2_yk - x.log2()).abs() <= 1e-12, "{x}^(1/{k}) = {y}");
            }
        }
    }
}
