//! The safety rules about time, at their default limits: stall → failsafe on the period the
//! rule names (latched, and resumed), 5 % loss with added delay, refusing to arm on a stream
//! that is never healthy for long enough, and on state slower than the controller. The
//! real-time loop runs on its virtual clock against the plant behind a scripted link
//! ([`fly_scripted`]), so each test passes or fails on the code alone, whatever else the
//! machine runs. Corrupted datagrams cross a real MAVLink socket, in lockstep.

use mac_adapter::flight_loop::StopReason;
use mac_adapter_core::config::{Clocking, FailsafeAction, Recovery};
use mac_adapter_sim::scripted_link::LinkScript;
use mac_test_support::adapter::*;
use mixing_adaptive::config::{CommandDelay, GainDesign, ReferenceSource};

const TS: f64 = 5e-4;

/// A hover at the start point, real-time rules, default limits.
fn hover_config(name: &str) -> (mac_adapter::AdapterConfig, std::path::PathBuf) {
    let dir = temp_dir(name);
    let mut c = scripted_config(&dir.join("log.csv"));
    c.controller.reference = ReferenceSource::Inputs;
    (c, dir)
}

/// Index of the first row in `mode`, if any.
fn first_in_mode(l: &Log, mode: f64) -> Option<usize> {
    l.values("mode").iter().position(|m| *m == mode)
}

/// A 2 kHz stream silent for `duration` s from `start` s (vehicle time).
fn stalled_once(start: f64, duration: f64) -> LinkScript {
    let mut s = LinkScript::clean(TS);
    s.stall_start_s = Some(start);
    s.stall_duration_s = duration;
    s
}

