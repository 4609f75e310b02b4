//! A foreign controller FMU (a PD hover controller in C, compiled and zipped by the test) with
//! the adapter's I/O contract flies a hover in lockstep against mac-sim-vehicle's engine; its
//! fault variants end in the failsafe with the FMU's message; FMUs that break the contract, and
//! parameters the FMU refuses, are refused before arming naming the variable.

mod common;

use common::*;
use mac_adapter_core::config::{AdapterConfig, Clocking, ParameterValue};
use mac_adapter_core::safety::Event;

/// The log's mode codes.
const FLYING: f64 = 2.0;
const FAILSAFE: f64 = 3.0;
use mac_test_support::adapter::*;
use mixing_adaptive::config::{CommandDelay, ReferenceSource};

/// A lockstep hover at the hold point for `flight_s`, with the foreign FMU of `v`.
fn hover_config(dir: &std::path::Path, v: Variant, flight_s: f64) -> AdapterConfig {
    let fmu = foreign_fmu(dir, v);
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join(format!("{v:?}.csv")));
    cfg.controller.reference = ReferenceSource::Inputs;
    cfg.loop_timing.flight_s = Some(flight_s);
    cfg.loop_timing.max_run_s = Some(flight_s + 10.0);
    let hover = cfg.controller.vehicle.hover_pwm();
    cfg.fmu = Some(section(&fmu, &[("hover", ParameterValue::Real(hover))]));
    cfg
}

