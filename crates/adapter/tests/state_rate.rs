//! The adapter at the rate state arrives: lockstep over MAVLink/UDP against
//! mac-sim-vehicle sending state every 4 ms (250 Hz). With the default 2 kHz controller it
//! refuses to arm, naming both rates and the fix; with the fix applied it flies. The same
//! refusals in real time (1.6 kHz state; 50 Hz, too slow to ever be healthy) are in
//! `faults.rs`, on the loop's virtual clock.

use mac_adapter::flight_loop::StopReason;
use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mixing_adaptive::config::GainDesign;

const STATE_PERIOD: f64 = 0.004;

#[test]
fn refuses_to_arm_a_2_khz_controller_on_250_hz_state() {
    let dir = temp_dir("rate-refused");
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.loop_timing.flight_s = Some(2.0);
    let mut sim = sim_config(Clocking::Lockstep);
    sim.sample_period = STATE_PERIOD;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}");
    assert_eq!(
        report.stopped_by,
        StopReason::ArmRefused(
            "state arrives at 250 Hz, the controller runs at 2000 Hz: set controller.sample_period = 0.004 and controller.design = \"discrete\"".into()
        )
    );
    assert_eq!(report.flight_periods, 0);
    assert_eq!(report.arm_refusals, 1);
    assert!(!status.armed);
    assert_eq!(status.last_command, [0.0; 4]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn flies_on_250_hz_state_at_the_state_period_with_the_discrete_design() {
    let dir = temp_dir("rate-flies");
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.controller.sample_period = STATE_PERIOD;
    cfg.controller.design = GainDesign::Discrete;
    cfg.loop_timing.flight_s = Some(5.0);
    let mut sim = sim_config(Clocking::Lockstep);
    sim.sample_period = STATE_PERIOD;
    let (report, _) = fly(&sim, &mut cfg);
    println!("{report}");
    assert_eq!(report.stopped_by, StopReason::FlightDone);
    assert_eq!(report.flight_periods, 1250);
    assert_eq!(report.arm_refusals, 0);
    assert_eq!(report.failsafes, 0);
    std::fs::remove_dir_all(&dir).ok();
}
