//! The matrix exponential by scaling and squaring with Padé approximants, the algorithm of Al-Mohy and
//! Higham, "A new scaling and squaring algorithm for the matrix exponential", SIAM J. Matrix Anal.
//! Appl. 31 (2009), Algorithm 3.1 (the one SciPy's `expm` implements). The degree m ∈ {3, 5, 7, 9, 13}
//! and the scaling 2⁻ˢ are chosen from d_k = ‖A^k‖₁^(1/k) (computed exactly: our matrices are small),
//! not from ‖A‖₁ alone, which avoids the overscaling that costs accuracy on stiff, non-normal
//! matrices (a PID loop with poles at −10⁴ rad/s); ℓ(A, m) adds the squarings that the backward-error
//! bound of the Padé approximant needs. Only +, ×, one LU solve and exact powers of two: the same bits
//! on every platform.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// θ_m of Al-Mohy and Higham (2009), Table 3.1, for m = 3, 5, 7, 9, and θ₁₃ = 4.25 of Algorithm 3.1.
const THETA: [f64; 5] = [
    1.495_585_217_958_292e-2,
    2.539_398_330_063_23e-1,
    9.504_178_996_162_932e-1,
    2.097_847_961_257_068,
    4.25,
];

/// 1/|c_{2m+1}| = (2m)!(2m+1)!/(m!)², the leading coefficient of the Padé approximant's error series.
fn inverse_c(m: usize) -> f64 {
    match m {
        3 => 100_800.0,
        5 => 10_059_033_600.0,
        7 => 4_487_938_430_976_000.0,
        9 => 5_914_384_781_877_411_840_000.0,
        _ => 113_250_775_606_021_113_483_283_660_800_000_000.0,
    }
}

/// ℓ(A, m) = max(⌈log₂(α/u)/(2m)⌉, 0), α = |c_{2m+1}|·‖|A|^{2m+1}‖₁/‖A‖₁, u = 2⁻⁵³: the extra
/// squarings the backward-error bound needs. ‖|A|^{2m+1}‖₁ is exact: the largest entry of 1ᵀ|A|^{2m+1}.
fn ell(a: &DMatrix<f64>, m: usize) -> i32 {
    let norm = norm1(a);
    if norm == 0.0 {
        return 0;
    }
    let abs = a.map(f64::abs);
    let mut row = nalgebra::RowDVector::<f64>::from_element(a.nrows(), 1.0);
    for _ in 0..(2 * m + 1) {
        row = &row * &abs;
    }
    let power_norm = row.iter().fold(0.0f64, |acc, v| acc.max(*v));
    let alpha = power_norm / (norm * inverse_c(m));
    let unit_roundoff = f64::EPSILON / 2.0;
    if !(alpha.is_finite() && alpha > 0.0) {
        return 0;
    }
    let v = libm::ceil(libm::log2(alpha / unit_roundoff) / (2 * m) as f64);
    if v > 0.0 {
        v as i32
    } else {
        0
    }
}

/// The coefficients b_0 … b_m of the [m/m] Padé approximant of eˣ.
fn pade(m: usize) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[
            17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
        ],
        9 => &[
            17643225600.0,
            8821612800.0,
            2075673600.0,
            302702400.0,
            30270240.0,
            2162160.0,
            110880.0,
            3960.0,
            90.0,
            1.0,
        ],
        _ => &[
            64764752532480000.0,
            32382376266240000.0,
            7771770303897600.0,
            1187353796428800.0,
            129060195264000.0,
            10559470521600.0,
            670442572800.0,
            33522128640.0,
            1323241920.0,
            40840800.0,
            960960.0,
            16380.0,
            182.0,
            1.0,
        ],
    }
}

fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// e^A for a square matrix with finite entries.
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if !a.is_square() || !a.iter().all(|v| v.is_finite()) {
        return Err(Error::Numerical {
            what: "matrix exponential".into(),
            reason: "the matrix is not square or has non-finite entries".into(),
        });
    }
    let id = DMatrix::<f64>::identity(n, n);
    let a2 = a * a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let d = |p: &DMatrix<f64>, k: f64| libm::pow(norm1(p), 1.0 / k);
    let (d4, d6) = (d(&a4, 4.0), d(&a6, 6.0));
    let eta1 = d4.max(d6);
    let (m, s) = if eta1 <= THETA[0] && ell(a, 3) == 0 {
        (3, 0)
    } else if eta1 <= THETA[1] && ell(a, 5) == 0 {
        (5, 0)
    } else {
        // A⁸ only where the degrees 3 and 5 do not do (as SciPy).
        let d8 = d(&(&a4 * &a4), 8.0);
        let eta3 = d6.max(d8);
        if eta3 <= THETA[2] && ell(a, 7) == 0 {
            (7, 0)
        } else if eta3 <= THETA[3] && ell(a, 9) == 0 {
            (9, 0)
        } else {
            let d10 = d(&(&a4 * &a6), 10.0);
            let eta5 = eta3.min(d8.max(d10));
            let mut s = if eta5 > 0.0 {
                (libm::ceil(libm::log2(eta5 / THETA[4])) as i32).max(0)
            } else {
                0
            };
            s += ell(&(a * libm::scalbn(1.0, -s)), 13);
            (13, s)
        }
    };
    // Scaling by 2⁻ˢ is exact, so the scaled powers are the powers scaled.
    let scale = |p: &DMatrix<f64>, k: i32| p * libm::scalbn(1.0, -s * k);
    let (a, a2, a4, a6) = (scale(a, 1), scale(&a2, 2), scale(&a4, 4), scale(&a6, 6));
    let b = pade(m);
    let (u, v) = if m < 13 {
        // U = A·Σ b_{2k+1} A^{2k}, V = Σ b_{2k} A^{2k}.
        let mut odd = &id * b[1];
        let mut even = &id * b[0];
        let mut p = id.clone();
        for k in 1..=m / 2 {
            p = &p * &a2;
            odd += &p * b[2 * k + 1];
            even += &p * b[2 * k];
        }
        (&a * odd, even)
    } else {
        let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9])
            + &a6 * b[7]
            + &a4 * b[5]
            + &a2 * b[3]
            + &id * b[1];
        let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8])
            + &a6 * b[6]
            + &a4 * b[4]
            + &a2 * b[2]
            + &id * b[0];
        (&a * u_inner, v)
    };
    let mut r = (&v - &u)
        .lu()
        .solve(&(&v + &u))
        .ok_or_else(|| Error::Numerical {
            what: "matrix exponential".into(),
            reason: "the Padé denominator is singular".into(),
        })?;
    for _ in 0..s {
        r = &r * &r;
    }
    // An overflow shows as non-finite entries; the caller names what it was computing.
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_and_decay_match_their_closed_forms() {
        // e^{[[a, w], [−w, a]]} = e^a·[[cos w, sin w], [−sin w, cos w]], at every scaling.
        for (a, w) in [
            (-0.001, 0.002),
            (-0.3, 0.7),
            (-2.0, 3.0),
            (-40.0, 90.0),
            (1.5, 250.0),
        ] {
            let m = DMatrix::from_row_slice(2, 2, &[a, w, -w, a]);
            let e = expm(&m).unwrap();
            let (c, s, g) = (libm::cos(w), libm::sin(w), libm::exp(a));
            let want = [g * c, g * s, -g * s, g * c];
            let got = [e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]];
            for (x, y) in got.iter().zip(want) {
                // Relative to the matrix's size: conditioning of squaring is ‖A‖-dependent.
                assert!(
                    (x - y).abs() <= 1e-13 * g * (1.0 + (a * a + w * w).sqrt()),
                    "{a} {w}: {x} vs {y}"
                );
            }
        }
    }

    #[test]
    fn a_nilpotent_block_is_exact() {
        // e^{[[0, t], [0, 0]]} = [[1, t], [0, 1]].
        let m = DMatrix::from_row_slice(2, 2, &[0.0, 0.37, 0.0, 0.0]);
        let e = expm(&m).unwrap();
        assert_eq!(e[(0, 1)], 0.37);
        assert_eq!(e[(0, 0)], 1.0);
        assert_eq!(e[(1, 0)], 0.0);
    }

    #[test]
    fn zero_is_the_identity_and_nan_is_an_error() {
        assert_eq!(
            expm(&DMatrix::zeros(3, 3)).unwrap(),
            DMatrix::identity(3, 3)
        );
        assert!(expm(&DMatrix::from_element(2, 2, f64::NAN)).is_err());
    }
}
