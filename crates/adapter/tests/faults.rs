//! Fault injection over loopback MAVLink in real time: stall → failsafe (latched, and resumed),
//! corrupted datagrams, 5 % loss with added delay, and refusing to arm on a stale stream.
//! The tests take a shared lock so only one real-time pair runs at a time on the 2 CI cores.

use mac_adapter_core::config::{Clocking, FailsafeAction, Recovery};
use mac_test_support::adapter::*;
use mixing_adaptive::config::ReferenceSource;

const TS: f64 = 5e-4;

fn hover_config(name: &str) -> (mac_adapter::AdapterConfig, std::path::PathBuf) {
    let dir = temp_dir(name);
    let log = dir.join("log.csv");
    let mut c = adapter_config(Clocking::Realtime, &log);
    c.controller.reference = ReferenceSource::Inputs; // hold the start point
                                                      // 50 ms: shared CI cores (and VM steal) give scheduling gaps of ~20 ms now and then.
    c.safety.stale_after_periods = 100;
    (c, dir)
}

/// Index of the first row in `mode`, if any.
fn first_in_mode(l: &Log, mode: f64) -> Option<usize> {
    l.values("mode").iter().position(|m| *m == mode)
}

#[test]
fn stall_triggers_failsafe_in_time_then_resumes() {
    let _g = serial();
    let (mut cfg, dir) = hover_config("stall-resume");
    cfg.loop_timing.max_run_s = Some(6.0); // the descent took the vehicle down a little: time to climb back
    cfg.safety.failsafe = FailsafeAction::Descend;
    cfg.safety.recovery = Recovery::Resume;
    cfg.safety.recover_after_healthy_s = 0.2;
    let mut sim = sim_config(Clocking::Realtime);
    sim.faults.stall_start_s = Some(1.0);
    sim.faults.stall_duration_s = 0.3;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    assert_eq!(report.failsafes, 1);
    assert_eq!(status.faults.stalls, 1);

    let l = Log::read(cfg.log.path.as_ref().unwrap());
    assert_eq!(l.rows.len() as u64, report.periods);
    let (t, fresh, mode) = (l.values("t"), l.values("fresh"), l.values("mode"));
    let f = first_in_mode(&l, 3.0).expect("no failsafe in the log");
    let last_fresh = (0..f).rev().find(|&i| fresh[i] == 1.0).unwrap();
    let reaction = t[f] - t[last_fresh];
    // Stale after N periods without a sample: failsafe on the (N+1)th.
    let n = cfg.safety.stale_after_periods as f64;
    assert!(
        (reaction - (n + 1.0) * TS).abs() < 1e-9,
        "failsafe {reaction} s after the last sample"
    );
    // Descend: equal PWM 0.95 × hover on every rotor while in failsafe.
    let hover = cfg.controller.vehicle.hover_pwm();
    let pwm1 = l.values("pwm_sent_1");
    let pwm4 = l.values("pwm_sent_4");
    assert!((pwm1[f] - 0.95 * hover).abs() < 1e-6 && pwm1[f] == pwm4[f]);
    // Recovery: back to flying once the stream is healthy for 0.2 s, and it stays so.
    let back = (f..mode.len())
        .find(|&i| mode[i] == 2.0)
        .expect("never resumed");
    let first_fresh_after = (f..back).find(|&i| fresh[i] == 1.0).unwrap();
    let wait = t[back] - t[first_fresh_after];
    assert!(
        (0.2 - TS - 1e-9..0.3).contains(&wait),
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
fn stall_with_cut_latches_and_disarms() {
    let _g = serial();
    let (mut cfg, dir) = hover_config("stall-latch");
    cfg.loop_timing.max_run_s = Some(2.0);
    cfg.safety.failsafe = FailsafeAction::Cut;
    cfg.safety.recovery = Recovery::Latch;
    let mut sim = sim_config(Clocking::Realtime);
    sim.faults.stall_start_s = Some(0.8);
    sim.faults.stall_duration_s = 0.2;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    assert_eq!(report.failsafes, 1);
    assert!(status.disarm_requests >= 1 && !status.armed);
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
    let _g = serial();
    let (mut cfg, dir) = hover_config("corrupt");
    cfg.loop_timing.flight_s = Some(2.0);
    cfg.loop_timing.max_run_s = Some(4.0);
    let mut sim = sim_config(Clocking::Realtime);
    sim.faults.corrupt_rate = 0.05;
    sim.faults.seed = 7;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    let seen = report.link.link.corrupt;
    let made = status.faults.corrupted;
    assert!(seen > 100, "only {seen} corrupt datagrams seen");
    // Every corrupted datagram was rejected (a few may still be in flight at the end).
    assert!(
        seen <= made && made - seen < 20,
        "seen {seen}, corrupted {made}"
    );
    assert_eq!(report.failsafes, 0);
    assert_eq!(report.bad_samples, 0);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    // From the first sample on (in real time the first period may come before any sample, and
    // then logs the default state, z = 0).
    let z = l.values("m_z");
    let first = l.values("fresh").iter().position(|f| *f == 1.0).unwrap();
    assert!(z[first..].iter().all(|z| (z - 0.45).abs() < 0.01));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn five_percent_loss_with_delay_still_hovers() {
    let _g = serial();
    let (mut cfg, dir) = hover_config("loss");
    cfg.loop_timing.flight_s = Some(3.0);
    cfg.loop_timing.max_run_s = Some(5.0);
    // 1 ms each way is 2–3 samples at 2 kHz, more than the undelayed design stands (the
    // adapter would fail safe on it): design for what the link measures, as a file does by
    // default.
    cfg.controller.command_delay = mixing_adaptive::config::CommandDelay::Auto;
    cfg.controller.design = mixing_adaptive::config::GainDesign::Discrete;
    let mut sim = sim_config(Clocking::Realtime);
    sim.faults.loss_rate = 0.05;
    sim.faults.delay_s = 0.001;
    sim.faults.seed = 3;
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    assert_eq!(report.failsafes, 0);
    assert_eq!(report.flight_periods, 6000);
    assert!(status.faults.lost_out > 100 && status.faults.lost_in > 100);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    let records = l.flight_records();
    let s = mixing_adaptive::closed_loop::summarise(&records, 0.0);
    assert!(s.xy_rms < 0.01 && s.z_max_error < 0.01, "{s:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn refuses_to_arm_on_a_stale_stream() {
    let _g = serial();
    let (mut cfg, dir) = hover_config("stale-arm");
    cfg.loop_timing.max_run_s = Some(1.5);
    cfg.safety.arm_after_healthy_s = 0.05;
    let mut sim = sim_config(Clocking::Realtime);
    cfg.safety.stale_after_periods = 20;
    // 20 ms of samples, 20 ms of silence, over and over: never healthy for 50 ms.
    sim.faults.stall_start_s = Some(0.02);
    sim.faults.stall_duration_s = 0.02;
    sim.faults.stall_repeat_s = Some(0.04);
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}\n{status:?}");
    assert!(status.faults.stalls > 10);
    assert_eq!(report.flight_periods, 0);
    assert_eq!(status.arm_requests, 0);
    assert!(!status.physics_running);
    let l = Log::read(cfg.log.path.as_ref().unwrap());
    assert!(l.values("mode").iter().all(|m| *m == 0.0));
    assert!(l.values("pwm_sent_1").iter().all(|p| *p == 0.0));
    assert!(l.values("fresh").contains(&1.0));
    std::fs::remove_dir_all(&dir).ok();
}
