//! A global allocator that backs large allocations with transparent huge
//! pages.
//!
//! The dense boundary-integral matrices (tens to hundreds of megabytes) are
//! written once, right after they are allocated. From the system allocator
//! they arrive as untouched 4 KiB pages, and every first write to a page is
//! a page fault; on the virtual machines heliswim is measured on a fault
//! costs ~3 µs, more than the kernel evaluations that fill the page (the
//! base case's one solve: 30,000 faults; its HI study: 565,000). Where the
//! kernel offers transparent huge pages only on request
//! (`/sys/kernel/mm/transparent_hugepage/enabled` = `madvise`, the common
//! default), an allocation of [`LARGE`] bytes or more is mapped here on its
//! own, aligned to 2 MiB and marked `MADV_HUGEPAGE`, so one fault maps
//! 2 MiB; everything smaller goes to the system allocator. A fresh mapping
//! is zero, so a zeroed large allocation costs no pass over the memory.
//!
//! No crate does just this in Rust (mimalloc's large-page option is a C
//! library); it is a few system calls through `libc`. Off Linux the type
//! is the system allocator.
//!
//! Binaries opt in (the CLI, the benchmarks, the Python extension):
//!
//! ```text
//! #[global_allocator]
//! static ALLOC: heliswim::alloc::HugePages = heliswim::alloc::HugePages;
//! ```

use std::alloc::{GlobalAlloc, Layout, System};

/// Allocations of this many bytes or more are mapped with huge pages
/// (16 MiB: rounding up to whole huge pages adds at most 1/8; the dense
/// matrices, their single-precision copies and the stepper's blocks are
/// above, the H-matrix's blocks and the Schwarz factors below. From 4 MiB
/// the E. coli minicell in its channel peaked at 379 MB instead of 367 MB,
/// no faster).
pub const LARGE: usize = 16 << 20;

/// Size of a transparent huge page on x86-64 and aarch64 Linux.
#[cfg(target_os = "linux")]
const HUGE: usize = 2 << 20;

/// The global allocator of heliswim's binaries (see the module docs).
#[derive(Debug, Clone, Copy, Default)]
pub struct HugePages;

/// Whether a layout takes the huge-page path (its alignment must be one a
/// 2 MiB-aligned mapping provides).
#[cfg(target_os = "linux")]
fn large(layout: &Layout) -> bool {
    layout.size() >= LARGE && layout.align() <= HUGE
}

/// The mapping's length: the size rounded up to whole huge pages.
#[cfg(target_os = "linux")]
fn mapped_len(size: usize) -> Option<usize> {
    size.checked_add(HUGE - 1).map(|s| s & !(HUGE - 1))
}

/// Map `len` bytes (a multiple of [`HUGE`]) aligned to [`HUGE`], marked for
/// huge pages; null on failure.
///
/// # Safety
/// `len` must be a non-zero multiple of [`HUGE`].
#[cfg(target_os = "linux")]
unsafe fn map_huge(len: usize) -> *mut u8 {
    let Some(over) = len.checked_add(HUGE) else {
        return std::ptr::null_mut();
    };
    // SAFETY: an anonymous private mapping with no address hint.
    let p = unsafe {
        libc::mmap(
            std::ptr::null_mut(),
            over,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
            -1,
            0,
        )
    };
    if p == libc::MAP_FAILED {
        return std::ptr::null_mut();
    }
    let base = p as usize;
    let start = (base + HUGE - 1) & !(HUGE - 1);
    let (head, tail) = (start - base, over - (start - base) - len);
    // SAFETY: the trimmed ranges lie inside the mapping just made, and
    // nothing refers to them.
    unsafe {
        if head > 0 {
            libc::munmap(p, head);
        }
        if tail > 0 {
            libc::munmap((start + len) as *mut libc::c_void, tail);
        }
        // Advice only: without huge pages the mapping still works.
        libc::madvise(start as *mut libc::c_void, len, libc::MADV_HUGEPAGE);
    }
    start as *mut u8
}

