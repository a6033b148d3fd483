//! Linear algebra with no model in it: nothing here knows a car, a scenario or a page. One method a
//! module, as nalgebra's `linalg/` has one decomposition a module.

pub mod dare;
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

/// True when every entry is finite.
pub(crate) fn all_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}
