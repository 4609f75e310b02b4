//! `rate-table`: the paper's 93 s square flown in one process (core + plant, no FMI) with the
//! controller sampling at 100, 250, 500, 1000 and 2000 Hz, for `design = "paper"` and
//! `design = "discrete"`. Prints the README's tracking table (Markdown) and why each refused
//! configuration is refused. The plant integrates at its own step (≤ 0.5 ms RK4 sub-steps);
//! the controller's PWM is held between its samples (zero-order hold). Then the same with one
//! sample of delay, and each design's delay margin in whole samples.
//!
//! Last, the delay-aware designs (`command_delay`) against the delay they were designed for
//! and the actual delays around it.
//!
//! Usage: rate-table [--duration SECONDS] [--delay-only]

#![deny(rustdoc::broken_intra_doc_links)]

use mixing_adaptive::closed_loop::{run, summarise, ClosedLoopConfig};
use mixing_adaptive::config::{CommandDelay, GainDesign};
use mixing_adaptive::control::controller::Controller;
use mixing_adaptive::control::delay::delay_samples;
use std::process::ExitCode;

const RATES_HZ: [f64; 5] = [100.0, 250.0, 500.0, 1000.0, 2000.0];
const DESIGNS: [GainDesign; 2] = [GainDesign::Discrete, GainDesign::Paper];
/// The delay-margin scan: tracking that still counts as flying, and how far it looks.
const MARGIN_XY_MM: f64 = 20.0;
const MAX_DELAY_SAMPLES: usize = 40;
/// The delay-aware rows: (state rate, design, delay designed for in s).
const DELAY_ROWS: [(f64, GainDesign, f64); 8] = [
    (100.0, GainDesign::Discrete, 0.03),
    (250.0, GainDesign::Discrete, 0.012),
    (500.0, GainDesign::Discrete, 0.01),
    (1000.0, GainDesign::Discrete, 0.01),
    (2000.0, GainDesign::Discrete, 0.005),
    (2000.0, GainDesign::Paper, 0.005),
    (2000.0, GainDesign::Paper, 0.001),
    (2000.0, GainDesign::Paper, 0.0005),
];
/// How far past the design delay the scan looks, in samples.
const SCAN_PAST_DESIGN: usize = 12;

const USAGE: &str = "\
Usage: rate-table [--duration SECONDS] [--delay-only]

Flies the paper's square in process at each state rate and gain design, and prints the Markdown
tables of the rate-aware and delay-aware designs.

  --duration SECONDS  length of each flight (default: the square's 93 s)
  --delay-only        only the table of flights with command delay
  -h, --help          this text";

/// (duration, delay only), or `None` when the user asked for the usage text.
fn parse_args() -> Result<Option<(Option<f64>, bool)>, String> {
    let mut args = std::env::args().skip(1);
    let mut duration = None;
    let mut delay_only = false;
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
            "--delay-only" => delay_only = true,
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown option '{other}' (see --help)")),
        }
    }
    Ok(Some((duration, delay_only)))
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
    let (duration, delay_only) = match parse_args() {
        Ok(Some(d)) => d,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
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
    if delay_only {
        delay_aware_table(&config);
        return ExitCode::SUCCESS;
    }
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
    delay_aware_table(&config);
    ExitCode::SUCCESS
}

/// The delay-aware designs against the delay they were designed for and the delays around it.
fn delay_aware_table(config: &dyn Fn(f64, GainDesign, usize) -> ClosedLoopConfig) {
    println!("\nDelay-aware design (`command_delay`): each row is designed for one delay and flown with every actual delay from 0 up; it flies where x-y RMS < {MARGIN_XY_MM} mm with no saturated sample. Tracking and the estimate are for the actual delay equal to the design's.\n");
    println!("| state rate | design | designed for | yaw R × | actual delays that fly | x-y RMS (mm) | z RMS (mm) | 1/J estimate error at the end, pitch / roll |\n|---:|---|---:|---:|---:|---:|---:|---:|");
    let mut refusals = Vec::new();
    for (rate, design, delay) in DELAY_ROWS {
        let name = design.name().trim_matches('"');
        let d = delay_samples(delay, 1.0 / rate);
        let flight = |actual: usize| {
            let mut cfg = config(rate, design, actual);
            cfg.controller.command_delay = CommandDelay::Seconds(delay);
            run(&cfg).map(|r| (summarise(&r, 0.0), cfg))
        };
        let flies = |actual: usize| {
            flight(actual)
                .is_ok_and(|(s, _)| s.xy_rms < MARGIN_XY_MM * 1e-3 && s.saturated_samples == 0)
        };
        let ms = |n: usize| 1e3 * n as f64 / rate;
        let flying: Vec<usize> = (0..=d + SCAN_PAST_DESIGN).filter(|&a| flies(a)).collect();
        let span = describe_span(&flying, d + SCAN_PAST_DESIGN, &ms);
        match flight(d) {
            Ok((s, cfg)) => {
                let v = &cfg.plant.vehicle;
                let error = |hat: f64, j: f64| 100.0 * (hat * j - 1.0);
                // The softening the design needed to stand a wrong delay (the yaw loop's).
                let softened = Controller::new(&cfg.controller)
                    .map_or(f64::NAN, |c| c.design().yaw_delayed.r_scale);
                println!(
                    "| {rate:.0} Hz | {name} | {d} ({:.1} ms) | {softened:.0} | {span} | {:.2} | {:.3} | {:+.2} % / {:+.2} % |",
                    ms(d),
                    1e3 * s.xy_rms,
                    1e3 * s.z_rms,
                    error(s.final_alpha_hat_pitch, v.jy),
                    error(s.final_alpha_hat_roll, v.jx),
                )
            }
            Err(e) => {
                println!(
                    "| {rate:.0} Hz | {name} | {d} ({:.1} ms) | | refused | | | |",
                    ms(d)
                );
                refusals.push(format!("- {rate:.0} Hz, {name}, {d} samples: {e}"));
            }
        }
    }
    if !refusals.is_empty() {
        println!("\nRefused:\n{}", refusals.join("\n"));
    }
}

/// "a–b samples (x–y ms)" for a contiguous run from 0, else the list.
fn describe_span(flying: &[usize], scanned: usize, ms: &dyn Fn(usize) -> f64) -> String {
    let contiguous = flying.iter().enumerate().all(|(i, a)| i == *a);
    match (flying.first(), flying.last()) {
        (None, _) | (_, None) => "none".into(),
        (Some(0), Some(&last)) if contiguous => {
            let more = if last == scanned { " or more" } else { "" };
            format!("0–{last}{more} ({:.0}–{:.0} ms)", ms(0), ms(last))
        }
        _ => format!(
            "{} samples",
            flying
                .iter()
                .map(|a| a.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
