//! `closed-loop`: runs the paper's experiment in one process (core + plant, no FMI) and writes a
//! CSV, one row per communication step. This is the baseline the FMU co-simulation must match.
//!
//! Usage: closed-loop [--config FILE.toml] [--jx V] [--jy V] [--fixed N] [--step H]
//!                    [--builtin-reference] [--out FILE.csv]

#![deny(rustdoc::broken_intra_doc_links)]

use mixing_adaptive::closed_loop::{run_with, summarise, ClosedLoopConfig, Record};
use mixing_adaptive::config::ReferenceSource;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

const COLUMNS: &str = "time,x,y,z,vx,vy,vz,theta,phi,psi,theta_dot,phi_dot,psi_dot,\
x_ref,y_ref,z_ref,psi_ref,theta_ref,phi_ref,alpha_hat_pitch,alpha_hat_roll,u1,u2,u3,u4,\
u_theta,u_phi,u_z,u_psi";

/// A command-line override, applied after the configuration file is read.
type Edit = Box<dyn FnOnce(&mut ClosedLoopConfig)>;

struct Options {
    config: ClosedLoopConfig,
    out: String,
}

fn parse_number(flag: &str, value: Option<String>) -> Result<f64, String> {
    let v = value.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse::<f64>()
        .map_err(|_| format!("{flag}: '{v}' is not a number"))
}

/// The options, or `None` when the user asked for the usage text.
fn parse_args() -> Result<Option<Options>, String> {
    let mut args = std::env::args().skip(1);
    let mut config = ClosedLoopConfig::default();
    let mut out = "out/closed_loop.csv".to_string();
    let mut edits: Vec<Edit> = Vec::new();
    while let Some(flag) = args.next() {
        match flag.as_str() {
            "--config" => {
                let path = args.next().ok_or("--config needs a file")?;
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
                config = toml::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
            }
            "--jx" => {
                let v = parse_number(&flag, args.next())?;
                edits.push(Box::new(move |c| c.plant.vehicle.jx = v));
            }
            "--jy" => {
                let v = parse_number(&flag, args.next())?;
                edits.push(Box::new(move |c| c.plant.vehicle.jy = v));
            }
            "--step" => {
                let v = parse_number(&flag, args.next())?;
                edits.push(Box::new(move |c| c.communication_step = Some(v)));
            }
            "--fixed" => {
                let v = parse_number(&flag, args.next())?;
                if v.fract() != 0.0 || v < 1.0 {
                    return Err(format!(
                        "--fixed: '{v}' is not a candidate number (1, 2, …)"
                    ));
                }
                edits.push(Box::new(move |c| {
                    c.controller.adaptive = false;
                    c.controller.fixed_candidate = v as usize;
                }));
            }
            "--builtin-reference" => edits.push(Box::new(|c| {
                c.controller.reference = ReferenceSource::PaperSquare
            })),
            "--out" => out = args.next().ok_or("--out needs a file")?,
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown option '{other}' (see --help)")),
        }
    }
    // Command-line values override the file, whatever their order.
    for edit in edits {
        edit(&mut config);
    }
    Ok(Some(Options { config, out }))
}

const USAGE: &str = "\
Usage: closed-loop [--config FILE.toml] [--jx V] [--jy V] [--fixed N] [--step H]
                   [--builtin-reference] [--out FILE.csv]

Flies the paper's experiment in one process (control core and plant, no FMI) and writes one CSV
row per communication step.

  --config FILE.toml   a closed-loop configuration ([controller], [plant], communication_step,
                       duration, command_delay_steps); defaults otherwise
  --jx V, --jy V       the plant's true pitch and roll inertia (kg m^2)
  --fixed N            fly fixed candidate N instead of the adaptive controller
  --step H             communication step in s (default: the controller's sample period)
  --builtin-reference  the controller flies its own square (as the FMU's trajectory = 1)
  --out FILE.csv       where to write (default: out/closed_loop.csv)
  -h, --help           this text";

fn write_row(w: &mut impl Write, r: &Record) -> std::io::Result<()> {
    let m = r.measured.to_array();
    let o = &r.output;
    write!(w, "{}", r.time)?;
    for v in m {
        write!(w, ",{v}")?;
    }
    let f = &r.reference;
    let rest = [
        f.x,
        f.y,
        f.z,
        f.psi,
        o.theta_ref,
        o.phi_ref,
        o.alpha_hat_pitch,
        o.alpha_hat_roll,
        o.pwm[0],
        o.pwm[1],
        o.pwm[2],
        o.pwm[3],
        o.u_theta,
        o.u_phi,
        o.u_z,
        o.u_psi,
    ];
    for v in rest {
        write!(w, ",{v}")?;
    }
    writeln!(w)
}

fn main() -> ExitCode {
    let opts = match parse_args() {
        Ok(Some(o)) => o,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("closed-loop: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(dir) = std::path::Path::new(&opts.out).parent() {
        if !dir.as_os_str().is_empty() {
            if let Err(e) = std::fs::create_dir_all(dir) {
                eprintln!("closed-loop: cannot create {}: {e}", dir.display());
                return ExitCode::FAILURE;
            }
        }
    }
    let file = match std::fs::File::create(&opts.out) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("closed-loop: cannot write {}: {e}", opts.out);
            return ExitCode::FAILURE;
        }
    };
    let mut w = BufWriter::new(file);
    let mut records = Vec::new();
    let mut io_error = writeln!(w, "{COLUMNS}").err();
    let started = std::time::Instant::now();
    let result = run_with(&opts.config, |r| {
        if io_error.is_none() {
            io_error = write_row(&mut w, r).err();
        }
        records.push(*r);
    });
    if let Err(e) = result {
        eprintln!("closed-loop: invalid configuration: {e}");
        return ExitCode::from(2);
    }
    if let Some(e) = io_error.or_else(|| w.flush().err()) {
        eprintln!("closed-loop: writing {}: {e}", opts.out);
        return ExitCode::FAILURE;
    }
    let s = summarise(&records, 1.0);
    let p = &opts.config.plant.vehicle;
    println!(
        "closed-loop: {} rows -> {} in {:.3} s\n  true 1/Jx = {:.3}, 1/Jy = {:.3}; final estimates {:.3}, {:.3}\n  x-y RMS {:.4} m, max |z error| {:.4} m, saturated samples {}",
        records.len(),
        opts.out,
        started.elapsed().as_secs_f64(),
        1.0 / p.jx,
        1.0 / p.jy,
        s.final_alpha_hat_pitch,
        s.final_alpha_hat_roll,
        s.xy_rms,
        s.z_max_error,
        s.saturated_samples
    );
    ExitCode::SUCCESS
}
