//! fmi2DoStep, fmi2GetReal and fmi2SetReal do not allocate on the normal path (the shared
//! counting allocator, per thread; own test binary, since the allocator is the process's).

mod common;

use common::toy::*;
use common::{Fmu, Toy};
use fmi2::{abi, Status};

use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn hot_path_does_not_allocate() {
    let f = Fmu::new("noalloc");
    f.init(0.0);
    let vrs = [VR_Y, VR_U, VR_RATE];
    let mut out = [0.0; 3];
    let set_vrs = [VR_U, VR_RATE];
    let set_vals = [0.3, 0.6];
    let mut t = 0.0;
    let (allocations, ()) = allocations_in(|| {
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
    assert_eq!(allocations_in(|| drop(vec![1u8; 16])).0, 1);
    assert!(out[0] != 0.0);
}
