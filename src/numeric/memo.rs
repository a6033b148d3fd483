//! A small memo of a pure function of matrices: the last few arguments (compared bit for bit) and the
//! values computed for them. A map of designs, a locus or a tuner solves many problems on one plant;
//! what depends only on the plant is then computed once. A slider move solves two Riccati equations
//! on two plants (the design's and the bound's augmented one), so one entry would be evicted by the
//! other on every move: [`KEPT`] entries are kept, the most recently used first.

use std::cell::RefCell;
use std::thread::LocalKey;

use nalgebra::DMatrix;

/// The last keys and values of one memoised function, the most recently used first (one per thread,
/// in a `thread_local!`).
pub type Slot<V> = RefCell<Vec<(Vec<u64>, V)>>;

/// How many arguments a [`Slot`] keeps.
pub const KEPT: usize = 4;

/// The key of a list of matrices: their shapes and the bits of their entries.
fn key(args: &[&DMatrix<f64>]) -> Vec<u64> {
    let mut k = Vec::with_capacity(args.iter().map(|m| m.len() + 2).sum());
    for m in args {
        k.push(m.nrows() as u64);
        k.push(m.ncols() as u64);
        k.extend(m.iter().map(|v| v.to_bits()));
    }
    k
}

/// `f()` for the matrices `args`, or the value kept in `slot` for a key of the same bits.
pub fn last<V: Clone + 'static>(
    slot: &'static LocalKey<Slot<V>>,
    args: &[&DMatrix<f64>],
    f: impl FnOnce() -> V,
) -> V {
    let k = key(args);
    let kept = slot.with(|s| {
        let mut s = s.borrow_mut();
        let i = s.iter().position(|(kk, _)| *kk == k)?;
        let entry = s.remove(i);
        let v = entry.1.clone();
        s.insert(0, entry);
        Some(v)
    });
    if let Some(v) = kept {
        return v;
    }
    // Not borrowed while `f` runs (it may use other slots).
    let v = f();
    slot.with(|s| {
        let mut s = s.borrow_mut();
        s.insert(0, (k, v.clone()));
        s.truncate(KEPT);
    });
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        static SLOT: Slot<f64> = const { RefCell::new(Vec::new()) };
    }

    #[test]
    fn the_same_bits_reuse_the_value_and_other_bits_recompute() {
        let calls = Cell::new(0);
        let sum = |m: &DMatrix<f64>| {
            last(&SLOT, &[m], || {
                calls.set(calls.get() + 1);
                m.sum()
            })
        };
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(sum(&a), 10.0);
        assert_eq!(sum(&a.clone()), 10.0);
        assert_eq!(calls.get(), 1);
        // −0.0 and 0.0 differ in their bits, so they are different keys.
        let b = DMatrix::from_row_slice(2, 2, &[1.0, -0.0, 3.0, 4.0]);
        let c = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 3.0, 4.0]);
        assert_eq!(sum(&b), 8.0);
        assert_eq!(sum(&c), 8.0);
        assert_eq!(calls.get(), 3);
        // A different shape with the same entries is a different key.
        let d = DMatrix::from_row_slice(1, 4, &[1.0, 2.0, 3.0, 4.0]);
        let _ = sum(&d);
        assert_eq!(calls.get(), 4);
        // Three arguments taken in turn are all kept (a, b and c are still there).
        for _ in 0..3 {
            assert_eq!(sum(&a), 10.0);
            assert_eq!(sum(&b), 8.0);
            assert_eq!(sum(&c), 8.0);
        }
        assert_eq!(calls.get(), 4);
        // A fifth argument evicts the least recently used one (d), which is then computed again.
        let e = DMatrix::from_row_slice(1, 1, &[5.0]);
        assert_eq!(sum(&e), 5.0);
        assert_eq!(calls.get(), 5);
        let _ = sum(&a);
        assert_eq!(calls.get(), 5);
        let _ = sum(&d);
        assert_eq!(calls.get(), 6);
        SLOT.with(|s| assert_eq!(s.borrow().len(), KEPT));
    }
}
