//! `cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]... [--out FILE.csv]`
//! runs the SSP's closed loop; `--record a,b,...` records only those outputs (Real or Boolean,
//! by name or `component.name`) and `--format binary` writes the header line then the rows as
//! little-endian f64 (`--out -`: to standard output, for a sweep reading every step over a pipe); `cosim-native --describe [--ssp FILE]` prints the structure read
//! from its SSD as JSON (the cross-language check of the two SSD readers uses it);
//! `cosim-native --fmu FILE.fmu --inputs IN.csv --stop-time T [--step H] --out FILE.csv` runs one
//! FMU on recorded inputs, as the FMI cross-check does (its reference results come from this).
//! FMI 2.0 and FMI 3.0 FMUs are both accepted (see the library's `component` module).
//! `cosim-native --batch [--ssp FILE] [--record ...]` flies many runs in one process (a sweep's
//! batch): run descriptions as JSON lines on standard input, one JSON line of metrics per run
//! on standard output as it finishes (see `batch` below and the library's `metrics` module).

#![deny(rustdoc::broken_intra_doc_links)]

use cosim_native::metrics::{FlightMetrics, Truth, SIGNALS};
use cosim_native::{open_ssp, run, run_standalone, Case, Error, InputTable, Loaded, Run};
use serde::Deserialize;
use serde_json::{json, Map, Value};
use std::io::BufRead;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: cosim-native [--ssp FILE] [--step H] [--stop-time T] [--set comp.name=value]...
                    [--record a,b,...] [--format csv|binary] [--out FILE.csv|-]
       cosim-native --batch [--ssp FILE] [--record x,y,...]
       cosim-native --describe [--ssp FILE]
       cosim-native --fmu FILE.fmu --inputs IN.csv --stop-time T [--step H] --out FILE.csv

Runs the closed loop the SSP describes (default dist/PaperExperiment.ssp) on its packaged FMUs.
FMI 2.0 and FMI 3.0 (co-simulation) FMUs are both accepted, each as its modelDescription.xml's
fmiVersion says; one system may mix them.
--record keeps only those outputs (by name or component.name); --format binary writes the CSV
header line, then the rows as little-endian f64; --out - writes to standard output.
--describe prints the structure read from the SSD as JSON. --fmu runs one FMU on recorded inputs.
--batch flies many runs in this one process (the SSP and FMUs loaded once, each run from a
reset of the instances) and computes each flight's metrics as it flies (no rows kept). It reads
one run a line on standard input, as JSON:
  {\"id\": \"r1\", \"set\": [\"plant.Jx=0.03\", ...], \"step\": \"0.001\", \"stop_time\": \"93\" or null,
   \"true_alpha_pitch\": \"33.3\", \"true_alpha_roll\": \"33.3\", \"estimating\": true}
(numbers as JSON numbers or as text; \"set\" in the --set grammar) and writes one line a run, flushed:
  {\"id\": \"r1\", \"flown\": true, \"error\": null, \"wall_time\": 0.19, \"peak_rss_kb\": 9000,
   \"metrics\": {\"xy_rms\": ...}}
\"flown\": false when the run was refused before its first step (\"error\" says why); a refused
step is a divergence at its time. Non-finite metrics are the texts \"nan\", \"inf\". --record names
the outputs the metrics read, in this order (default:
x,y,z,x_ref_active,y_ref_active,z_ref_active,theta,phi,alpha_hat_pitch,alpha_hat_roll,saturated).
";

fn number(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse()
        .map_err(|_| format!("{flag}: '{v}' is not a number"))
}

fn main_inner() -> Result<(), Error> {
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
    let mut batch_mode = false;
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
                        )
                        .into())
                    }
                }
            }
            "--out" => out = Some(args.next().ok_or("--out needs a file")?.into()),
            "--describe" => describe = true,
            "--batch" => batch_mode = true,
            "--fmu" => fmu = Some(args.next().ok_or("--fmu needs a file")?.into()),
            "--inputs" => inputs = Some(args.next().ok_or("--inputs needs a file")?.into()),
            "--help" | "-h" => {
                print!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown option '{other}'").into()),
        }
    }
    if let Some(fmu) = fmu {
        let inputs = inputs.ok_or("--fmu needs --inputs IN.csv")?;
        let r = run_standalone(&fmu, &InputTable::read(&inputs)?, &case)?;
        return Ok(write_run(&r, out, binary)?);
    }
    let system = open_ssp(&ssp)?;
    if describe {
        let json = serde_json::to_string_pretty(&system.description)
            .map_err(|e| format!("cannot write the description as JSON: {e}"))?;
        println!("{json}");
        return Ok(());
    }
    if batch_mode {
        return batch(&system, &case.record);
    }
    let r = run(&system, &case)?;
    let to_stdout = out.as_deref() == Some(std::path::Path::new("-"));
    if let Some(e) = &r.stopped {
        // A binary reader (a sweep) gets the rows before the refused step, then the error.
        if binary {
            write_run(&r, out, binary)?;
        }
        return Err(e.clone().into());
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
    Ok(write_run(&r, out, binary)?)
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

/// A number of a batch line: a JSON number, or text (parsed as Rust parses `--step`, exactly).
#[derive(Deserialize)]
#[serde(untagged)]
enum NumberText {
    Number(f64),
    Text(String),
}

impl NumberText {
    fn value(&self, key: &str) -> Result<f64, String> {
        let x = match self {
            NumberText::Number(x) => *x,
            NumberText::Text(s) => s
                .parse()
                .map_err(|_| format!("batch line, key \"{key}\": '{s}' is not a number"))?,
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!(
                "batch line, key \"{key}\": {x} is not a finite number"
            ))
        }
    }
}

