//! Linear algebra with no model in it: nothing here knows a car, a scenario or a page. One method a
//! module, as nalgebra's `linalg/` has one decomposition a module.

pub mod dare;
pub mod decimal;
pub mod discretise;
pub mod eigen;
pub mod expm;
pub mod memo;
pub mod nelder_mead;
pub mod riccati;
pub mod rng;
pub(crate) mod schur;
pub mod sylvester;
pub mod zeros;

use nalgebra::DMatrix;

/// Sorts `v` stably by `cmp` (insertion sort). The lists the page sorts are short or nearly sorted
/// (poles, ticks, modes, link pairs, a frequency grid with a few points added), and one small routine
/// per element type keeps the wasm small: each `sort_by` call site instantiates several kilobytes of
/// the standard library's driftsort.
pub fn sort_by<T>(v: &mut [T], mut cmp: impl FnMut(&T, &T) -> std::cmp::Ordering) {
    for k in 1..v.len() {
        let mut j = k;
        while j > 0 && cmp(&v[j], &v[j - 1]).is_lt() {
            v.swap(j, j - 1);
            j -= 1;
        }
    }
}

/// 10^x. The page's wasm takes libm's `pow`, which it carries anyway, rather than the second copy of
/// the same code that `f64::powf` links there (compiler_builtins' port of the same library): the same
/// bits (BENCHMARKS.md, "Fourteenth pass"), about 1.3 KB less. Natively the platform's `powf`, as
/// before.
#[inline]
pub fn pow10(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        libm::pow(10.0, x)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        10f64.powf(x)
    }
}

/// √(a² + b²) without undue overflow: in the page's wasm libm's `hypot` (which num-complex's norm
/// links there anyway), natively the platform's, as [`pow10`] does for `powf`.
#[inline]
pub fn hypot(a: f64, b: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        libm::hypot(a, b)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        a.hypot(b)
    }
}

/// True when every entry is finite.
pub(crate) fn all_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}
