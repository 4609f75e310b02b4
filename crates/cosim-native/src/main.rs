//! `cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]... [--out FILE.csv]`
//! runs the SSP's closed loop; `cosim-native --describe [--ssp FILE]` prints the structure read
//! from its SSD as JSON (the cross-language check of the two SSD readers uses it).

use cosim_native::{open_ssp, run, Case};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

fn number(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse()
        .map_err(|_| format!("{flag}: '{v}' is not a number"))
}

fn main_inner() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut ssp = PathBuf::from("dist/PaperExperiment.ssp");
    let mut case = Case {
        step: 0.001,
        stop_time: None,
        overrides: Vec::new(),
    };
    let mut out: Option<PathBuf> = None;
    let mut describe = false;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--ssp" => ssp = args.next().ok_or("--ssp needs a file")?.into(),
            "--step" => case.step = number(&a, args.next())?,
            "--stop-time" => case.stop_time = Some(number(&a, args.next())?),
            "--set" => {
                let s = args.next().ok_or("--set needs component.name=value")?;
                let (k, v) = s
                    .split_once('=')
                    .ok_or_else(|| format!("--set '{s}' is not component.name=value"))?;
                case.overrides.push((k.to_string(), v.to_string()));
            }
            "--out" => out = Some(args.next().ok_or("--out needs a file")?.into()),
            "--describe" => describe = true,
            other => return Err(format!("unknown option '{other}'")),
        }
    }
    let system = open_ssp(&ssp)?;
    if describe {
        let json = serde_json::to_string_pretty(&system.description)
            .map_err(|e| format!("cannot write the description as JSON: {e}"))?;
        println!("{json}");
        return Ok(());
    }
    let r = run(&system, &case)?;
    let sim = r.len() as f64 * case.step;
    println!(
        "cosim-native: {} steps of {} s in {:.3} s ({:.0}x real time)",
        r.len(),
        case.step,
        r.wall_time,
        sim / r.wall_time
    );
    if let Some(path) = out {
        let f = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut w = BufWriter::new(f);
        let io = |e: std::io::Error| format!("{}: {e}", path.display());
        writeln!(w, "{}", r.columns.join(",")).map_err(io)?;
        for row in r.rows() {
            let line: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            writeln!(w, "{}", line.join(",")).map_err(io)?;
        }
        w.flush().map_err(io)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cosim-native: error: {e}");
            ExitCode::from(2)
        }
    }
}