/// One line of `--batch` input (the keys of the help text, no other). A misspelt key or a value
/// of the wrong type is refused, naming the key: it would otherwise fly with a default.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchLine {
    #[allow(dead_code)] // answered from the raw line, so that a refused line keeps its id
    id: Value,
    #[serde(default)]
    set: Vec<String>,
    step: Option<NumberText>,
    stop_time: Option<NumberText>,
    true_alpha_pitch: Option<NumberText>,
    true_alpha_roll: Option<NumberText>,
    #[serde(default)]
    estimating: bool,
}

/// `key: the value`, or `default` when the line leaves the key out (or gives null).
fn line_number(v: &Option<NumberText>, key: &str) -> Result<Option<f64>, String> {
    v.as_ref().map(|n| n.value(key)).transpose()
}

/// A metric as JSON: a number, or "nan", "inf", "-inf" (JSON has no such numbers).
fn metric_value(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else if x.is_nan() {
        json!("nan")
    } else if x > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

/// One batch line: the case, the truth its metrics compare against, or why it is refused.
fn batch_case(line: &Value, record: &[String]) -> Result<(Case, Truth), String> {
    if !line.is_object() {
        return Err(format!("batch line: {line} is not a JSON object"));
    }
    let line: BatchLine = serde_path_to_error::deserialize(line).map_err(|e| {
        let path = e.path().to_string();
        if path == "." {
            format!("batch line: {}", e.inner())
        } else {
            format!("batch line, key \"{path}\": {}", e.inner())
        }
    })?;
    let mut overrides = Vec::new();
    for text in &line.set {
        overrides.push(text.parse()?);
    }
    let case = Case {
        step: line_number(&line.step, "step")?.unwrap_or(0.001),
        stop_time: line_number(&line.stop_time, "stop_time")?,
        overrides,
        record: record.to_vec(),
    };
    let truth = Truth {
        alpha_pitch: line_number(&line.true_alpha_pitch, "true_alpha_pitch")?.unwrap_or(f64::NAN),
        alpha_roll: line_number(&line.true_alpha_roll, "true_alpha_roll")?.unwrap_or(f64::NAN),
        estimating: line.estimating,
    };
    Ok((case, truth))
}

/// This process's peak resident memory (kB, VmHWM of /proc/self/status), where Linux tells it.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// `--batch`: every run of standard input through one [`Loaded`] system, one line out each.
fn batch(system: &cosim_native::System, record: &[String]) -> Result<(), Error> {
    let record: Vec<String> = if record.is_empty() {
        SIGNALS.iter().map(|s| s.to_string()).collect()
    } else {
        record.to_vec()
    };
    if record.len() != SIGNALS.len() {
        return Err(format!(
            "--batch --record names the {} outputs the metrics read ({}), not {}",
            SIGNALS.len(),
            SIGNALS.join(","),
            record.len()
        )
        .into());
    }
    let mut loaded = Loaded::new(system, &record)?;
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    for (n, line) in stdin.lock().lines().enumerate() {
        let line = line.map_err(|e| format!("standard input: {e}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let parsed: Value = serde_json::from_str(&line)
            .map_err(|e| format!("standard input, line {}: not JSON: {e}", n + 1))?;
        let id = parsed["id"].clone();
        let mut answer = Map::new();
        answer.insert("id".into(), id);
        let mut metrics = FlightMetrics::new(
            0.001,
            Truth {
                alpha_pitch: f64::NAN,
                alpha_roll: f64::NAN,
                estimating: false,
            },
        );
        let mut stopped_at = None;
        let (flown, error, wall_time) = match batch_case(&parsed, &record) {
            Err(e) => (false, Some(e), 0.0),
            Ok((case, truth)) => {
                metrics = FlightMetrics::new(case.step, truth);
                match loaded.fly(&case, &mut |row| metrics.push(row)) {
                    Err(Error::Interrupted) => return Err(Error::Interrupted),
                    Err(e) => (false, Some(e.to_string()), 0.0),
                    Ok(f) => {
                        stopped_at = f.stopped.as_ref().map(|_| f.rows as f64 * case.step);
                        (true, f.stopped.map(|(_, e)| e), f.wall_time)
                    }
                }
            }
        };
        answer.insert("flown".into(), json!(flown));
        answer.insert("error".into(), json!(error));
        answer.insert("wall_time".into(), json!(wall_time));
        answer.insert("peak_rss_kb".into(), json!(peak_rss_kb()));
        let values: Map<String, Value> = metrics
            .finish(stopped_at)
            .into_iter()
            .map(|(k, v)| (k, metric_value(v)))
            .collect();
        answer.insert("metrics".into(), Value::Object(values));
        let io = |e: std::io::Error| format!("standard output: {e}");
        writeln!(out, "{}", Value::Object(answer)).map_err(io)?;
        out.flush().map_err(io)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    if let Err(e) = cosim_native::stop_on_signals() {
        eprintln!("cosim-native: error: {e}");
        return ExitCode::from(2);
    }
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(Error::Interrupted) => {
            eprintln!("cosim-native: {}", cosim_native::INTERRUPTED_MESSAGE);
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("cosim-native: error: {e}");
            ExitCode::from(2)
        }
    }
}
