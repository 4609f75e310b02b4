//! The FMU host's cost at 2 kHz: one period's controller step (inputs in, doStep, outputs out)
//! in process and through the host process, paced at the loop's 0.5 ms period so the host is
//! woken from its wait as in flight. Prints p50/p99/max of each and the added latency as a
//! table for docs/src/performance.md.
//!
//!     cargo bench -p mac-adapter-fmu --bench isolation
//!
//! The controller is the foreign PD controller (tests/foreign, compiled with cc): its step is a
//! few hundred nanoseconds, so the difference is the isolation's own round trip.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{foreign_fmu, section, Variant};
use mac_adapter_core::config::{AdapterConfig, Clocking, ParameterValue};
use mac_adapter_core::controller::FlightController;
use mac_adapter_fmu::fmu_controller::at_the_hold_point;
use mac_adapter_fmu::HostOptions;
use std::time::{Duration, Instant};

/// Periods timed per path (10 s at 2 kHz), after a warm-up second.
const PERIODS: usize = 20_000;
const WARM_UP: usize = 2_000;

struct Summary {
    p50_us: f64,
    p99_us: f64,
    max_us: f64,
}

/// Steps `ctrl` once a period for `WARM_UP + PERIODS` periods; the times of the last `PERIODS`.
fn paced_steps(ctrl: &mut impl FlightController, cfg: &AdapterConfig) -> Summary {
    let ts = Duration::from_secs_f64(cfg.sample_period());
    let (m, r) = at_the_hold_point(cfg);
    let mut times = Vec::with_capacity(PERIODS);
    let start = Instant::now();
    for k in 0..WARM_UP + PERIODS {
        let due = start + ts * k as u32;
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        let t = Instant::now();
        if let Err(e) = ctrl.step(&m, &r, None) {
            panic!("the step failed at period {k}: {e}");
        }
        if k >= WARM_UP {
            times.push(t.elapsed().as_secs_f64() * 1e6);
        }
    }
    times.sort_by(f64::total_cmp);
    Summary {
        p50_us: times[times.len() / 2],
        p99_us: times[times.len() * 99 / 100],
        max_us: times[times.len() - 1],
    }
}

fn main() {
    let dir = std::env::temp_dir().join(format!("mac-fmu-isolation-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fmu = foreign_fmu(&dir, Variant::Healthy);
    let mut cfg = AdapterConfig::default();
    // Lockstep rules (the host's CPU time, the lockstep timeout): a preempted period on a
    // shared machine is measured, not turned into a failsafe that ends the run.
    cfg.loop_timing.mode = Clocking::Lockstep;
    let hover = cfg.controller.vehicle.hover_pwm();
    let mut s = section(&fmu, &[("hover", ParameterValue::Real(hover))]);
    s.step_budget = 100.0;
    cfg.fmu = Some(s);
    let (mut inside, _) = mac_adapter_fmu::load(&cfg).unwrap();
    let a = paced_steps(&mut inside, &cfg);
    drop(inside);
    let opts = HostOptions {
        exe: env!("CARGO_BIN_EXE_mac-adapter-fmu").into(),
        abandon: None,
    };
    let (mut isolated, _) = mac_adapter_fmu::load_isolated(&cfg, &opts).unwrap();
    let b = paced_steps(&mut isolated, &cfg);
    drop(isolated);
    println!("| step at 2 kHz ({PERIODS} periods) | p50 | p99 | max |\n|---|---|---|---|");
    for (name, s) in [("in process", &a), ("through the FMU host", &b)] {
        println!(
            "| {name} | {:.1} µs | {:.1} µs | {:.1} µs |",
            s.p50_us, s.p99_us, s.max_us
        );
    }
    println!(
        "| added by the host | {:.1} µs | {:.1} µs | |",
        b.p50_us - a.p50_us,
        b.p99_us - a.p99_us
    );
    std::fs::remove_dir_all(&dir).ok();
}
