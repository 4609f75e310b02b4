//! End to end: mac-sim-vehicle's engine and the adapter over MAVLink/UDP on loopback, lockstep,
//! the paper's 93 s square. Checks tracking and estimates from the flight log, that the log has
//! every period and the two shutdown rows (speed is the benchmark's: bench/realtime.sh).

use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mixing_adaptive::closed_loop::summarise;

#[test]
fn paper_square_in_lockstep_over_mavlink() {
    let dir = temp_dir("square");
    let log = dir.join("square.csv");
    let mut cfg = adapter_config(Clocking::Lockstep, &log);
    cfg.loop_timing.flight_s = Some(93.0);
    let sim = sim_config(Clocking::Lockstep);
    let (report, status) = fly(&sim, &mut cfg);
    println!("{report}");
    assert_eq!(report.flight_periods, 186_000);
    assert_eq!(report.failsafes, 0);
    assert_eq!(report.log.dropped, 0);

    let l = Log::read(&log);
    assert_eq!(l.rows.len() as u64, report.periods, "log misses periods");
    assert_eq!(report.log.written, report.periods + 2);
    // The final zero and disarm commands are in the log.
    assert_eq!(l.shutdown_values("event"), vec![16.0, 17.0]);
    assert_eq!(l.shutdown_values("arm_request"), vec![0.0, -1.0]);
    assert_eq!(l.shutdown_values("pwm_sent_1"), vec![0.0, 0.0]);
    let ks = l.values("k");
    assert!(ks.iter().enumerate().all(|(i, k)| *k == i as f64));

    let records = l.flight_records();
    assert_eq!(records.len(), 186_000);
    let s = summarise(&records, 0.0);
    let truth = 1.0 / 0.03;
    println!("{s:?}");
    for a in [s.final_alpha_hat_pitch, s.final_alpha_hat_roll] {
        assert!((a - truth).abs() < 0.05 * truth, "estimate {a} vs {truth}");
    }
    assert!(s.xy_rms < 0.02, "x–y RMS {} m", s.xy_rms);
    assert!(s.z_max_error < 0.02, "z error {} m", s.z_max_error);
    // The vehicle saw the last command as motors off and was disarmed.
    assert_eq!(status.last_command, [0.0; 4]);
    assert!(!status.armed);
    std::fs::remove_dir_all(&dir).ok();
}
