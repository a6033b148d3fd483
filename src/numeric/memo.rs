//! A one-entry memo of a pure function of matrices: the last arguments (compared bit for bit) and the
//! value computed for them. A map of designs, a locus or a tuner solves many problems on one plant;
//! what depends only on the plant is then computed once.

use std::cell::RefCell;
use std::thread::LocalKey;

use nalgebra::DMatrix;

/// The last key and value of one memoised function (one per thread, in a `thread_local!`).
pub type Slot<V> = RefCell<Option<(Vec<u64>, V)>>;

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

/// `f()` for the matrices `args`, or the value kept in `slot` when its key is the same bits.
pub fn last<V: Clone + 'static>(
    slot: &'static LocalKey<Slot<V>>,
    args: &[&DMatrix<f64>],
    f: impl FnOnce() -> V,
) -> V {
    let k = key(args);
    let kept = slot.with(|s| {
        s.borrow()
            .as_ref()
            .filter(|(kk, _)| *kk == k)
            .map(|(_, v)| v.clone())
    });
    if let Some(v) = kept {
        return v;
    }
    let v = f();
    slot.with(|s| *s.borrow_mut() = Some((k, v.clone())));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        static SLOT: Slot<f64> = const { RefCell::new(None) };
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
    }
}
