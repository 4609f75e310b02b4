//! `cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]... [--out FILE.csv]`
//! runs the SSP's closed loop; `--record a,b,...` records only those outputs (Real or Boolean,
//! by name or `component.name`) and `--format binary` writes the header line then the rows as
//! little-endian f64 (`--out -`: to standard output, for a sweep reading every step over a pipe); `cosim-native --describe [--ssp FILE]` prints the structure read
//! from its SSD as JSON (the cross-language check of the two SSD readers uses it);
//! `cosim-native --fmu FILE.fmu --inputs IN.csv --stop-time T [--step H] --out FILE.csv` runs one
//! FMU on recorded inputs, as the FMI cross-check does (its reference results come from this).
//! FMI 2.0 and FMI 3.0 FMUs are both accepted (see the library's `component` module).

#![deny(rustdoc::broken_intra_doc_links)]

use cosim_native::{open_ssp, run, run_standalone, Case, InputTable, Run};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]...
                    [--record a,b,...] [--format csv|binary] [--out FILE.csv|-]
       cosim-native --describe [--ssp FILE]
       cosim-native --fmu FILE.fmu --inputs IN.csv --stop-time T [--step H] --out FILE.csv

Runs the closed loop the SSP describes (default dist/PaperExperiment.ssp) on its packaged FMUs.
FMI 2.0 and FMI 3.0 (co-simulation) FMUs are both accepted, each as its modelDescription.xml's
fmiVersion says; one system may mix them.
--record keeps only those outputs (by name or component.name); --format binary writes the CSV
header line, then the rows as little-endian f64; --out - writes to standard output.
--describe prints the structure read from the SSD as JSON. --fmu runs one FMU on recorded inputs.
";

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
        record: Vec::new(),
    };
    let mut binary = false;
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
            "--record" => {
                let names = args.next().ok_or("--record needs output names")?;
                case.record
                    .extend(names.split(',').map(|n| n.trim().to_string()));
            }
            "--format" => {
                binary = match args.next().as_deref() {
                    Some("csv") => false,
                    Some("binary") => true,
                    other => {
                        return Err(format!(
                            "--format: '{}' is not csv or binary",
                            other.unwrap_or("")
                        ))
                    }
                }
            }
            "--out" => out = Some(args.next().ok_or("--out needs a file")?.into()),
            "--describe" => describe = true,
            "--fmu" => fmu = Some(args.next().ok_or("--fmu needs a file")?.into()),
            "--inputs" => inputs = Some(args.next().ok_or("--inputs needs a file")?.into()),
            "--help" | "-h" => {
                print!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown option '{other}'")),
        }
    }
    if let Some(fmu) = fmu {
        let inputs = inputs.ok_or("--fmu needs --inputs IN.csv")?;
        let r = run_standalone(&fmu, &InputTable::read(&inputs)?, &case)?;
        return write_run(&r, out, binary);
    }
    let system = open_ssp(&ssp)?;
    if describe {
        let json = serde_json::to_string_pretty(&system.description)
            .map_err(|e| format!("cannot write the description as JSON: {e}"))?;
        println!("{json}");
        return Ok(());
    }
    let r = run(&system, &case)?;
    let to_stdout = out.as_deref() == Some(std::path::Path::new("-"));
    if let Some(e) = &r.stopped {
        // A binary reader (a sweep) gets the rows before the refused step, then the error.
        if binary {
            write_run(&r, out, binary)?;
        }
        return Err(e.clone());
    }
    let summary = format!(
        "cosim-native: {} steps of {} s in {:.3} s ({:.0}x real time)",
        r.len(),
        case.step,
        r.wall_time,
        r.len() as f64 * case.step / r.wall_time
    );
    if to_stdout {
        eprintln!("{summary}");
    } else {
        println!("{summary}");
    }
    write_run(&r, out, binary)
}

/// The run, when an output was asked for (`-`: standard output): as CSV (each value's shortest
/// round-trip form), or binary (the CSV header line, then the rows as little-endian f64).
fn write_run(r: &Run, out: Option<PathBuf>, binary: bool) -> Result<(), String> {
    let Some(path) = out else { return Ok(()) };
    let io = |e: std::io::Error| format!("{}: {e}", path.display());
    let sink: Box<dyn Write> = if path.as_os_str() == "-" {
        Box::new(std::io::stdout().lock())
    } else {
        Box::new(std::fs::File::create(&path).map_err(io)?)
    };
    let mut w = BufWriter::new(sink);
    writeln!(w, "{}", r.columns.join(",")).map_err(io)?;
    if binary {
        for v in &r.data {
            w.write_all(&v.to_le_bytes()).map_err(io)?;
        }
    } else {
        for row in r.rows() {
            let line: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            writeln!(w, "{}", line.join(",")).map_err(io)?;
        }
    }
    w.flush().map_err(io)
}

fn main() -> ExitCode {
    if let Err(e) = cosim_native::stop_on_signals() {
        eprintln!("cosim-native: error: {e}");
        return ExitCode::from(2);
    }
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(_) if cosim_native::interrupted() => {
            eprintln!("cosim-native: {}", cosim_native::INTERRUPTED_MESSAGE);
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("cosim-native: error: {e}");
            ExitCode::from(2)
        }
    }
}
