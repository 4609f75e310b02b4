//! `rate-table`: the paper's 93 s square flown in one process (core + plant, no FMI) with the
//! controller sampling at 100, 250, 500, 1000 and 2000 Hz, for `design = "paper"` and
//! `design = "discrete"`. Prints the README's tracking table (Markdown) and why each refused
//! configuration is refused. The plant integrates at its own step (≤ 0.5 ms RK4 sub-steps);
//! the controller's PWM is held between its samples (zero-order hold). Then the same with one
//! sample of delay, and each design's delay margin in whole samples.
//!
//! Usage: rate-table [--duration SECONDS]

use mixing_adaptive::closed_loop::{run, summarise, ClosedLoopConfig};
use mixing_adaptive::config::GainDesign;
use mixing_adaptive::control::controller::Controller;
use std::process::ExitCode;

const RATES_HZ: [f64; 5] = [100.0, 250.0, 500.0, 1000.0, 2000.0];
const DESIGNS: [GainDesign; 2] = [GainDesign::Discrete, GainDesign::Paper];
/// The delay-margin scan: tracking that still counts as flying, and how far it looks.
const MARGIN_XY_MM: f64 = 20.0;
const MAX_DELAY_SAMPLES: usize = 40;

fn parse_duration() -> Result<Option<f64>, String> {
    let mut args = std::env::args().skip(1);
    let mut duration = None;
    while let Some(flag) = args.next() {
        match flag.as_str() {
            "--duration" => {
                let v = args.next().ok_or("--duration needs a value")?;
                let d: f64 = v
                    .parse()
                    .map_err(|_| format!("--duration: '{v}' is not a number"))?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(format!("--duration: {d} must be > 0"));
                }
                duration = Some(d);
            }
            "-h" | "--help" => return Err("usage: rate-table [--duration SECONDS]".into()),
            other => return Err(format!("unknown option '{other}' (see --help)")),
        }
    }
    Ok(duration)
}

const HEADER: &str = "| state rate | design | x-y RMS (mm) | z RMS (mm) | max tilt (deg) | saturated | 1/J estimate at the end, pitch / roll (error) |\n|---:|---|---:|---:|---:|---:|---:|";

/// One table row: the flight's metrics, or `Err` with why the configuration was refused.
fn row(cfg: &ClosedLoopConfig, rate: f64, name: &str) -> Result<String, String> {
    let records = run(cfg).map_err(|e| e.to_string())?;
    let s = summarise(&records, 0.0);
    let v = &cfg.plant.vehicle;
    let error = |hat: f64, j: f64| 100.0 * (hat * j - 1.0);
    Ok(format!(
        "| {rate:.0} Hz | {name} | {:.2} | {:.3} | {:.2} | {:.1} % | {:.2} / {:.2} ({:+.1} % / {:+.1} %) |",
        1e3 * s.xy_rms,
        1e3 * s.z_rms,
        s.max_tilt.to_degrees(),
        100.0 * s.saturated_fraction,
        s.final_alpha_hat_pitch,
        s.final_alpha_hat_roll,
        error(s.final_alpha_hat_pitch, v.jy),
        error(s.final_alpha_hat_roll, v.jx),
    ))
}

fn main() -> ExitCode {
    let duration = match parse_duration() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("rate-table: {e}");
            return ExitCode::from(2);
        }
    };
    let config = |rate: f64, design: GainDesign, delay: usize| {
        let mut cfg = ClosedLoopConfig::default();
        cfg.controller.sample_period = 1.0 / rate;
        cfg.controller.design = design;
        cfg.duration = duration;
        cfg.command_delay_steps = delay;
        cfg
    };
    let mut refusals = Vec::new();
    println!("{HEADER}");
    for rate in RATES_HZ {
        for design in DESIGNS {
            let name = design.name().trim_matches('"');
            match row(&config(rate, design, 0), rate, name) {
                Ok(line) => println!("{line}"),
                Err(e) => {
                    println!("| {rate:.0} Hz | {name} | refused | | | | |");
                    refusals.push(format!("- {rate:.0} Hz, {name}: {e}"));
                }
            }
        }
    }
    if !refusals.is_empty() {
        println!("\nRefused:\n{}", refusals.join("\n"));
    }
    println!("\nOne sample of delay (each command reaches the plant one sample after the state it answers):\n\n{HEADER}");
    for rate in RATES_HZ {
        let name = "discrete";
        match row(&config(rate, GainDesign::Discrete, 1), rate, name) {
            Ok(line) => println!("{line}"),
            Err(e) => println!("| {rate:.0} Hz | {name} | refused: {e} | | | | |"),
        }
    }
    println!("\nDelay margin: the longest delay, in whole samples, that still flies the square (x-y RMS < {MARGIN_XY_MM} mm, no saturated sample):\n");
    println!("| state rate | design | flies with | fails with |\n|---:|---|---:|---:|");
    for rate in RATES_HZ {
        for design in DESIGNS {
            let name = design.name().trim_matches('"');
            if Controller::new(&config(rate, design, 0).controller).is_err() {
                continue;
            }
            let flies = |d: usize| {
                run(&config(rate, design, d)).is_ok_and(|r| {
                    let s = summarise(&r, 0.0);
                    s.xy_rms < MARGIN_XY_MM * 1e-3 && s.saturated_samples == 0
                })
            };
            let ms = |d: usize| 1e3 * d as f64 / rate;
            match (0..=MAX_DELAY_SAMPLES).find(|&d| !flies(d)) {
                Some(0) => println!("| {rate:.0} Hz | {name} | — | 0 |"),
                Some(d) => println!(
                    "| {rate:.0} Hz | {name} | {} ({:.1} ms) | {d} ({:.1} ms) |",
                    d - 1,
                    ms(d - 1),
                    ms(d)
                ),
                None => println!("| {rate:.0} Hz | {name} | {MAX_DELAY_SAMPLES} or more | |"),
            }
        }
    }
    ExitCode::SUCCESS
}
