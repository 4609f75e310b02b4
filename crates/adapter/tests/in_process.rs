//! The adapter against the plant in this process (no sockets): determinism, NaN handling, and
//! the output guard of the vehicle interface.

use mac_adapter_core::config::{AdapterConfig, Clocking, VehicleKind};
use mac_adapter_core::vehicle::{
    Command, ReadMode, ReadOutcome, Vehicle, VehicleError, VehicleSession,
};
use mac_adapter_sim::config::SimPhysics;
use mac_adapter_sim::sim_vehicle::SimVehicle;
use mac_test_support::adapter::*;
use mixing_adaptive::config::ReferenceSource;
use std::sync::atomic::AtomicBool;

fn config(name: &str, flight_s: f64) -> (AdapterConfig, std::path::PathBuf) {
    let dir = temp_dir(name);
    let mut c = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    c.vehicle.kind = VehicleKind::Simulation;
    c.loop_timing.flight_s = Some(flight_s);
    (c, dir)
}

fn run_sim<V: Vehicle>(c: &AdapterConfig, v: V) -> mac_adapter::RunReport {
    mac_adapter::run(c, v, &AtomicBool::new(false), |_| {}).unwrap()
}

#[test]
fn in_process_lockstep_is_deterministic() {
    let (c, dir) = config("determinism", 8.0);
    let dt = c.sample_period();
    let a = run_sim(&c, SimVehicle::new(&SimPhysics::default(), dt));
    let first = std::fs::read(c.log.path.as_ref().unwrap()).unwrap();
    let b = run_sim(&c, SimVehicle::new(&SimPhysics::default(), dt));
    let second = std::fs::read(c.log.path.as_ref().unwrap()).unwrap();
    assert_eq!(a.flight_periods, 16_000);
    // Everything but the timing columns is identical.
    let strip = |bytes: &[u8]| -> Vec<String> {
        String::from_utf8_lossy(bytes)
            .lines()
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                [&f[..7], &f[9..]].concat().join(",")
            })
            .collect()
    };
    assert_eq!(strip(&first), strip(&second));
    assert_eq!(b.final_alpha_hat, a.final_alpha_hat);
    std::fs::remove_dir_all(&dir).ok();
}

/// Puts NaN into θ of every `every`-th new sample and of all from sample `from` on; the
/// wrapper checks that every PWM the vehicle gets is finite.
fn nan_injector<V: Vehicle>(
    inner: V,
    every: u64,
    from: u64,
) -> MapRead<V, impl FnMut(Result<ReadOutcome, VehicleError>) -> Result<ReadOutcome, VehicleError>>
{
    let mut n = 0u64;
    MapRead {
        inner,
        map: move |mut r: Result<ReadOutcome, VehicleError>| {
            if let Ok(ReadOutcome::New(s)) = &mut r {
                n += 1;
                if n >= from || n.is_multiple_of(every) {
                    s.measurements.theta = f64::NAN;
                }
            }
            r
        },
    }
}

#[test]
fn nan_in_a_measurement_never_reaches_a_motor() {
    let (mut c, dir) = config("nan", 3.0);
    c.controller.reference = ReferenceSource::Inputs;
    c.loop_timing.max_run_s = Some(5.0);
    c.safety.failsafe = mac_adapter_core::config::FailsafeAction::Cut;
    let dt = c.sample_period();
    // Every 50th sample bad: dropped, held, no failsafe.
    let v = nan_injector(SimVehicle::new(&SimPhysics::default(), dt), 50, u64::MAX);
    let r = run_sim(&c, v);
    assert!(r.bad_samples > 100, "{}", r.bad_samples);
    assert_eq!(r.failsafes, 0);
    let l = Log::read(c.log.path.as_ref().unwrap());
    assert!(l.values("m_theta").iter().all(|v| v.is_finite()));
    let z = l.values("m_z");
    assert!(z.iter().all(|z| (z - 0.45).abs() < 0.005));

    // A stream that turns to NaN for good: stale → failsafe, motors cut.
    let v = nan_injector(SimVehicle::new(&SimPhysics::default(), dt), u64::MAX, 2000);
    let r = run_sim(&c, v);
    assert_eq!(r.failsafes, 1);
    let l = Log::read(c.log.path.as_ref().unwrap());
    let mode = l.values("mode");
    let pwm = l.values("pwm_sent_1");
    let f = mode.iter().position(|m| *m == 3.0).unwrap();
    assert!(pwm[f..].iter().all(|p| *p == 0.0));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hardware_guard_enforces_lifecycle_arming_and_limits() {
    let c = AdapterConfig::default();
    let sim = SimVehicle::new(&SimPhysics::default(), c.sample_period());
    let mut hw = VehicleSession::new(sim, 0.0, 1.0);
    let hover = Command::Pwm([0.03; 4]);
    assert!(matches!(
        hw.write(0.0, 5e-4, &Command::MotorsOff),
        Err(VehicleError::Lifecycle { call: "write", .. })
    ));
    assert!(matches!(hw.activate(), Err(VehicleError::Lifecycle { .. })));
    hw.configure(true).unwrap();
    assert!(matches!(
        hw.read(0.0, 5e-4, ReadMode::Poll),
        Err(VehicleError::Lifecycle { .. })
    ));
    hw.activate().unwrap();
    // Not armed: thrust refused, motors-off fine.
    assert_eq!(hw.write(0.0, 5e-4, &hover), Err(VehicleError::NotArmed));
    hw.write(0.0, 5e-4, &Command::MotorsOff).unwrap();
    hw.request_arm(true).unwrap();
    // Clamped to the limits; NaN becomes motors off.
    hw.write(0.0, 5e-4, &Command::Pwm([2.0, -1.0, 0.5, 0.03]))
        .unwrap();
    assert_eq!(hw.last_sent, [1.0, 0.0, 0.5, 0.03]);
    hw.write(0.0, 5e-4, &Command::Pwm([f64::NAN, 0.03, 0.03, 0.03]))
        .unwrap();
    assert_eq!(hw.last_sent, [0.0; 4]);
    assert_eq!(hw.non_finite_commands, 1);
    assert_eq!(hw.vehicle().core().unwrap().last_pwm, [0.0; 4]);
    hw.deactivate().unwrap();
    assert!(matches!(
        hw.write(0.0, 5e-4, &hover),
        Err(VehicleError::Lifecycle { .. })
    ));
}

#[test]
fn a_read_error_in_flight_still_goes_through_the_shutdown() {
    let (c, dir) = config("read-error", 3.0);
    let dt = c.sample_period();
    // Every read from the 2000th on fails, like a socket that errors.
    let mut n = 0u64;
    let v = MapRead {
        inner: SimVehicle::new(&SimPhysics::default(), dt),
        map: move |r| {
            n += 1;
            if n >= 2000 {
                return Err(VehicleError::Io("recvfrom: Network is unreachable".into()));
            }
            r
        },
    };
    let r = run_sim(&c, v);
    assert!(
        matches!(&r.stopped_by, mac_adapter::flight_loop::StopReason::Error(e) if e.contains("unreachable")),
        "{:?}",
        r.stopped_by
    );
    assert!(r.flight_periods > 1000);
    let l = Log::read(c.log.path.as_ref().unwrap());
    assert_eq!(l.rows.len() as u64, r.periods);
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0]);
    assert_eq!(l.shutdown_values("pwm_sent_1"), vec![0.0, 0.0]);
    assert_eq!(r.log.written, r.periods + 2);
    std::fs::remove_dir_all(&dir).ok();
}
