//! A period of the loop flying a controller FMU never touches the heap on the adapter's
//! side (counting global allocator, per thread): the inputs, doStep and outputs go through
//! buffers sized at load. What the FMU allocates inside its own code is its allocator's, not
//! counted here (the packaged FMU's Rust code and the C controller have their own). The same
//! holds for the FMU in its host process: the adapter's side of a period is a datagram out and
//! one in, through buffers sized at load.

mod common;

use common::*;
use mac_adapter::flight_loop::pacing::{Lockstep, Pacer};
use mac_adapter::flight_loop::FlightLoop;
use mac_adapter_core::config::{AdapterConfig, Clocking, ParameterValue, VehicleKind};
use mac_adapter_core::controller::FlightController;
use mac_adapter_fmu::HostOptions;
use mac_adapter_sim::config::SimPhysics;
use mac_adapter_sim::sim_vehicle::SimVehicle;
use mac_test_support::adapter::*;
use mac_test_support::counting_allocator::{allocations_in, CountingAllocator};
use std::sync::atomic::AtomicBool;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// Ticks `periods` times (arming, then flying) against the in-process vehicle and counts
/// this thread's allocations after the first period.
fn allocations_in_ticks(cfg: &AdapterConfig, periods: u64) -> usize {
    let (ctrl, designed) = mac_adapter_fmu::load(cfg).unwrap();
    allocations_flying(cfg, ctrl, designed, periods)
}

/// As [`allocations_in_ticks`], the FMU in its host process.
fn allocations_in_isolated_ticks(cfg: &AdapterConfig, periods: u64) -> usize {
    let opts = HostOptions {
        exe: env!("CARGO_BIN_EXE_mac-adapter-fmu").into(),
        abandon: None,
    };
    let (ctrl, designed) = mac_adapter_fmu::load_isolated(cfg, &opts).unwrap();
    allocations_flying(cfg, ctrl, designed, periods)
}

fn allocations_flying<C: FlightController>(
    cfg: &AdapterConfig,
    ctrl: C,
    designed: usize,
    periods: u64,
) -> usize {
    let v = SimVehicle::new(&SimPhysics::default(), cfg.sample_period());
    let rearm = AtomicBool::new(false);
    let mut fl = FlightLoop::with_controller(cfg.clone(), ctrl, designed, v, &rearm, true).unwrap();
    fl.activate().unwrap();
    let mut pacer = Lockstep::new(cfg.loop_timing.lockstep_timeout_s);
    let mut tick = |k| {
        let lateness = pacer.next_period();
        fl.tick(k, lateness, &pacer).unwrap();
    };
    tick(0);
    allocations_in(|| (1..periods).for_each(&mut tick)).0
}

fn config(dir: &std::path::Path) -> AdapterConfig {
    let mut c = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    c.vehicle.kind = VehicleKind::Simulation;
    c
}

#[test]
fn a_tick_flying_the_packaged_fmu_does_not_allocate() {
    let dir = temp_dir("fmu-alloc-packaged");
    let mut c = config(&dir);
    c.fmu = Some(section(&packaged_fmu(), &[]));
    // 2 s: waiting, arming, and 1.9 s of the square.
    assert_eq!(allocations_in_ticks(&c, 4000), 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_tick_flying_a_foreign_fmu_does_not_allocate() {
    let dir = temp_dir("fmu-alloc-foreign");
    let mut c = config(&dir);
    let hover = c.controller.vehicle.hover_pwm();
    let fmu = foreign_fmu(&dir, Variant::Healthy);
    c.fmu = Some(section(&fmu, &[("hover", ParameterValue::Real(hover))]));
    assert_eq!(allocations_in_ticks(&c, 4000), 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_tick_flying_a_foreign_fmu_in_its_host_does_not_allocate() {
    let dir = temp_dir("fmu-alloc-isolated");
    let mut c = config(&dir);
    let hover = c.controller.vehicle.hover_pwm();
    let fmu = foreign_fmu(&dir, Variant::Healthy);
    c.fmu = Some(section(&fmu, &[("hover", ParameterValue::Real(hover))]));
    assert_eq!(allocations_in_isolated_ticks(&c, 4000), 0);
    std::fs::remove_dir_all(&dir).ok();
}
