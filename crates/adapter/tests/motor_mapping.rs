//! A vehicle with another motor order, thrust curve, idle and range still flies: the adapter
//! maps u1..u4 to the target's outputs (`vehicle.motors`), the simulated vehicle maps them back
//! with the same settings (`motors` in its file), lockstep over MAVLink/UDP. The same flight
//! with the vehicle told the wrong order does not fly: the mapping is really applied.

use mac_adapter_core::config::Clocking;
use mac_adapter_core::motors::{MotorConfig, MotorLayout, OutputRange};
use mac_test_support::adapter::*;
use std::sync::atomic::AtomicBool;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

/// Flies `flight_s` of the square; the adapter maps with `adapter`, the vehicle with `vehicle`.
fn fly_mapped(
    name: &str,
    adapter: &MotorConfig,
    vehicle: &MotorConfig,
    flight_s: f64,
) -> (mac_adapter::RunReport, Log) {
    let dir = temp_dir(name);
    let log = dir.join("flight.csv");
    let mut cfg = adapter_config(Clocking::Lockstep, &log);
    cfg.loop_timing.flight_s = Some(flight_s);
    cfg.loop_timing.max_run_s = Some(flight_s + 2.0);
    cfg.vehicle.motors = adapter.clone();
    let mut sim = sim_config(Clocking::Lockstep);
    sim.motors = vehicle.clone();
    // Off by 0.05 rad in yaw at the start, so every loop has something to correct.
    sim.physics.plant.initial.attitude = [0.0, 0.0, 0.05];
    let running = RunningSim::start(&sim);
    cfg.vehicle.mavlink.remote = running.addr;
    let v = MavlinkVehicle::new(&cfg.vehicle.mavlink).with_motors(&cfg.vehicle.motors);
    let report = mac_adapter::run(&cfg, v, &AtomicBool::new(false), |_| {}).unwrap();
    running.finish();
    let l = Log::read(&log);
    std::fs::remove_dir_all(&dir).ok();
    (report, l)
}

#[test]
fn a_px4_quad_x_with_a_thrust_curve_idle_and_symmetric_range_flies_like_the_paper_frame() {
    let px4 = MotorConfig {
        layout: MotorLayout::Px4QuadX,
        thrust_model_factor: 0.3,
        idle: 0.05,
        range: OutputRange::Symmetric,
    };
    let (r, mapped) = fly_mapped("motors-x", &px4, &px4, 12.0);
    let paper = MotorConfig::default();
    let (r0, plain) = fly_mapped("motors-plain", &paper, &paper, 12.0);
    assert_eq!((r.flight_periods, r0.flight_periods), (24_000, 24_000));
    assert_eq!((r.failsafes, r0.failsafes), (0, 0));
    // The mapping and its inverse agree to round-off (and the f32 of the wire): the two flights
    // stay within 1 mm of each other, all along the first leg of the square.
    let (x, z) = (mapped.values("m_x"), mapped.values("m_z"));
    let (x0, z0) = (plain.values("m_x"), plain.values("m_z"));
    assert_eq!(x.len(), x0.len());
    let worst = x
        .iter()
        .zip(&x0)
        .chain(z.iter().zip(&z0))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "flights differ by {worst} m");
}

#[test]
fn a_vehicle_told_the_wrong_motor_order_does_not_fly() {
    let plus = MotorConfig {
        layout: MotorLayout::Px4QuadPlus,
        ..MotorConfig::default()
    };
    // The adapter sends PX4 "+" order; the vehicle reads it as the paper's: pitch and roll
    // commands land on the wrong rotors and the flight ends in the envelope failsafe.
    let (r, _) = fly_mapped("motors-wrong", &plus, &MotorConfig::default(), 5.0);
    assert!(r.failsafes >= 1 && r.envelope_violations > 0, "{r}");
}
