//! The packaged MixingAdaptiveController.fmu flies the paper's lockstep square against
//! mac-sim-vehicle's engine over MAVLink/UDP, and its flight log equals the linked core's bit
//! for bit (every column but the loop's own timing: lateness, compute time, round trip).
//! The FMU is dist/MixingAdaptiveController.fmu (`bash packaging/build_fmus.sh --linux64`).

mod common;

use common::*;
use mac_adapter_core::config::{AdapterConfig, Clocking};
use mac_test_support::adapter::*;
use mixing_adaptive::config::CommandDelay;

/// Columns that time the loop, not the controller: they differ from run to run.
const TIMING: [&str; 3] = ["lateness_us", "compute_us", "round_trip_ms"];

fn square(dir: &std::path::Path, name: &str, delay: CommandDelay) -> AdapterConfig {
    let mut cfg = adapter_config(Clocking::Lockstep, &dir.join(format!("{name}.csv")));
    cfg.loop_timing.flight_s = Some(93.0);
    cfg.controller.command_delay = delay;
    // "auto": the lockstep link answers at once, the actuation's 1 ms makes the design 2
    // samples (the FMU is instantiated anew for them before arming).
    if delay == CommandDelay::Auto {
        cfg.delay.actuation_s = 1e-3;
    }
    cfg
}

/// Every row of the two logs, every column but [`TIMING`], bit for bit.
fn same_flight(linked: &Log, fmu: &Log) {
    assert_eq!(linked.header, fmu.header);
    assert_eq!(linked.rows.len(), fmu.rows.len());
    let compared: Vec<usize> = (0..linked.header.len())
        .filter(|&c| !TIMING.contains(&linked.header[c].as_str()))
        .collect();
    for (k, (a, b)) in linked.rows.iter().zip(&fmu.rows).enumerate() {
        for &c in &compared {
            assert!(
                a[c].to_bits() == b[c].to_bits() || (a[c].is_nan() && b[c].is_nan()),
                "row {k}, column {}: linked {} FMU {}",
                linked.header[c],
                a[c],
                b[c]
            );
        }
    }
}

fn fly_both(delay: CommandDelay, name: &str) {
    let _s = serial();
    let dir = temp_dir(&format!("fmu-paper-{name}"));
    let sim = sim_config(Clocking::Lockstep);
    let mut linked = square(&dir, "linked", delay);
    let (report, _) = fly(&sim, &mut linked);
    println!("linked core:\n{report}");
    assert_eq!(report.flight_periods, 186_000);
    let mut cfg = square(&dir, "fmu", delay);
    cfg.fmu = Some(section(&packaged_fmu(), &[]));
    let fmu = fly_fmu(&sim, &mut cfg).unwrap();
    println!("FMU:\n{fmu}");
    assert_eq!(fmu.flight_periods, 186_000);
    assert_eq!(fmu.failsafes, 0);
    assert_eq!(
        fmu.link_delay.design_samples,
        report.link_delay.design_samples
    );
    if delay == CommandDelay::Auto {
        assert_eq!(fmu.link_delay.design_samples, 2);
    }
    same_flight(
        &Log::read(&dir.join("linked.csv")),
        &Log::read(&dir.join("fmu.csv")),
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_packaged_fmu_flies_the_square_bit_for_bit_like_the_linked_core() {
    fly_both(CommandDelay::Seconds(0.0), "square");
}

#[test]
fn with_a_measured_delay_the_fmu_is_instantiated_for_it_before_arming() {
    fly_both(CommandDelay::Auto, "auto");
}
