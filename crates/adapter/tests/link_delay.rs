//! Flying with a real link's delay: the simulated vehicle applies every command
//! `physics.plant.command_delay` after it arrives and answers TIMESYNC after the same delay.
//! The adapter measures the round trip before arming and designs for it ("auto"), refuses a
//! configured delay the link exceeds and an "auto" it cannot measure, fails safe when the
//! round trip grows in flight, and its failsafe descent comes down under the delay.

use mac_adapter::flight_loop::StopReason;
use mac_adapter::AdapterConfig;
use mac_adapter_core::config::{Clocking, FailsafeAction};
use mac_adapter_core::safety::Event;
use mac_adapter_core::vehicle::{ReadOutcome, VehicleError};
use mac_adapter_sim::config::SimServerConfig;
use mac_test_support::adapter::*;
use mixing_adaptive::config::{CommandDelay, GainDesign};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use vehicle_mavlink::protocol::mavlink_vehicle::MavlinkVehicle;

/// The vehicle at `rate_hz` whose commands act `delay` s after they arrive.
fn delayed_vehicle(mode: Clocking, rate_hz: f64, delay: f64) -> SimServerConfig {
    let mut s = sim_config(mode);
    s.sample_period = 1.0 / rate_hz;
    s.physics.plant.command_delay = delay;
    s
}

/// The adapter's defaults for a delay (`auto`) plus the design and the sample period.
fn adapter(name: &str, mode: Clocking, rate_hz: f64, flight_s: f64) -> (AdapterConfig, PathBuf) {
    let dir = temp_dir(name);
    let path = dir.join("log.csv");
    let mut c = adapter_config(mode, &path);
    c.controller.sample_period = 1.0 / rate_hz;
    c.controller.design = GainDesign::Discrete;
    c.controller.command_delay = CommandDelay::Auto;
    // The default wait: long enough for the round-trip probes.
    c.safety.arm_after_healthy_s = AdapterConfig::default().safety.arm_after_healthy_s;
    c.loop_timing.flight_s = Some(flight_s);
    (c, path)
}

/// |z − 0.45| and the x-y error over the first `window` s of flight.
fn worst_errors(log: &Log, window: f64) -> (f64, f64) {
    let mut z_worst: f64 = 0.0;
    let mut xy_worst: f64 = 0.0;
    for r in log.flight_records().iter().filter(|r| r.time <= window) {
        let m = &r.measured;
        z_worst = z_worst.max((m.z - 0.45).abs());
        xy_worst = xy_worst.max((m.x - r.reference.x).hypot(m.y - r.reference.y));
    }
    (z_worst, xy_worst)
}

fn fly_with_delay(
    sim: &SimServerConfig,
    c: &mut AdapterConfig,
    log: &Path,
) -> (mac_adapter::RunReport, Log) {
    let (report, _) = fly(sim, c);
    assert!(report.flight_periods > 0, "{report}");
    (report, Log::read(log))
}