#[test]
fn stall_triggers_failsafe_in_time_then_resumes() {
    let (mut cfg, dir) = hover_config("stall-resume");
    cfg.loop_timing.max_run_s = Some(6.0); // the descent took the vehicle down a little: time to climb back
    cfg.safety.failsafe = FailsafeAction::Descend;
    cfg.safety.recovery = Recovery::Resume;
    cfg.safety.recover_after_healthy_s = 0.2;
    let (report, counters) = fly_scripted(&cfg, stalled_once(1.0, 0.3));
    println!("{report}\n{counters:?}");
    assert_eq!(report.failsafes, 1);
    assert_eq!(counters.withheld, 600, "0.3 s of 2 kHz samples withheld");

    let l = Log::read(cfg.log.path.as_ref().unwrap());
    assert_eq!(l.rows.len() as u64, report.periods);
    let (t, fresh, mode) = (l.values("t"), l.values("fresh"), l.values("mode"));
    let f = first_in_mode(&l, 3.0).expect("no failsafe in the log");
    let last_fresh = (0..f).rev().find(|&i| fresh[i] == 1.0).unwrap();
    // Stale after N periods without a sample: failsafe on the (N+1)th, N the default 20.
    assert_eq!(cfg.safety.stale_after_periods, 20);
    let n = cfg.safety.stale_after_periods as usize;
    assert_eq!(
        f - last_fresh,
        n + 1,
        "failsafe {} periods after the last sample",
        f - last_fresh
    );
    assert!(mode[last_fresh..f].iter().all(|m| *m == 2.0));
    // Descend: equal PWM 0.95 × hover on every rotor while in failsafe.
    let hover = cfg.controller.vehicle.hover_pwm();
    let pwm1 = l.values("pwm_sent_1");
    let pwm4 = l.values("pwm_sent_4");
    assert!((pwm1[f] - 0.95 * hover).abs() < 1e-6 && pwm1[f] == pwm4[f]);
    // Recovery: back to flying once the stream is healthy for 0.2 s (400 periods), and it
    // stays so.
    let back = (f..mode.len())
        .find(|&i| mode[i] == 2.0)
        .expect("never resumed");
    let first_fresh_after = (f..back).find(|&i| fresh[i] == 1.0).unwrap();
    let wait = t[back] - t[first_fresh_after];
    assert!(
        (0.2 - TS - 1e-9..0.2 + TS + 1e-9).contains(&wait),
        "resumed {wait} s after the stream returned"
    );
    assert!(mode[back..].iter().all(|m| *m == 2.0));
    // And the vehicle is back at the set point.
    let z = l.values("m_z");
    assert!(
        (z[z.len() - 1] - 0.45).abs() < 0.02,
        "final z {}",
        z[z.len() - 1]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_silence_shorter_than_the_limit_is_ridden_through() {
    // 20 periods without a sample is the most the default allows: no failsafe.
    let (mut cfg, dir) = hover_config("stall-short");
    cfg.loop_timing.max_run_s = Some(2.0);
    let (report, counters) = fly_scripted(&cfg, stalled_once(1.0, 19.0 * TS));
    println!("{report}\n{counters:?}");
    assert_eq!(counters.withheld, 19);
    assert_eq!(report.failsafes, 0, "{report}");
    assert!(report.flight_periods > 3000, "{report}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stall_with_cut_latches_and_disarms() {
    let (mut cfg, dir) = hover_config("stall-latch");
    cfg.loop_timing.max_run_s = Some(2.0);
    cfg.safety.failsafe = FailsafeAction::Cut;
    cfg.safety.recovery = Recovery::Latch;
    let (report, counters) = fly_scripted(&cfg, stalled_once(0.8, 0.2));
    println!("{report}\n{counters:?}");
    assert_eq!(report.failsafes, 1);
    assert!(counters.disarm_requests >= 1 && !counters.armed_at_end);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    let f = first_in_mode(&l, 3.0).expect("no failsafe");
    let mode = l.values("mode");
    let pwm = l.values("pwm_sent_1");
    assert!(
        mode[f..].iter().all(|m| *m == 3.0),
        "failsafe did not latch"
    );
    assert!(pwm[f..].iter().all(|p| *p == 0.0), "motors not cut");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn corrupted_datagrams_are_counted_and_ignored() {
    // Over a real socket, in lockstep: a corrupted sample is re-sent by the vehicle, so the
    // stream never goes stale and every corrupted datagram is there to be counted.
    let dir = temp_dir("corrupt");
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join("log.csv"));
    cfg.controller.reference = ReferenceSource::Inputs;
    cfg.loop_timing.flight_s = Some(2.0);
    let mut sim = sim_config(Clocking::Lockstep);
    sim.faults.corrupt_rate = 0.05;
    sim.faults.seed = 7;
    sim.resend_after_s = 0.002;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    let seen = report.link.link.corrupt;
    let made = status.faults.corrupted;
    assert!(seen > 100, "only {seen} corrupt datagrams seen");
    // Every corrupted datagram was rejected (the last few may still be in flight at the end).
    assert!(
        seen <= made && made - seen < 20,
        "seen {seen}, corrupted {made}"
    );
    assert_eq!(report.failsafes, 0);
    assert_eq!(report.bad_samples, 0);
    assert_eq!(report.flight_periods, 4000);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    let z = l.values("m_z");
    assert!(z.iter().all(|z| (z - 0.45).abs() < 0.01));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn five_percent_loss_with_delay_still_hovers() {
    let (mut cfg, dir) = hover_config("loss");
    cfg.loop_timing.flight_s = Some(3.0);
    cfg.loop_timing.max_run_s = Some(5.0);
    // 1 ms each way is 2 samples at 2 kHz, more than the undelayed design stands (the
    // adapter would fail safe on it): design for what the link measures, as a file does by
    // default.
    cfg.controller.command_delay = CommandDelay::Auto;
    cfg.controller.design = GainDesign::Discrete;
    let mut script = LinkScript::clean(TS);
    script.loss_rate = 0.05;
    script.delay_periods = 2;
    script.seed = 3;
    let (report, counters) = fly_scripted(&cfg, script);
    println!("{report}\n{counters:?}");
    assert_eq!(report.failsafes, 0, "{report}");
    assert_eq!(report.flight_periods, 6000);
    assert!(
        counters.lost_out > 100 && counters.lost_in > 100,
        "{counters:?}"
    );
    assert!(report.link_delay.design_samples >= 4, "{report}");
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    let records = l.flight_records();
    let s = mixing_adaptive::closed_loop::summarise(&records, 0.0);
    assert!(s.xy_rms < 0.01 && s.z_max_error < 0.01, "{s:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn refuses_to_arm_on_a_stale_stream() {
    let (mut cfg, dir) = hover_config("stale-arm");
    cfg.loop_timing.max_run_s = Some(1.5);
    cfg.safety.arm_after_healthy_s = 0.05;
    // 20 ms of samples, 20 ms of silence, over and over: never healthy for 50 ms.
    let mut script = stalled_once(0.02, 0.02);
    script.stall_repeat_s = Some(0.04);
    let (report, counters) = fly_scripted(&cfg, script);
    println!("{report}\n{counters:?}");
    assert!(counters.withheld > 10 * 40, "{counters:?}");
    assert_eq!(report.stopped_by, StopReason::RunLimit);
    assert_eq!(report.flight_periods, 0);
    assert_eq!(counters.arm_requests, 0);
    assert!(!counters.physics_ran);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    assert!(l.values("mode").iter().all(|m| *m == 0.0));
    assert!(l.values("pwm_sent_1").iter().all(|p| *p == 0.0));
    assert!(l.values("fresh").contains(&1.0));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn refuses_to_arm_on_state_slower_than_the_controller_and_names_the_rate() {
    // The refusal a loaded machine provokes over a socket, from a vehicle that is slow on its
    // own clock: 1.6 kHz state for the 2 kHz controller.
    let (mut cfg, dir) = hover_config("rate-1600");
    cfg.loop_timing.max_run_s = Some(2.0);
    let (report, counters) = fly_scripted(&cfg, LinkScript::clean(6.25e-4));
    println!("{report}");
    assert_eq!(
        report.stopped_by,
        StopReason::ArmRefused(
            "state arrives at 1600 Hz, the controller runs at 2000 Hz: set controller.sample_period = 0.000625 and controller.design = \"discrete\"".into()
        )
    );
    assert_eq!((report.flight_periods, report.arm_refusals), (0, 1));
    assert_eq!(counters.arm_requests, 0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn says_why_it_cannot_arm_on_state_too_slow_to_ever_be_healthy() {
    // 50 Hz against the default 20 periods of 0.5 ms: never healthy; the adapter says so
    // instead of waiting for ever.
    let (mut cfg, dir) = hover_config("rate-never-healthy");
    cfg.loop_timing.max_run_s = Some(10.0);
    let (report, counters) = fly_scripted(&cfg, LinkScript::clean(0.02));
    println!("{report}");
    assert_eq!(
        report.stopped_by,
        StopReason::ArmRefused(
            "state arrives at 50 Hz, the controller runs at 2000 Hz: set controller.sample_period = 0.02 and controller.design = \"discrete\"".into()
        )
    );
    assert_eq!(report.flight_periods, 0);
    assert!(!counters.armed_at_end && counters.arm_requests == 0);
    std::fs::remove_dir_all(&dir).ok();
}
