//! A counting global allocator for the no-allocation tests: it forwards to the system
//! allocator and counts allocations on the threads that asked. A test binary installs it with
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: mac_test_support::counting_allocator::CountingAllocator =
//!     mac_test_support::counting_allocator::CountingAllocator;
//! ```
//!
//! Both the switch and the count are per thread: the test harness's threads, and other tests
//! of the same binary (which run in parallel and may allocate on purpose), never reach the
//! measured thread's count. A global count once made such a test see another test's
//! deliberate allocation. Const-initialised, no destructor: safe to touch inside the allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

/// The allocator to install as the test binary's `#[global_allocator]`.
pub struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Set by the first allocation through [`CountingAllocator`]: a binary that forgot to install
/// it would otherwise count zero and pass every test.
static INSTALLED: AtomicBool = AtomicBool::new(false);

fn count_one() {
    INSTALLED.store(true, Ordering::Relaxed);
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    }
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Runs `f` and counts the allocations it makes on this thread. Panics if the binary does not
/// run on [`CountingAllocator`].
pub fn allocations_in<T>(f: impl FnOnce() -> T) -> (usize, T) {
    drop(std::hint::black_box(Box::new(0u8)));
    assert!(
        INSTALLED.load(Ordering::Relaxed),
        "CountingAllocator is not this binary's #[global_allocator]"
    );
    let before = ALLOCATIONS.with(Cell::get);
    COUNTING.with(|c| c.set(true));
    let r = f();
    COUNTING.with(|c| c.set(false));
    (ALLOCATIONS.with(Cell::get) - before, r)
}
