//! Implausible states and the descent failsafe, against the plant in
//! this process in lockstep: a wrapper vehicle alters some samples and records the true state,
//! so the touchdown speed is the plant's, not the adapter's view of it.

use mac_adapter_core::config::{AdapterConfig, Clocking, VehicleKind};
use mac_adapter_core::vehicle::{ReadOutcome, VehicleError};
use mac_adapter_sim::config::SimPhysics;
use mac_adapter_sim::sim_vehicle::SimVehicle;
use mac_test_support::adapter::*;
use mixing_adaptive::config::ReferenceSource;
use mixing_adaptive::Measurements;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// Hover at `z` (the plant starts there), alter samples `from..to`, run `run_s` of loop time.
fn hover(
    name: &str,
    z: f64,
    from: u64,
    to: u64,
    alter: fn(&mut Measurements),
    run_s: f64,
) -> (Log, Vec<Measurements>, mac_adapter::RunReport) {
    let dir = temp_dir(name);
    let log = dir.join("log.csv");
    let mut c: AdapterConfig = adapter_config(Clocking::Lockstep, &log);
    c.vehicle.kind = VehicleKind::Simulation;
    c.controller.reference = ReferenceSource::Inputs;
    c.reference.z = z;
    let mut physics = SimPhysics::default();
    physics.plant.initial.position = [-0.5, -0.5, z];
    c.loop_timing.max_run_s = Some(run_s);
    // Samples number `from..to` (counted from the first) altered with `alter`; the plant's true
    // state of each sample recorded.
    let truth = Arc::new(Mutex::new(Vec::new()));
    let (record, mut n) = (truth.clone(), 0u64);
    let v = MapRead {
        inner: SimVehicle::new(&physics, c.sample_period()),
        map: move |mut r: Result<ReadOutcome, VehicleError>| {
            if let Ok(ReadOutcome::New(s)) = &mut r {
                record.lock().unwrap().push(s.measurements);
                if (from..to).contains(&n) {
                    alter(&mut s.measurements);
                }
                n += 1;
            }
            r
        },
    };
    let report = mac_adapter::run(&c, v, &AtomicBool::new(false), |_| {}).unwrap();
    let truth = std::mem::take(&mut *truth.lock().unwrap());
    let l = Log::read(&log);
    std::fs::remove_dir_all(&dir).ok();
    (l, truth, report)
}

/// Vertical speed of the plant when it first comes within 5 cm of the ground (z = 0).
fn touchdown_speed(truth: &[Measurements]) -> Option<f64> {
    let v = truth.iter().find(|m| m.z <= 0.05).map(|m| m.vz.abs());
    println!("touchdown speed {v:?} m/s");
    v
}

const ARMED_AT: u64 = 400; // samples: well after arming (0.05 s of healthy stream)

#[test]
fn an_altitude_spike_never_drives_the_motors_to_full() {
    let (l, truth, r) = hover(
        "spike-z",
        0.45,
        ARMED_AT,
        ARMED_AT + 2000,
        |m| m.z = 1e6,
        6.0,
    );
    let hover_pwm = AdapterConfig::default().controller.vehicle.hover_pwm();
    let pwm_max = l.values("pwm_sent_1").iter().cloned().fold(0.0, f64::max);
    assert!(
        pwm_max < 1.5 * hover_pwm,
        "PWM up to {pwm_max} (hover {hover_pwm})"
    );
    assert!(r.failsafes >= 1 && r.envelope_violations >= 1, "{r}");
    // It then lands at the descent rate instead of flying on the spike.
    let v = touchdown_speed(&truth).expect("never came down");
    assert!(v < 0.7, "touchdown at {v} m/s");
}

#[test]
fn a_position_far_outside_does_not_fly_away() {
    let (_, truth, r) = hover(
        "spike-x",
        0.45,
        ARMED_AT,
        ARMED_AT + 2000,
        |m| m.x = 1e6,
        4.0,
    );
    let worst = truth
        .iter()
        .map(|m| (m.x + 0.5).abs().max((m.y + 0.5).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 0.2, "drifted {worst} m from the hold point");
    assert!(r.failsafes >= 1, "{r}");
}

#[test]
fn an_inverted_attitude_cuts_the_motors_at_once() {
    let (l, _, r) = hover(
        "inverted",
        0.45,
        ARMED_AT,
        ARMED_AT + 1,
        |m| m.phi = 3.0,
        1.0,
    );
    let (mode, pwm) = (l.values("mode"), l.values("pwm_sent_1"));
    let f = mode.iter().position(|m| *m == 3.0).expect("no failsafe");
    assert!(pwm[f..].iter().all(|p| *p == 0.0), "motors not cut");
    assert_eq!(r.failsafes, 1);
}

#[test]
fn state_lost_at_3_m_descends_open_loop_and_touches_down_slowly() {
    // Every sample NaN from 2 s on: the state is lost for good.
    let (l, truth, _) = hover("lost-3m", 3.25, 4000, u64::MAX, |m| m.z = f64::NAN, 14.0);
    let v = touchdown_speed(&truth).expect("never came down");
    assert!(v < 0.7, "touchdown at {v} m/s");
    let pwm = l.values("pwm_sent_1");
    assert_eq!(*pwm.last().unwrap(), 0.0, "motors not cut at the end");
}

#[test]
fn a_spike_at_3_m_lands_closed_loop_at_the_set_rate() {
    let (l, truth, r) = hover("spike-3m", 3.25, 4000, 4001, |m| m.z = 1e6, 10.0);
    let v = touchdown_speed(&truth).expect("never came down");
    assert!(v < 0.7, "touchdown at {v} m/s");
    // Mid-descent the plant comes down at the set 0.5 m/s (closed loop on the measured state).
    let mode = l.values("mode");
    let f = mode.iter().position(|m| *m == 3.0).unwrap();
    let vz = truth[f + 4000].vz;
    assert!((vz + 0.5).abs() < 0.05, "descending at {vz} m/s");
    assert_eq!(r.failsafes, 1);
}
