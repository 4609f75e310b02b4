//! The paper's 93 s square with state at 250 Hz over MAVLink/UDP, lockstep against
//! mac-sim-vehicle: controller.sample_period = 0.004, design = "discrete".
//!
//! Bound: the in-process loop flies this square at 250 Hz with 7.88 mm x-y RMS (README,
//! "Rate-aware design", from `rate-table`). Lockstep over MAVLink is the same sampled loop (one
//! command per sample, held for the sample period), except that state crosses the wire as f32
//! (≈ 1e-7 m at these positions) and the plant is the simulated vehicle's: the RMS must be that
//! of the in-process loop within 5 % (7.49 … 8.27 mm; measured: 7.876 mm).

use mac_adapter::flight_loop::StopReason;
use mac_adapter_core::config::Clocking;
use mac_test_support::adapter::*;
use mixing_adaptive::closed_loop::summarise;
use mixing_adaptive::config::GainDesign;

const IN_PROCESS_XY_RMS: f64 = 7.88e-3;

#[test]
fn paper_square_with_250_hz_state_over_mavlink() {
    let dir = temp_dir("square-250hz");
    let log = dir.join("square.csv");
    let mut cfg = adapter_config(Clocking::Lockstep, &log);
    cfg.controller.sample_period = 0.004;
    cfg.controller.design = GainDesign::Discrete;
    cfg.loop_timing.flight_s = Some(93.0);
    let mut sim = sim_config(Clocking::Lockstep);
    sim.sample_period = 0.004;
    let (report, _) = fly(&sim, &mut cfg);
    println!("{report}");
    assert_eq!(report.stopped_by, StopReason::FlightDone);
    assert_eq!(report.flight_periods, 23_250);
    assert_eq!(report.failsafes, 0);

    let s = summarise(&Log::read(&log).flight_records(), 0.0);
    println!("{s:?}");
    assert!(
        (s.xy_rms - IN_PROCESS_XY_RMS).abs() < 0.05 * IN_PROCESS_XY_RMS,
        "x–y RMS {} m vs {IN_PROCESS_XY_RMS} m in process",
        s.xy_rms
    );
    assert!(s.z_max_error < 0.02, "z error {} m", s.z_max_error);
    assert!(
        s.saturated_fraction < 0.01,
        "saturated {}",
        s.saturated_fraction
    );
    std::fs::remove_dir_all(&dir).ok();
}
