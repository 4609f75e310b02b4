//! `cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]... [--out FILE.csv]`
//! runs the SSP's closed loop; `cosim-native --describe [--ssp FILE]` prints the structure read
//! from its SSD as JSON (the cross-language check of the two SSD readers uses it);
//! `cosim-native --fmu FILE.fmu --inputs IN.csv --stop-time T [--step H] --out FILE.csv` runs one
//! FMU on recorded inputs, as the FMI cross-check does (its reference results come from this).

use cosim_native::{open_ssp, run, run_standalone, Case, InputTable, Run};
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
    let mut fmu: Option<PathBuf> = None;
    let mut inputs: Option<PathBuf> = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--ssp" => ssp = args.next().ok_or("--ssp needs a file")?.into(),
            "--step" => case.step = number(&a, args.next())?,
            "--stop-time" => case.stop_time = Some(number(&a, args.next())?),
            "--set" => {
                let s = args.next().ok_or("--set needs component.variable=value")?;
                case.overrides.push(s.parse()?);
            }
            "--out" => out = Some(args.next().ok_or("--out needs a file")?.into()),
            "--describe" => describe = true,
            "--fmu" => fmu = Some(args.next().ok_or("--fmu needs a file")?.into()),
            "--inputs" => inputs = Some(args.next().ok_or("--inputs needs a file")?.into()),
            other => return Err(format!("unknown option '{other}'")),
        }
    }
    if let Some(fmu) = fmu {
        let inputs = inputs.ok_or("--fmu needs --inputs IN.csv")?;
        let r = run_standalone(&fmu, &InputTable::read(&inputs)?, &case)?;
        return write_run(&r, out);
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
    write_run(&r, out)
}

/// The run as CSV (each value's shortest round-trip form), when a file was asked for.
fn write_run(r: &Run, out: Option<PathBuf>) -> Result<(), String> {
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
