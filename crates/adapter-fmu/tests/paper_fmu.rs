//! The packaged MixingAdaptiveController.fmu flies the paper's lockstep square against
//! mac-sim-vehicle's engine over MAVLink/UDP, and its flight log equals the linked core's bit
//! for bit (every column but the loop's own timing: lateness, compute time, round trip).
//! The FMU is dist/MixingAdaptiveController.fmu (`bash packaging/build_fmus.sh --linux64`).

mod common;

use common::*;
use mac_adapter_core::config::{AdapterConfig, Clocking};
use mac_adapter_sim::config::SimServerConfig;
use mac_test_support::adapter::*;
use mixing_adaptive::config::{CommandDelay, DELAY_MARGIN_SCAN};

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

/// A lockstep vehicle whose round trip grows by `extra_s` from 1 s of its time on (TIMESYNC
/// answers only: the commands are on time, so the flight itself is the same).
fn jittery_link(extra_s: f64) -> SimServerConfig {
    let mut sim = sim_config(Clocking::Lockstep);
    sim.faults.timesync_extra_from_s = Some(1.0);
    sim.faults.timesync_extra_delay_s = extra_s;
    sim
}

/// A 4 s lockstep square at 2 kHz designed for no command delay.
fn short_square(dir: &std::path::Path, name: &str) -> AdapterConfig {
    let mut cfg = square(dir, name, CommandDelay::Seconds(0.0));
    cfg.loop_timing.flight_s = Some(4.0);
    cfg
}

#[test]
fn the_packaged_fmu_stands_the_link_jitter_the_linked_core_stands() {
    let _s = serial();
    let dir = temp_dir("fmu-paper-jitter");
    // Replies 1 ms (2 samples) late: within what the core's undelayed 2 kHz design stands.
    let extra = 1e-3;
    let mut linked = short_square(&dir, "linked");
    let core = mixing_adaptive::Controller::new(&linked.controller_for(0)).unwrap();
    let stands = core.design().delay_margin_samples(DELAY_MARGIN_SCAN);
    let ts = linked.sample_period();
    assert!(
        stands as f64 * ts >= extra,
        "the core stands {stands} samples"
    );
    let (report, _) = fly(&jittery_link(extra), &mut linked);
    println!("linked core:\n{report}");
    assert_eq!(report.failsafes, 0, "{report}");
    let mut cfg = short_square(&dir, "fmu");
    cfg.fmu = Some(section(&packaged_fmu(), &[]));
    let fmu = fly_fmu(&jittery_link(extra), &mut cfg).unwrap();
    println!("FMU:\n{fmu}");
    // The jitter was there, and neither path counted it late.
    assert!(fmu.link_delay.longest_in_flight_s >= extra, "{fmu}");
    assert_eq!(fmu.link_delay.late_replies, 0, "{fmu}");
    assert_eq!(fmu.failsafes, 0, "{fmu}");
    assert_eq!(fmu.flight_periods, report.flight_periods);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_packaged_fmu_reports_its_margin_and_the_file_may_not_give_another() {
    use mac_adapter_core::controller::FlightController;
    let dir = temp_dir("fmu-paper-margin");
    let mut cfg = short_square(&dir, "fmu");
    cfg.controller.command_delay = CommandDelay::Seconds(1e-3);
    cfg.fmu = Some(section(&packaged_fmu(), &[]));
    // Designed for 2 samples: the FMU's margin is the linked core's for that design.
    let (fmu, designed) = mac_adapter_fmu::load(&cfg).unwrap();
    assert_eq!(designed, 2);
    let core = mixing_adaptive::Controller::new(&cfg.controller_for(2)).unwrap();
    let stands = core.design().delay_margin_samples(DELAY_MARGIN_SCAN);
    assert!(stands > 2, "{stands}");
    assert_eq!(fmu.delay_margin_samples(DELAY_MARGIN_SCAN), stands);
    cfg.fmu.as_mut().unwrap().delay_margin = Some(0.002);
    let e = match mac_adapter_fmu::load(&cfg) {
        Ok(_) => panic!("a second margin was taken"),
        Err(e) => e,
    };
    assert_eq!(e.field, "controller.delay_margin", "{e}");
    assert!(e.message.contains("the FMU reports"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_fmi3_packaged_fmu_flies_bit_for_bit_like_the_fmi2_one() {
    let _s = serial();
    let dir = temp_dir("fmu-paper-fmi3");
    let sim = sim_config(Clocking::Lockstep);
    let mut logs = Vec::new();
    for (name, fmu) in [("fmi2", packaged_fmu()), ("fmi3", packaged_fmu3())] {
        // The first leg and the turn into the second: the mixing weights move.
        let mut cfg = square(&dir, name, CommandDelay::Seconds(1e-3));
        cfg.loop_timing.flight_s = Some(30.0);
        cfg.fmu = Some(section(&fmu, &[]));
        let report = fly_fmu(&sim, &mut cfg).unwrap();
        println!("{name}:\n{report}");
        assert_eq!(report.failsafes, 0, "{report}");
        assert_eq!(report.flight_periods, 60_000);
        logs.push(Log::read(&dir.join(format!("{name}.csv"))));
    }
    assert_eq!(logs[0].layout.candidates, 7);
    same_flight(&logs[0], &logs[1]);
    std::fs::remove_dir_all(&dir).ok();
}
