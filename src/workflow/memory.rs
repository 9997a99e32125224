//! Heap accounting per thread, so the run record can show each step's peak memory.
//!
//! A step runs on one scheduler thread; this allocator counts the bytes that thread holds and
//! the high-water mark since the step started. Allocations a step makes on *other* threads
//! (its own inner `par_iter`) are not attributed to it: the figure is a lower bound, which the
//! report says. A global allocator is the only way to see every allocation without a profiler.

use std::alloc::{GlobalAlloc, Layout};

use mimalloc::MiMalloc;
use std::cell::Cell;

/// mimalloc plus per-thread byte counters. mimalloc rather than the system allocator: the
/// engine allocates many small strings and maps (a 100,000-step plan: glibc's malloc and free
/// were a third of the time, and dropping the plan 0.15 s of it; with mimalloc 0.03 s).
pub struct TrackingAllocator;

const INNER: MiMalloc = MiMalloc;

thread_local! {
    static CURRENT: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn account(delta: isize) {
    // `try_with`: during thread teardown the thread-locals may be gone; then we just don't count.
    let _ = CURRENT.try_with(|c| {
        let now = c.get() + delta;
        c.set(now);
        let _ = PEAK.try_with(|p| {
            if now > p.get() {
                p.set(now)
            }
        });
    });
}

// SAFETY: defers every allocation to mimalloc unchanged; only counts sizes.
unsafe impl GlobalAlloc for TrackingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { INNER.alloc(layout) };
        if !p.is_null() {
            account(layout.size() as isize);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { INNER.alloc_zeroed(layout) };
        if !p.is_null() {
            account(layout.size() as isize);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { INNER.dealloc(ptr, layout) };
        account(-(layout.size() as isize));
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { INNER.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            account(new_size as isize - layout.size() as isize);
        }
        p
    }
}

/// Start measuring this thread's peak from its current holding.
pub fn reset_peak() -> isize {
    let now = CURRENT.with(|c| c.get());
    PEAK.with(|p| p.set(now));
    now
}

/// Bytes above `baseline` at this thread's high-water mark since [`reset_peak`].
pub fn peak_since(baseline: isize) -> u64 {
    let peak = PEAK.with(|p| p.get());
    (peak - baseline).max(0) as u64
}
