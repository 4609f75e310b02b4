//! The FMU in its host process: a healthy FMU flies through the host as it flies in process;
//! an FMU that hangs, spins, segfaults, aborts, exits or scribbles over its own memory in
//! flight ends, each time, in the adapter's open-loop descent to zero PWM and a disarm, a
//! whole flight log and the cause in the run report; one that fails that way before arming is
//! refused with the cause. Lockstep throughout: the rules are the host's CPU time and the
//! loop's lockstep timeout, not the machine's load.

mod common;
mod misbehaving;

use common::*;
use mac_adapter::RunReport;
use mac_adapter_core::config::{AdapterConfig, Clocking, ParameterValue};
use mac_adapter_core::safety::Event;
use mac_adapter_sim::sim_server::SimStatus;
use mac_test_support::adapter::*;
use misbehaving::*;
use mixing_adaptive::config::ReferenceSource;
use std::path::Path;

const FLYING: f64 = 2.0;
const FAILSAFE: f64 = 3.0;

/// A lockstep hover at the hold point with the FMU `fmu` (the PD controller's parameters).
fn hover_config(dir: &Path, fmu: &Path, name: &str) -> AdapterConfig {
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join(format!("{name}.csv")));
    cfg.controller.reference = ReferenceSource::Inputs;
    cfg.loop_timing.flight_s = Some(5.0);
    cfg.loop_timing.max_run_s = Some(8.0);
    let hover = cfg.controller.vehicle.hover_pwm();
    cfg.fmu = Some(section(fmu, &[("hover", ParameterValue::Real(hover))]));
    cfg
}

/// The open-loop descent's longest plan from the hold point, periods: speeding up at
/// g·(1 − fraction) to the descent rate, the height at that rate, the 0.5 s margin
/// (docs/src/adapter/safety.md), and one period.
fn descent_bound_periods(cfg: &AdapterConfig) -> usize {
    let s = &cfg.safety;
    let g = cfg.controller.vehicle.g;
    let h = cfg.reference.z - s.ground_z;
    let t =
        s.descend_rate_mps / (g * (1.0 - s.descend_pwm_fraction)) + h / s.descend_rate_mps + 0.5;
    (t / cfg.sample_period()).ceil() as usize + 1
}

/// The flight ended in the controller failsafe at the period after `healthy` good steps
/// (`None`: somewhen after them), with `cause` in the report, the descent cut and disarmed
/// within its plan, and every period in the log.
fn check_failsafe(
    cfg: &AdapterConfig,
    report: &RunReport,
    vehicle: &SimStatus,
    healthy: Option<usize>,
    cause: &[&str],
) {
    println!("{report}");
    assert_eq!(report.failsafes, 1, "{report}");
    let why = report
        .controller_fault
        .as_deref()
        .expect("no controller fault");
    assert!(cause.iter().any(|c| why.contains(c)), "{why}");
    assert!(report.to_string().contains(why));
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    // The whole log: every period, and the two shutdown rows.
    assert_eq!(report.log.dropped, 0);
    assert_eq!(l.rows.len() as u64, report.periods);
    assert_eq!(report.log.written, report.periods + 2);
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0]);
    let events = l.values("event");
    let code = |e: Event| e.code() as f64;
    let at = events
        .iter()
        .position(|e| *e == code(Event::FailsafeController))
        .expect("no controller failsafe in the log");
    assert_eq!(l.rows[at][l.col("mode")], FAILSAFE);
    let flying = l.values("mode").iter().filter(|m| **m == FLYING).count();
    match healthy {
        Some(n) => assert_eq!(flying, n + 1, "periods flown before the failsafe"),
        None => assert!(flying > 4000, "{flying} periods flown before the failsafe"),
    }
    let cut = events
        .iter()
        .position(|e| *e == code(Event::DescentEnded))
        .expect("the descent never cut the motors");
    assert!(
        cut - at <= descent_bound_periods(cfg),
        "the descent took {} periods, its plan at most {}",
        cut - at,
        descent_bound_periods(cfg)
    );
    let pwm = |i: usize| -> Vec<f64> {
        (1..=4)
            .map(|j| l.rows[i][l.col(&format!("pwm_sent_{j}"))])
            .collect()
    };
    // Open loop: equal PWM on the four rotors from the failsafe on, zero from the cut on.
    for i in at..cut {
        let p = pwm(i);
        assert!(
            p.iter().all(|x| x.is_finite() && *x > 0.0 && *x == p[0]),
            "row {i}: {p:?}"
        );
    }
    for i in cut..l.rows.len() {
        assert_eq!(pwm(i), vec![0.0; 4], "row {i}");
    }
    // The cut's disarm reached the vehicle, and its last command was motors off.
    assert!(
        vehicle.disarm_requests >= 1 && !vehicle.armed,
        "{vehicle:?}"
    );
    assert_eq!(vehicle.last_command, [0.0; 4]);
    assert!(!vehicle.last_command_armed);
}