#[test]
fn a_foreign_pd_fmu_flies_a_hover() {
    let _s = serial();
    let dir = temp_dir("fmu-foreign-hover");
    let mut cfg = hover_config(&dir, Variant::Healthy, 5.0);
    let report = fly_fmu(&sim_config(Clocking::Lockstep), &mut cfg).unwrap();
    println!("{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.flight_periods, 10_000);
    assert!(report.controller_fault.is_none());
    let l = Log::read(&dir.join("Healthy.csv"));
    let flying: Vec<usize> = (0..l.rows.len())
        .filter(|&i| l.rows[i][l.col("mode")] == FLYING)
        .collect();
    assert_eq!(flying.len(), 10_000);
    let last = &l.rows[*flying.last().unwrap()];
    let h = cfg.reference;
    for (name, want, tol) in [("x", h.x, 0.1), ("y", h.y, 0.1), ("z", h.z, 0.05)] {
        let v = last[l.col(&format!("m_{name}"))];
        assert!((v - want).abs() < tol, "{name} = {v}, hold {want}");
    }
    // The weights and estimates it does not give are NaN in the log; it has no candidates.
    assert_eq!(l.layout.candidates, 0);
    assert!(last[l.col("alpha_hat_pitch")].is_nan());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_foreign_fmu_flies_with_the_configured_delay_margin() {
    let _s = serial();
    let dir = temp_dir("fmu-foreign-margin");
    // From 1 s on the round trip is 1 ms (2 samples) longer (the commands are on time).
    let mut sim = sim_config(Clocking::Lockstep);
    sim.faults.timesync_extra_from_s = Some(1.0);
    sim.faults.timesync_extra_delay_s = 1e-3;
    // Without [controller] delay_margin the design stands its own delay (none): late.
    let mut cfg = hover_config(&dir, Variant::Healthy, 3.0);
    let report = fly_fmu(&sim, &mut cfg).unwrap();
    assert_eq!(report.failsafes, 1, "{report}");
    assert!(report.link_delay.late_replies >= 5, "{report}");
    // With 1.5 ms configured (3 samples) the same link is on time.
    let mut cfg = hover_config(&dir, Variant::Healthy, 3.0);
    cfg.fmu.as_mut().unwrap().delay_margin = Some(1.5e-3);
    let report = fly_fmu(&sim, &mut cfg).unwrap();
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.link_delay.late_replies, 0, "{report}");
    assert!(report.link_delay.longest_in_flight_s >= 1e-3, "{report}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_configured_margin_shorter_than_the_design_delay_is_refused() {
    let dir = temp_dir("fmu-foreign-short-margin");
    let mut cfg = hover_config(&dir, Variant::Healthy, 1.0);
    cfg.controller.command_delay = CommandDelay::Seconds(2e-3);
    cfg.fmu.as_mut().unwrap().delay_margin = Some(1e-3);
    let e = match mac_adapter_fmu::load(&cfg) {
        Ok(_) => panic!("a margin below the design delay was taken"),
        Err(e) => e,
    };
    assert_eq!(e.field, "controller.delay_margin", "{e}");
    assert!(e.message.contains("shorter than"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Flies the fault variant `v`: the failsafe comes 2 s into the flight with `message`.
fn fails_safe(v: Variant, message: &str) {
    let _s = serial();
    let dir = temp_dir(&format!("fmu-foreign-{v:?}"));
    let mut cfg = hover_config(&dir, v, 5.0);
    let report = fly_fmu(&sim_config(Clocking::Lockstep), &mut cfg).unwrap();
    println!("{report}");
    assert_eq!(report.failsafes, 1, "{report}");
    let why = report
        .controller_fault
        .as_deref()
        .expect("no controller fault");
    assert!(why.contains(message), "{why}");
    assert!(report.to_string().contains(message));
    let l = Log::read(&dir.join(format!("{v:?}.csv")));
    let events = l.values("event");
    let at = events
        .iter()
        .position(|e| *e == Event::FailsafeController.code() as f64)
        .expect("no controller failsafe in the log");
    // After 4000 healthy steps (2 s): the failsafe is the next period, and open loop.
    let flying = l.values("mode").iter().filter(|m| **m == FLYING).count();
    assert_eq!(flying, 4001, "periods flown before the failsafe");
    assert_eq!(l.rows[at][l.col("mode")], FAILSAFE);
    let pwm: Vec<f64> = (1..=4)
        .map(|i| l.rows[at][l.col(&format!("pwm_sent_{i}"))])
        .collect();
    assert!(pwm.iter().all(|p| p.is_finite() && *p == pwm[0]), "{pwm:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_nan_output_is_a_failsafe() {
    fails_safe(Variant::Nan, "u1 is NaN");
}

#[test]
fn fmi2_error_is_a_failsafe_with_the_fmus_message() {
    fails_safe(Variant::Error, "the altitude loop diverged (test fault)");
}

#[test]
fn fmi2_fatal_is_a_failsafe_with_the_fmus_message() {
    fails_safe(Variant::Fatal, "the model is corrupted (test fault)");
}

#[test]
fn fmi2_pending_is_a_failsafe_not_a_crash() {
    fails_safe(Variant::Pending, "panicked in the importer");
}

#[test]
fn a_step_over_the_budget_is_a_failsafe() {
    fails_safe(Variant::Slow, "over the budget");
}

/// `v` is refused before arming (nothing flies), with an error naming `field` and `text`.
fn refused(v: Variant, params: &[(&str, ParameterValue)], field: &str, text: &str) {
    let dir = temp_dir(&format!("fmu-refused-{v:?}-{}", params.len()));
    let mut cfg = hover_config(&dir, v, 1.0);
    // The period itself (the slow variant's 2 ms steps are over it).
    cfg.fmu.as_mut().unwrap().step_budget = 1.0;
    if !params.is_empty() {
        cfg.fmu.as_mut().unwrap().parameters =
            params.iter().map(|(n, x)| (n.to_string(), *x)).collect();
    }
    let e = match mac_adapter_fmu::load(&cfg) {
        Ok(_) => panic!("{v:?} was not refused"),
        Err(e) => e,
    };
    assert_eq!(e.field, field, "{e}");
    assert!(e.message.contains(text), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fmi2_pending_before_arming_is_a_refusal_not_a_crash() {
    refused(
        Variant::PendingAlways,
        &[],
        "controller.fmu",
        "made the importer panic before arming",
    );
}

#[test]
fn an_fmu_without_u4_is_refused_before_arming() {
    refused(
        Variant::MissingU4,
        &[],
        "controller.fmu",
        "u4: the FMU has no variable u4",
    );
}

#[test]
fn a_wrong_unit_is_refused_before_arming() {
    refused(
        Variant::WrongUnit,
        &[],
        "controller.fmu",
        "x: unit \"cm\", the contract needs \"m\"",
    );
}

#[test]
fn a_wrong_causality_is_refused_before_arming() {
    refused(
        Variant::WrongCausality,
        &[],
        "controller.fmu",
        "u1: causality",
    );
}

#[test]
fn parameters_the_fmu_refuses_are_refused_with_its_message() {
    refused(
        Variant::Healthy,
        &[("kp_z", ParameterValue::Real(20.0))],
        "controller.parameters.kp_z",
        "a PD parameter must be in [0, 10]",
    );
    refused(
        Variant::Healthy,
        &[("no_such_gain", ParameterValue::Real(1.0))],
        "controller.parameters.no_such_gain",
        "no variable 'no_such_gain'",
    );
}

#[test]
fn a_step_slower_than_the_budget_before_arming_is_refused() {
    refused(
        Variant::SlowAlways,
        &[],
        "controller.fmu_step_budget",
        "over the budget",
    );
}
