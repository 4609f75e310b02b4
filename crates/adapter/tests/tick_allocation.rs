//! A period of the loop (`FlightLoop::tick`: read → envelope → safety → controller → write →
//! log) never touches the heap, against the in-process vehicle and over MAVLink/UDP (counting
//! global allocator, per thread: the log writer and the simulated vehicle's thread allocate on
//! their own threads as they like).

mod common;

use common::*;
use mac_adapter::config::{Clocking, VehicleKind};
use mac_adapter::mavlink_vehicle::MavlinkVehicle;
use mac_adapter::pacing::{Lockstep, Pacer};
use mac_adapter::rt_loop::FlightLoop;
use mac_adapter::vehicle::Vehicle;
use mac_adapter::AdapterConfig;
use mac_adapter_sim::sim_vehicle::SimVehicle;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::AtomicBool;

struct Counting;

thread_local! {
    /// Const-initialised, no destructor: safe to touch inside the allocator.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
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

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Ticks `periods` times (arming, then flying the square) and counts this thread's allocations.
fn allocations_in_ticks<V: Vehicle>(cfg: &AdapterConfig, vehicle: V, periods: u64) -> usize {
    let rearm = AtomicBool::new(false);
    let mut fl = FlightLoop::new(cfg, vehicle, &rearm, true).unwrap();
    fl.activate().unwrap();
    let mut pacer = Lockstep::new(cfg.clock.lockstep_timeout_s);
    let mut tick = |k| {
        let lateness = pacer.next_period();
        fl.tick(k, lateness, &pacer).unwrap();
    };
    // The first period may set up lazily (thread-locals of the I/O paths).
    tick(0);
    let before = ALLOCATIONS.with(Cell::get);
    COUNTING.with(|c| c.set(true));
    for k in 1..periods {
        tick(k);
    }
    COUNTING.with(|c| c.set(false));
    ALLOCATIONS.with(Cell::get) - before
}

fn config(name: &str) -> (AdapterConfig, std::path::PathBuf) {
    let dir = temp_dir(name);
    let c = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    (c, dir)
}

#[test]
fn a_tick_against_the_in_process_vehicle_does_not_allocate() {
    let (mut c, dir) = config("alloc-sim");
    c.vehicle.kind = VehicleKind::Simulation;
    let v = SimVehicle::new(&c.vehicle.simulation, c.sample_period());
    // 2 s: waiting, arming, and 1.9 s of flight.
    assert_eq!(allocations_in_ticks(&c, v, 4000), 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_tick_over_mavlink_does_not_allocate() {
    let (mut c, dir) = config("alloc-mavlink");
    let sim = RunningSim::start(&sim_config(Clocking::Lockstep));
    c.vehicle.mavlink.remote = sim.addr;
    let v = MavlinkVehicle::new(&c.vehicle.mavlink);
    assert_eq!(allocations_in_ticks(&c, v, 4000), 0);
    let status = sim.finish().1;
    assert!(status.armed, "the vehicle never armed: {status:?}");
    std::fs::remove_dir_all(&dir).ok();
}