fn fails_safe_in_flight(m: Misbehaviour, healthy: Option<usize>, cause: &[&str]) {
    let _s = serial();
    let dir = temp_dir(&format!("fmu-isolated-{m:?}"));
    let fmu = misbehaving_fmu(&dir, m, 4000);
    let mut cfg = hover_config(&dir, &fmu, &format!("{m:?}"));
    let (report, vehicle) = fly_isolated(&sim_config(Clocking::Lockstep), &mut cfg).unwrap();
    check_failsafe(&cfg, &report, &vehicle, healthy, cause);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_step_that_never_returns_is_a_failsafe() {
    fails_safe_in_flight(
        Misbehaviour::Hang,
        Some(4000),
        &["no reply within 0.200 s (loop.lockstep_timeout_s, wall time)"],
    );
}

#[test]
fn a_step_that_spins_is_a_failsafe() {
    fails_safe_in_flight(
        Misbehaviour::Spin,
        Some(4000),
        &["of the host's CPU time without answering, over the budget of 10.000 ms"],
    );
}

/// A host that the machine holds up for a moment (here the FMU sleeps 3 ms once, using no CPU)
/// makes its period late, as a preempted linked core does; it is not the FMU failing. In real
/// time the step's deadline is its CPU time over the budget and, on the wall, the staleness
/// limit, not the step budget's 250 µs of wall time.
#[test]
fn a_host_held_up_for_less_than_the_staleness_limit_is_not_a_failure_in_real_time() {
    let _s = serial();
    let dir = temp_dir("fmu-isolated-nap");
    let fmu = misbehaving_fmu(&dir, Misbehaviour::Nap, 4000);
    let mut cfg = hover_config(&dir, &fmu, "nap");
    cfg.loop_timing.mode = Clocking::Realtime;
    let section = cfg.fmu.as_mut().unwrap();
    section.step_budget = 0.5;
    // The link's round trip on a loaded machine is not the subject either: a 20 ms margin for
    // the PD controller keeps the arming check from refusing it.
    section.delay_margin = Some(0.02);
    // The subject is the step's deadline, not the loop's staleness on a loaded machine: a
    // 200 ms limit keeps the 3 ms nap far inside the wall-clock bound whatever the load.
    cfg.safety.stale_after_periods = 400;
    cfg.realtime.fifo_priority = 0;
    cfg.realtime.lock_memory = false;
    let (report, _) = fly_isolated(&sim_config(Clocking::Realtime), &mut cfg).unwrap();
    println!("{report}");
    assert_eq!(report.controller_fault, None, "{report}");
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    let flying = l.values("mode").iter().filter(|m| **m == FLYING).count();
    assert!(
        flying > 4001,
        "the flight ended before the nap: {flying} periods flown"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_segfault_is_a_failsafe() {
    fails_safe_in_flight(Misbehaviour::Segv, Some(4000), &["SIGSEGV"]);
}

#[test]
fn an_abort_is_a_failsafe() {
    fails_safe_in_flight(Misbehaviour::Abort, Some(4000), &["SIGABRT"]);
}

#[test]
fn an_exit_is_a_failsafe() {
    fails_safe_in_flight(Misbehaviour::Exit, Some(4000), &["exit status: 3"]);
}

#[test]
fn an_fmu_that_scribbles_over_its_memory_is_a_failsafe() {
    // Its parameters become NaN (a NaN output) unless the allocator notices first (abort).
    fails_safe_in_flight(
        Misbehaviour::Scribble,
        None,
        &["is NaN", "SIGABRT", "SIGSEGV"],
    );
}

#[test]
fn a_healthy_fmu_flies_through_its_host_as_in_process() {
    let _s = serial();
    let dir = temp_dir("fmu-isolated-healthy");
    let fmu = foreign_fmu(&dir, Variant::Healthy);
    let mut inside = hover_config(&dir, &fmu, "in-process");
    inside.loop_timing.flight_s = Some(2.0);
    let mut isolated = hover_config(&dir, &fmu, "isolated");
    isolated.loop_timing.flight_s = Some(2.0);
    let a = fly_fmu(&sim_config(Clocking::Lockstep), &mut inside).unwrap();
    let (b, _) = fly_isolated(&sim_config(Clocking::Lockstep), &mut isolated).unwrap();
    assert_eq!((a.failsafes, b.failsafes), (0, 0), "{a}\n{b}");
    assert_eq!(a.flight_periods, 4000);
    assert_eq!(b.flight_periods, a.flight_periods);
    let la = Log::read(inside.log.path.as_ref().unwrap());
    let lb = Log::read(isolated.log.path.as_ref().unwrap());
    assert_eq!(la.header, lb.header);
    assert_eq!(la.rows.len(), lb.rows.len());
    // Everything but the loop's own timing, bit for bit.
    let timing = ["lateness_us", "compute_us", "round_trip_ms"];
    for (c, name) in la.header.iter().enumerate() {
        if timing.contains(&name.as_str()) {
            continue;
        }
        for (i, (ra, rb)) in la.rows.iter().zip(&lb.rows).enumerate() {
            assert!(
                ra[c].to_bits() == rb[c].to_bits() || (ra[c].is_nan() && rb[c].is_nan()),
                "{name}, row {i}: {} in process, {} through the host",
                ra[c],
                rb[c]
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `m` from the first step: refused before arming with `field` and `text`.
fn refused_before_arming(m: Misbehaviour, text: &str) {
    let dir = temp_dir(&format!("fmu-isolated-refused-{m:?}"));
    let fmu = misbehaving_fmu(&dir, m, 0);
    let mut cfg = hover_config(&dir, &fmu, "refused");
    // The period (0.5 ms) for each of the 2000 timed steps: the load's wait is 10 s + 1 s.
    cfg.fmu.as_mut().unwrap().step_budget = 1.0;
    let e = match mac_adapter_fmu::load_isolated(&cfg, &host_options()) {
        Ok(_) => panic!("{m:?} was not refused"),
        Err(e) => e,
    };
    assert_eq!(e.field, "controller.fmu", "{e}");
    assert!(e.message.contains(text), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_crash_before_arming_is_a_refusal_with_the_signal() {
    refused_before_arming(
        Misbehaviour::Segv,
        "the FMU host process ended before arming (signal: 11 (SIGSEGV)",
    );
}

#[test]
fn an_exit_before_arming_is_a_refusal_with_the_status() {
    refused_before_arming(
        Misbehaviour::Exit,
        "the FMU host process ended before arming (exit status: 3)",
    );
}

#[test]
fn a_hang_before_arming_is_a_refusal() {
    refused_before_arming(
        Misbehaviour::Hang,
        "the FMU host did not answer before arming",
    );
}

#[test]
fn a_contract_refusal_comes_back_from_the_host_naming_its_field() {
    let dir = temp_dir("fmu-isolated-refused-params");
    let fmu = foreign_fmu(&dir, Variant::Healthy);
    let mut cfg = hover_config(&dir, &fmu, "refused");
    cfg.fmu.as_mut().unwrap().parameters = vec![("kp_z".into(), ParameterValue::Real(20.0))];
    let e = match mac_adapter_fmu::load_isolated(&cfg, &host_options()) {
        Ok(_) => panic!("not refused"),
        Err(e) => e,
    };
    assert_eq!(e.field, "controller.parameters.kp_z", "{e}");
    assert!(
        e.message.contains("a PD parameter must be in [0, 10]"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
