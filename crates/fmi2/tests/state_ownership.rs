//! FMU states belong to their instance: fmi2FreeInstance frees those the importer never freed
//! (FMI 2.0: it frees all memory the FMU allocated). Own test binary: it counts
//! the live heap bytes of the whole process, so it holds exactly one test.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use common::{Fmu, Toy};
use fmi2::{abi, Status};

struct Counting;
static LIVE_BYTES: AtomicIsize = AtomicIsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(l.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE_BYTES.fetch_sub(l.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const STATES: usize = 2000;

/// An instance that hands out `STATES` states (half from fmi2GetFMUstate, half from
/// fmi2DeSerializeFMUstate), frees one of them, and is freed with the rest still out.
fn instance_leaving_states_behind() {
    let f = Fmu::new("states");
    f.init(0.0);
    f.run(0.0, 0.01, 3);
    let first = f.get_state();
    let bytes = f.serialize(first);
    let mut handles = vec![first];
    for k in 1..STATES {
        let s = if k % 2 == 0 {
            f.get_state()
        } else {
            f.deserialize(&bytes).expect("deserialize")
        };
        handles.push(s);
    }
    let mut distinct = handles.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), STATES, "each call hands out a new state");
    let live = unsafe { abi::instance::<Toy>(f.c) }.unwrap().live_states();
    assert_eq!(live, STATES);
    f.free_state(handles[7]);
    assert_eq!(
        unsafe { abi::instance::<Toy>(f.c) }.unwrap().live_states(),
        STATES - 1
    );
    // Freeing it again is refused: it is no longer a state of this instance.
    let mut stale = handles[7];
    assert_eq!(
        unsafe { abi::free_fmu_state::<Toy>(f.c, &mut stale) },
        Status::Error
    );
    f.assert_logged(Status::Error, "not an FMU state of this FMU instance");
    // The other states still work until the instance goes.
    assert_eq!(f.set_state(handles[STATES - 1]), Status::Ok);
    drop(handles);
    // `f` is dropped here: fmi2FreeInstance with STATES - 1 states never freed.
}

#[test]
fn free_instance_frees_the_states_the_importer_did_not_free() {
    // Warm-up: one-time allocations of the test harness and the logger are made here.
    instance_leaving_states_behind();
    let before = LIVE_BYTES.load(Ordering::Relaxed);
    instance_leaving_states_behind();
    let after = LIVE_BYTES.load(Ordering::Relaxed);
    // Each left-behind state holds at least a Toy (> 64 bytes): a leak would be > 100 kB.
    let growth = after - before;
    assert!(
        growth.abs() < 4096,
        "live heap changed by {growth} bytes over an instance freed with {} states out",
        STATES - 1
    );
}