#[test]
fn lockstep_12_ms_at_250_hz_is_measured_and_flown() {
    let sim = delayed_vehicle(Clocking::Lockstep, 250.0, 0.012);
    let (mut c, log) = adapter("delay-ls-250", Clocking::Lockstep, 250.0, 93.0);
    let (report, log) = fly_with_delay(&sim, &mut c, &log);
    // The README's MAVLink row (auto, 12 ms): 8.38 mm x-y RMS, 0.048 mm z RMS, α̂ −0.11 %.
    let s = mixing_adaptive::closed_loop::summarise(&log.flight_records(), 0.0);
    assert!((s.xy_rms - 8.38e-3).abs() < 0.05e-3, "{s:?}");
    assert!((s.z_rms - 0.048e-3).abs() < 0.005e-3, "{s:?}");
    let truth = 1.0 / 0.03;
    for a in [s.final_alpha_hat_pitch, s.final_alpha_hat_roll] {
        assert!((a / truth - 1.0).abs() < 0.01, "α̂ = {a}");
    }
    assert_eq!(report.stopped_by, StopReason::FlightDone, "{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.link_delay.design_samples, 3, "{report}");
    let rtt = report.link_delay.round_trip_s.unwrap();
    assert!((rtt - 0.012).abs() < 1e-6, "{report}");
    let (z, xy) = worst_errors(&log, 20.0);
    assert!(z < 0.1, "|z − 0.45| reached {z}");
    assert!(xy < 0.1, "x-y error reached {xy}");
    // The round trip is in the log.
    let logged = log.values("round_trip_ms");
    assert!(
        logged.iter().any(|v| (v - 12.0).abs() < 1e-3),
        "{:?}",
        &logged[..5]
    );
}

#[test]
fn lockstep_30_ms_at_100_hz_is_measured_and_flown() {
    let sim = delayed_vehicle(Clocking::Lockstep, 100.0, 0.03);
    let (mut c, log) = adapter("delay-ls-100", Clocking::Lockstep, 100.0, 20.0);
    let (report, log) = fly_with_delay(&sim, &mut c, &log);
    assert_eq!(report.stopped_by, StopReason::FlightDone, "{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.link_delay.design_samples, 3, "{report}");
    let (z, xy) = worst_errors(&log, 20.0);
    assert!(z < 0.1 && xy < 0.1, "z {z}, x-y {xy}");
}

/// The square in real time against a vehicle `delay` late, with the adapter's defaults plus
/// the design and the sample period: no failsafe, |z − 0.45| and the x-y error under 0.1 m
/// over the first 20 s.
fn flies_in_real_time(name: &str, rate_hz: f64, delay: f64) {
    let _one_at_a_time = serial();
    let sim = delayed_vehicle(Clocking::Realtime, rate_hz, delay);
    let (mut c, log) = adapter(name, Clocking::Realtime, rate_hz, 20.0);
    let (report, log) = fly_with_delay(&sim, &mut c, &log);
    assert_eq!(report.stopped_by, StopReason::FlightDone, "{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    // Read once a period: a reply comes back the delay plus up to two periods later.
    let d = report.link_delay.design_samples;
    assert!((3..=5).contains(&d), "{report}");
    let (z, xy) = worst_errors(&log, 20.0);
    assert!(z < 0.1 && xy < 0.1, "z {z}, x-y {xy}");
}

#[test]
fn real_time_12_ms_at_250_hz_flies_with_the_defaults() {
    flies_in_real_time("delay-rt-250", 250.0, 0.012);
}

#[test]
fn real_time_30_ms_at_100_hz_flies_with_the_defaults() {
    flies_in_real_time("delay-rt-100", 100.0, 0.03);
}

#[test]
fn a_configured_delay_shorter_than_the_link_is_refused_before_arming() {
    let sim = delayed_vehicle(Clocking::Lockstep, 250.0, 0.012);
    let (mut c, log) = adapter("delay-short", Clocking::Lockstep, 250.0, 5.0);
    c.controller.command_delay = CommandDelay::Seconds(0.0);
    let (report, status) = fly(&sim, &mut c);
    match &report.stopped_by {
        StopReason::ArmRefused(why) => {
            for part in [
                "12.0 ms",
                "3 samples",
                "stands at most 1 samples",
                "\"auto\"",
            ] {
                assert!(why.contains(part), "{part}: {why}");
            }
        }
        other => panic!("{other:?}: {report}"),
    }
    assert_eq!(report.flight_periods, 0);
    assert_eq!(status.arm_requests, 0, "the vehicle was asked to arm");
    std::fs::remove_file(log).ok();
}

#[test]
fn auto_against_a_vehicle_that_never_answers_timesync_is_refused() {
    let mut sim = delayed_vehicle(Clocking::Lockstep, 250.0, 0.012);
    sim.answer_timesync = false;
    let (mut c, _log) = adapter("delay-silent", Clocking::Lockstep, 250.0, 5.0);
    let (report, status) = fly(&sim, &mut c);
    match &report.stopped_by {
        StopReason::ArmRefused(why) => {
            assert!(
                why.contains("TIMESYNC") && why.contains("answered 0 of"),
                "{why}"
            );
        }
        other => panic!("{other:?}: {report}"),
    }
    assert_eq!(status.arm_requests, 0);
}

#[test]
fn a_round_trip_that_grows_in_flight_is_a_failsafe() {
    let mut sim = delayed_vehicle(Clocking::Lockstep, 250.0, 0.012);
    // From 3 s of vehicle time on, TIMESYNC answers come 40 ms later (commands do not).
    sim.faults.timesync_extra_from_s = Some(3.0);
    sim.faults.timesync_extra_delay_s = 0.04;
    let (mut c, log) = adapter("delay-grows", Clocking::Lockstep, 250.0, 8.0);
    let (report, log) = fly_with_delay(&sim, &mut c, &log);
    assert_eq!(report.failsafes, 1, "{report}");
    assert!(report.link_delay.late_replies >= 5, "{report}");
    assert!(report.link_delay.longest_in_flight_s > 0.05, "{report}");
    let events = log.values("event");
    let fired = events
        .iter()
        .position(|e| *e == Event::FailsafeRoundTrip as u8 as f64)
        .expect("no round-trip failsafe in the log");
    let rtt = log.values("round_trip_ms")[fired];
    assert!(rtt > 50.0, "the log shows {rtt} ms when the failsafe fired");
}

#[test]
fn the_failsafe_descent_comes_down_under_the_delay_without_climbing() {
    // One sample 6 s into the flight has a pitch rate beyond the envelope: the envelope
    // failsafe starts, the next samples are valid, so the descent is the closed-loop one (the
    // controller holding x, y and the attitude, a speed loop on the collective), with every
    // command 12 ms late.
    let sim_cfg = delayed_vehicle(Clocking::Lockstep, 250.0, 0.012);
    let (mut c, path) = adapter("delay-descent", Clocking::Lockstep, 250.0, 60.0);
    c.safety.failsafe = FailsafeAction::Descend;
    c.loop_timing.max_run_s = Some(60.0);
    let sim = RunningSim::start(&sim_cfg);
    c.vehicle.mavlink.remote = sim.addr;
    let mut samples = 0u32;
    let glitch_at = ((0.5 + 6.0) * 250.0) as u32;
    let vehicle = MapRead {
        inner: MavlinkVehicle::new(&c.vehicle.mavlink),
        map: move |read: Result<ReadOutcome, VehicleError>| match read {
            Ok(ReadOutcome::New(mut s)) => {
                samples += 1;
                if samples == glitch_at {
                    s.measurements.theta_dot = 10.0;
                }
                Ok(ReadOutcome::New(s))
            }
            other => other,
        },
    };
    let stop = AtomicBool::new(false);
    let report = mac_adapter::run(&c, vehicle, &stop, |_| {}).unwrap();
    sim.finish();
    let log = Log::read(&path);
    assert_eq!(report.failsafes, 1, "{report}");
    assert_eq!(report.link_delay.design_samples, 3, "{report}");
    let events = log.values("event");
    let fired = events
        .iter()
        .position(|e| *e == Event::FailsafeEnvelope as u8 as f64)
        .expect("no envelope failsafe");
    let z = log.values("m_z");
    let z_fired = z[fired];
    let highest = z[fired..].iter().copied().fold(f64::MIN, f64::max);
    assert!(
        highest < z_fired + 0.02,
        "climbed from {z_fired} to {highest} m"
    );
    let landed = events[fired..]
        .iter()
        .position(|e| *e == Event::Landed as u8 as f64)
        .unwrap_or_else(|| panic!("never landed: {report}"));
    // 0.45 m at 0.5 m/s, and a little to settle.
    assert!(
        landed as f64 / 250.0 < 3.0,
        "landed {} s after the failsafe",
        landed as f64 / 250.0
    );
}
