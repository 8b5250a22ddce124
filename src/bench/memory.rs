//! Peak heap memory per benchmark run: a counting global allocator that keeps,
//! per thread, the bytes allocated and the peak since the last reset. Each run
//! executes on one thread, so the thread's peak is the run's.
//!
//! The `rearrange` binary installs it with `#[global_allocator]` (as
//! `bench::CountingAllocator`); elsewhere the counters stay at zero and the
//! rows' peak memory is left empty.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

/// The counting allocator (a thin wrapper around the system allocator).
pub struct Counting;

static INSTALLED: AtomicBool = AtomicBool::new(false);

thread_local! {
    static CURRENT: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn account(delta: isize) {
    let _ = CURRENT.try_with(|c| {
        let now = c.get() + delta;
        c.set(now);
        let _ = PEAK.try_with(|p| {
            if now > p.get() {
                p.set(now);
            }
        });
    });
}

// SAFETY: every call is forwarded unchanged to the system allocator; the
// bookkeeping only touches const-initialised thread-locals, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        INSTALLED.store(true, Ordering::Relaxed);
        account(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        account(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        account(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Starts a new measurement on this thread.
pub fn reset() {
    let now = CURRENT.with(|c| c.get());
    PEAK.with(|p| p.set(now));
}

/// Peak bytes above the level at the last [`reset`] on this thread, if the
/// counting allocator is installed.
pub fn peak_bytes(baseline: isize) -> Option<usize> {
    INSTALLED
        .load(Ordering::Relaxed)
        .then(|| PEAK.with(|p| (p.get() - baseline).max(0) as usize))
}

/// Bytes currently counted on this thread (the baseline for [`peak_bytes`]).
pub fn current() -> isize {
    CURRENT.with(|c| c.get())
}
