//! fmi2DoStep, fmi2GetReal and fmi2SetReal do not allocate on the normal path.
//! (Own test binary: the counting allocator is global to the process, so this
//! file holds exactly one test.)

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::toy::*;
use common::{Fmu, Toy};
use fmi2::{abi, Status};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the measured thread counts: the test harness's own threads allocate as they like
    /// (that made this test fail now and then). Const-initialised, no destructor: safe to read
    /// inside the allocator.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn counting() -> bool {
    COUNTING.try_with(|c| c.get()).unwrap_or(false)
}

/// Counts the allocations `f` makes on this thread.
fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if counting() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_path_does_not_allocate() {
    let f = Fmu::new("noalloc");
    f.init(0.0);
    let vrs = [VR_Y, VR_U, VR_RATE];
    let mut out = [0.0; 3];
    let set_vrs = [VR_U, VR_RATE];
    let set_vals = [0.3, 0.6];
    let mut t = 0.0;
    let allocations = allocations_in(|| {
        for _ in 0..1000 {
            unsafe {
                assert_eq!(
                    abi::set_real::<Toy>(f.c, set_vrs.as_ptr(), 2, set_vals.as_ptr()),
                    Status::Ok
                );
                assert_eq!(abi::do_step::<Toy>(f.c, t, 0.001, 0), Status::Ok);
                assert_eq!(
                    abi::get_real::<Toy>(f.c, vrs.as_ptr(), 3, out.as_mut_ptr()),
                    Status::Ok
                );
            }
            t += 0.001;
        }
    });
    assert_eq!(allocations, 0, "allocations on the hot path");
    // The counter works: an allocation on this thread is seen.
    assert_eq!(allocations_in(|| drop(vec![1u8; 16])), 1);
    assert!(out[0] != 0.0);
}
