//! A growable buffer of `f64` whose large allocations are advised for transparent huge pages
//! (Linux): a run without traces writes a long run's tyre deflection once, and the first touch of
//! each fresh 4 KiB page costs a fault of about 3 µs on this guest, while one 2 MiB page is one
//! fault that zeroes it all (about a quarter of the cost for 117 pages' worth). Where the kernel has
//! no huge page to give, or another system has no such advice, the pages fault in as before.

use std::alloc::{alloc, dealloc, handle_alloc_error, Layout};
use std::ptr::NonNull;

/// Allocations of at least this many bytes (80 pages of 4 KiB, about the break-even of 80 faults
/// against zeroing one 2 MiB page here) are 2 MiB-aligned and advised for huge pages.
const HUGE_FROM: usize = 80 << 12;
const HUGE_PAGE: usize = 1 << 21;

/// `len` values in room for `cap` (see the module docs).
pub(crate) struct Buffer {
    ptr: NonNull<f64>,
    cap: usize,
    len: usize,
    /// The allocation's layout; `None` for no allocation.
    layout: Option<Layout>,
}

impl Buffer {
    /// Empties the buffer and makes room for `n` values, keeping the allocation when it has that
    /// room. The room's values are unspecified until written.
    pub(crate) fn clear_with_room(&mut self, n: usize) {
        self.len = 0;
        if n <= self.cap {
            return;
        }
        self.free();
        let bytes = n
            .checked_mul(std::mem::size_of::<f64>())
            .expect("a buffer's size");
        let layout = match bytes >= HUGE_FROM {
            true => {
                let size = bytes
                    .checked_next_multiple_of(HUGE_PAGE)
                    .expect("a buffer's size");
                Layout::from_size_align(size, HUGE_PAGE)
            }
            false => Layout::array::<f64>(n),
        }
        .expect("a buffer's layout");
        // SAFETY: the layout's size is not zero (n > cap ≥ 0, and the rounding is checked).
        let ptr = unsafe { alloc(layout) };
        let Some(ptr) = NonNull::new(ptr.cast::<f64>()) else {
            handle_alloc_error(layout);
        };
        if layout.align() == HUGE_PAGE {
            advise_huge(ptr.as_ptr().cast(), layout.size());
        }
        self.ptr = ptr;
        self.cap = layout.size() / std::mem::size_of::<f64>();
        self.layout = Some(layout);
    }

    /// The start of the room.
    pub(crate) fn as_mut_ptr(&mut self) -> *mut f64 {
        self.ptr.as_ptr()
    }

    /// Safety: the first `len` values of the room must have been written, and `len` must be at
    /// most the room asked for.
    pub(crate) unsafe fn set_len(&mut self, len: usize) {
        debug_assert!(len <= self.cap);
        self.len = len;
    }

    fn free(&mut self) {
        if let Some(layout) = self.layout.take() {
            // SAFETY: allocated by `clear_with_room` with this layout.
            unsafe { dealloc(self.ptr.as_ptr().cast(), layout) };
        }
        self.ptr = NonNull::dangling();
        self.cap = 0;
        self.len = 0;
    }
}

/// Advises the kernel to back `[ptr, ptr + size)` (2 MiB-aligned) with huge pages. Advice only:
/// its failure changes nothing.
fn advise_huge(ptr: *mut std::ffi::c_void, size: usize) {
    #[cfg(target_os = "linux")]
    {
        extern "C" {
            fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
        }
        const MADV_HUGEPAGE: i32 = 14;
        // SAFETY: the range is one allocation of ours; the advice changes no contents.
        unsafe { madvise(ptr, size, MADV_HUGEPAGE) };
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (ptr, size);
}

impl Default for Buffer {
    fn default() -> Self {
        Buffer {
            ptr: NonNull::dangling(),
            cap: 0,
            len: 0,
            layout: None,
        }
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        self.free();
    }
}

impl std::ops::Deref for Buffer {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        // SAFETY: `len` values are written (`set_len`'s contract), in an allocation or dangling
        // and empty.
        unsafe { std::slice::from_raw_parts(self.ptr.as_ptr(), self.len) }
    }
}

impl Clone for Buffer {
    fn clone(&self) -> Self {
        let mut copy = Buffer::default();
        copy.clear_with_room(self.len);
        // SAFETY: room for `len` values, all written here.
        unsafe {
            std::ptr::copy_nonoverlapping(self.ptr.as_ptr(), copy.as_mut_ptr(), self.len);
            copy.set_len(self.len);
        }
        copy
    }
}

impl std::fmt::Debug for Buffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self[..].fmt(f)
    }
}

// SAFETY: the buffer owns its values, as a `Vec<f64>` does.
unsafe impl Send for Buffer {}
// SAFETY: as above; `&Buffer` gives only `&[f64]`.
unsafe impl Sync for Buffer {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_keeps_what_is_written_small_or_huge_and_grows() {
        let mut b = Buffer::default();
        assert!(b.is_empty());
        for n in [0, 1, 3, 40_000, HUGE_FROM / 8 + 1, 10, 70_001, 300_000, 5] {
            b.clear_with_room(n);
            let p = b.as_mut_ptr();
            if n * 8 >= HUGE_FROM {
                assert_eq!(p as usize % HUGE_PAGE, 0, "{n}");
            }
            for k in 0..n {
                // SAFETY: room for n values.
                unsafe { p.add(k).write(k as f64 * 0.5) };
            }
            // SAFETY: n values written.
            unsafe { b.set_len(n) };
            assert_eq!(b.len(), n);
            assert!(b.iter().enumerate().all(|(k, v)| *v == k as f64 * 0.5));
            let c = b.clone();
            assert_eq!(&c[..], &b[..]);
            assert_eq!(format!("{c:?}"), format!("{:?}", &b[..]));
        }
    }
}
