//! A period of the loop (`FlightLoop::tick`: read → envelope → safety → controller → write →
//! log) never touches the heap, against the in-process vehicle and over MAVLink/UDP (counting
//! global allocator, per thread: the log writer and the simulated vehicle's thread allocate on
//! their own threads as they like).

use mac_adapter::flight_loop::pacing::{Lockstep, Pacer};
use mac_adapter::flight_loop::FlightLoop;
use mac_adapter::AdapterConfig;
use mac_adapter_core::config::{Clocking, VehicleKind};
use mac_adapter_core::vehicle::Vehicle;
use mac_adapter_sim::config::SimPhysics;
use mac_adapter_sim::sim_vehicle::SimVehicle;
use mac_test_support::adapter::*;
use std::sync::atomic::AtomicBool;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// Ticks `periods` times (arming, then flying the square) and counts this thread's allocations.
fn allocations_in_ticks<V: Vehicle>(cfg: &AdapterConfig, vehicle: V, periods: u64) -> usize {
    let rearm = AtomicBool::new(false);
    let mut fl = FlightLoop::new(cfg.validate().unwrap(), vehicle, &rearm, true).unwrap();
    fl.activate().unwrap();
    let mut pacer = Lockstep::new(cfg.loop_timing.lockstep_timeout_s);
    let mut tick = |k| {
        let lateness = pacer.next_period();
        fl.tick(k, lateness, &pacer).unwrap();
    };
    // The first period may set up lazily (thread-locals of the I/O paths).
    tick(0);
    allocations_in(|| (1..periods).for_each(&mut tick)).0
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
    let v = SimVehicle::new(&SimPhysics::default(), c.sample_period());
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
