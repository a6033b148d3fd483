//! nalgebra's real Schur form and balancing, run natively on a matrix of fixed size for the small
//! orders the quarter car's loops have.
//!
//! nalgebra's decompositions are generic over the dimension: on an `SMatrix` the same code (the same
//! operations in the same order, so the same bits) runs with its loops of known length and no heap
//! allocation, about twice as fast for a 4×4 or 5×5 as on a `DMatrix`. The wasm runs every order on
//! the `DMatrix` (each fixed size would add its own copy of the code to the download); the results are
//! the same bits either way, which this module's tests check against the dynamic path.

use nalgebra::{DMatrix, DVector};

/// Evaluates `$body` with `$m` bound to `$dynamic` as an `SMatrix` of its order when that order has a
/// fixed-size path (natively), else `$otherwise`.
macro_rules! fixed_or {
    ($dynamic:expr, |$m:ident| $body:expr, $otherwise:expr) => {{
        #[cfg(not(target_arch = "wasm32"))]
        macro_rules! arm {
            ($n:literal) => {{
                let $m = nalgebra::SMatrix::<f64, $n, $n>::from_column_slice($dynamic.as_slice());
                $body
            }};
        }
        #[cfg(not(target_arch = "wasm32"))]
        let value = match $dynamic.nrows() {
            4 => arm!(4),
            5 => arm!(5),
            6 => arm!(6),
            7 => arm!(7),
            8 => arm!(8),
            _ => $otherwise,
        };
        #[cfg(target_arch = "wasm32")]
        let value = $otherwise;
        value
    }};
}

/// A fixed-size matrix as a `DMatrix`.
#[cfg(not(target_arch = "wasm32"))]
fn dynamic<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> DMatrix<f64> {
    DMatrix::from_column_slice(N, N, m.as_slice())
}

/// The real Schur form m = U T Uᵀ as (U, T), by `nalgebra::Schur::try_new(m, ε, 10 000)`; `None` when
/// the iteration does not converge.
pub(crate) fn real_schur(m: DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    fixed_or!(
        m,
        |f| nalgebra::Schur::try_new(f, f64::EPSILON, 10_000)
            .map(|s| s.unpack())
            .map(|(u, t)| (dynamic(&u), dynamic(&t))),
        nalgebra::Schur::try_new(m, f64::EPSILON, 10_000).map(|s| s.unpack())
    )
}

/// `nalgebra::linalg::balancing::balance_parlett_reinsch` on `m` in place: the diagonal D of the
/// similarity D⁻¹ m D it applied.
pub(crate) fn balance(m: &mut DMatrix<f64>) -> DVector<f64> {
    fixed_or!(
        m,
        |f| {
            let mut f = f;
            let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut f);
            m.as_mut_slice().copy_from_slice(f.as_slice());
            DVector::from_column_slice(d.as_slice())
        },
        nalgebra::linalg::balancing::balance_parlett_reinsch(m)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fixed_size_paths_give_the_dynamic_paths_bits() {
        // Random matrices of every order with a fixed-size path and beside it, with entries spread over
        // many orders of magnitude (so balancing scales), against nalgebra on the `DMatrix` itself.
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 3..=9 {
            for _ in 0..20 {
                let m = DMatrix::from_fn(n, n, |_, _| next() * 10f64.powi((8.0 * next()) as i32));
                let bits = |x: &DMatrix<f64>| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                let (u, t) = real_schur(m.clone()).unwrap();
                let (du, dt) = nalgebra::Schur::try_new(m.clone(), f64::EPSILON, 10_000)
                    .unwrap()
                    .unpack();
                assert_eq!((bits(&u), bits(&t)), (bits(&du), bits(&dt)), "order {n}");
                let (mut b, mut db) = (m.clone(), m.clone());
                let d = balance(&mut b);
                let dd = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut db);
                assert_eq!(bits(&b), bits(&db), "order {n}");
                assert_eq!(d, dd, "order {n}");
            }
        }
    }
}