// SAFETY: small layouts are the system allocator's; large ones are whole
// private mappings of `mapped_len(size)` bytes, aligned to 2 MiB (≥ the
// layout's alignment), unmapped exactly once by `dealloc` with the same
// layout.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        #[cfg(target_os = "linux")]
        if large(&layout) {
            return match mapped_len(layout.size()) {
                // SAFETY: a non-zero multiple of HUGE.
                Some(len) => unsafe { map_huge(len) },
                None => std::ptr::null_mut(),
            };
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // A fresh anonymous mapping is zero-filled by the kernel.
        #[cfg(target_os = "linux")]
        if large(&layout) {
            // SAFETY: as `alloc`.
            return unsafe { self.alloc(layout) };
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        #[cfg(target_os = "linux")]
        if large(&layout) {
            if let Some(len) = mapped_len(layout.size()) {
                // SAFETY: `ptr` is the start of a mapping of `len` bytes made
                // by `alloc` for this layout.
                unsafe {
                    libc::munmap(ptr as *mut libc::c_void, len);
                }
            }
            return;
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        #[cfg(target_os = "linux")]
        {
            // SAFETY: the caller guarantees a valid layout for `new_size`.
            let new = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
            if large(&layout) || large(&new) {
                // Between the two paths, or within the mapped one: copy.
                // SAFETY: `new` is a valid layout; both blocks are live for
                // the copied length.
                unsafe {
                    let p = self.alloc(new);
                    if !p.is_null() {
                        std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                        self.dealloc(ptr, layout);
                    }
                    return p;
                }
            }
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_blocks_are_aligned_zeroed_and_keep_their_contents() {
        let a = HugePages;
        unsafe {
            // Zeroed and aligned to the huge page.
            let l = Layout::from_size_align(LARGE + 12_345, 64).unwrap();
            let p = a.alloc_zeroed(l);
            assert!(!p.is_null());
            #[cfg(target_os = "linux")]
            assert_eq!(p as usize % HUGE, 0);
            let s = std::slice::from_raw_parts_mut(p, l.size());
            assert!(s.iter().all(|&b| b == 0));
            for (i, b) in s.iter_mut().enumerate() {
                *b = (i % 251) as u8;
            }
            // Grown within the large path, shrunk back to the system's, then
            // grown across again: the contents follow every move.
            let p = a.realloc(p, l, 3 * LARGE);
            let l = Layout::from_size_align(3 * LARGE, 64).unwrap();
            let s = std::slice::from_raw_parts(p, LARGE + 12_345);
            assert!(s.iter().enumerate().all(|(i, &b)| b == (i % 251) as u8));
            let p = a.realloc(p, l, 1000);
            let l = Layout::from_size_align(1000, 64).unwrap();
            let s = std::slice::from_raw_parts(p, 1000);
            assert!(s.iter().enumerate().all(|(i, &b)| b == (i % 251) as u8));
            let p = a.realloc(p, l, LARGE);
            let s = std::slice::from_raw_parts(p, 1000);
            assert!(s.iter().enumerate().all(|(i, &b)| b == (i % 251) as u8));
            a.dealloc(p, Layout::from_size_align(LARGE, 64).unwrap());
            // Small blocks are the system allocator's.
            let l = Layout::from_size_align(4096, 8).unwrap();
            let p = a.alloc_zeroed(l);
            assert!(std::slice::from_raw_parts(p, 4096).iter().all(|&b| b == 0));
            a.dealloc(p, l);
        }
    }

    #[test]
    fn an_impossible_size_is_refused_with_null() {
        let a = HugePages;
        let l = Layout::from_size_align(isize::MAX as usize - 4096, 8).unwrap();
        let p = unsafe { a.alloc(l) };
        assert!(p.is_null());
    }
}
