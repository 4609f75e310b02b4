//! `package-fmus`: packages the FMI 2.0 and FMI 3.0 FMU of every model description in
//! `--models` (default modelDescription/, and modelDescription/fmi3/) with its release build for
//! each platform, and the SSPs of every system declared in `--systems` (default
//! packaging/systems/), one per standard. `--help` lists the options. Run through
//! `packaging/build_fmus.sh`, which builds first.

#![deny(rustdoc::broken_intra_doc_links)]

use packager::ssp::{check_connections, connections, system_structure_for, write_ssp, Element};
use packager::systems::{system_files_in, SystemSpec};
use packager::{
    identifier_of, library_file_name, model_descriptions_in, package_fmu, read_model_description,
    FmuSpec, Platform, Standard,
};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: package-fmus [--target-dir DIR] [--win64-dir DIR] [--aarch64-dir DIR]
                    [--platforms linux64,win64,aarch64-linux] [--fmi-versions 2.0,3.0]
                    [--out DIR] [--models DIR] [--systems DIR]

Packages, for every model description in --models (default modelDescription/), the FMI 2.0 FMU
<id>.fmu and, from --models/fmi3/<id>.xml, the FMI 3.0 FMU <id>-fmi3.fmu, each with the same
release build of the model's cdylib for each platform: linux64 from --target-dir (default
target/release), win64 from --win64-dir (default target/x86_64-pc-windows-gnu/release),
aarch64-linux from --aarch64-dir (default target/aarch64-unknown-linux-gnu/release; FMI 3.0
only: FMI 2.0 has no platform name for it). Binaries go to binaries/linux64, win64 (FMI 2.0)
and binaries/x86_64-linux, x86_64-windows, aarch64-linux (FMI 3.0). Writes into --out (default
dist/) also the SSP of every system declared in --systems (default packaging/systems/) for each
standard: <system>.ssp and <system>-fmi3.ssp.
Run through packaging/build_fmus.sh, which builds first.
";

struct Options {
    target: PathBuf,
    win64: PathBuf,
    aarch64: PathBuf,
    platforms: Vec<Platform>,
    standards: Vec<Standard>,
    out: PathBuf,
    models: PathBuf,
    systems: PathBuf,
}

/// `a,b,c` -> the items of `all` with those names, in the order given.
fn list<T: Copy>(
    option: &str,
    text: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<Vec<T>, String> {
    text.split(',')
        .map(|item| {
            all.iter()
                .copied()
                .find(|&x| name(x) == item)
                .ok_or_else(|| {
                    let known: Vec<_> = all.iter().map(|&x| name(x)).collect();
                    format!("{option}: unknown value '{item}' ({})", known.join(", "))
                })
        })
        .collect()
}

/// The options, or `None` when `--help` asked for the usage.
fn options() -> Result<Option<Options>, String> {
    let mut o = Options {
        target: "target/release".into(),
        win64: "target/x86_64-pc-windows-gnu/release".into(),
        aarch64: "target/aarch64-unknown-linux-gnu/release".into(),
        platforms: Platform::ALL.to_vec(),
        standards: Standard::ALL.to_vec(),
        out: "dist".into(),
        models: "modelDescription".into(),
        systems: "packaging/systems".into(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--help" || a == "-h" {
            return Ok(None);
        }
        if a == "--platforms" {
            let text = args.next().ok_or("--platforms needs a value")?;
            o.platforms = list(&a, &text, &Platform::ALL, Platform::name)?;
            continue;
        }
        if a == "--fmi-versions" {
            let text = args.next().ok_or("--fmi-versions needs a value")?;
            o.standards = list(&a, &text, &Standard::ALL, Standard::version)?;
            continue;
        }
        let slot = match a.as_str() {
            "--target-dir" => &mut o.target,
            "--win64-dir" => &mut o.win64,
            "--aarch64-dir" => &mut o.aarch64,
            "--out" => &mut o.out,
            "--models" => &mut o.models,
            "--systems" => &mut o.systems,
            other => return Err(format!("unknown option '{other}'")),
        };
        *slot = args.next().ok_or(format!("{a} needs a value"))?.into();
    }
    Ok(Some(o))
}

/// A packaged model: standard, identifier, FMI 2.0 description, and the .fmu written.
struct Packaged {
    standard: Standard,
    id: String,
    md: fmi2_description::model::ModelDescription,
    fmu: PathBuf,
}

fn run() -> Result<(), String> {
    let Some(o) = options()? else {
        print!("{USAGE}");
        return Ok(());
    };
    // Every declaration is read (and its names checked) before anything is written.
    let mut specs = Vec::new();
    for file in system_files_in(&o.systems)? {
        let spec = SystemSpec::read(&file)?;
        specs.push((file, spec));
    }
    let xmls = model_descriptions_in(&o.models)?;
    // An FMI 3.0 description is packaged with its FMI 2.0 twin: one without a twin is refused.
    if o.standards.contains(&Standard::Fmi3) {
        let dir = Standard::Fmi3.descriptions_in(&o.models);
        for v3 in model_descriptions_in(&dir)? {
            if !xmls.iter().any(|v2| v2.file_name() == v3.file_name()) {
                return Err(format!(
                    "{}: no FMI 2.0 description of the same name in {}",
                    v3.display(),
                    o.models.display()
                ));
            }
        }
    }
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let mut packaged = Vec::new();
    for &standard in &o.standards {
        for xml in &xmls {
            let md = read_model_description(xml)?;
            let id = identifier_of(&md)
                .ok_or_else(|| format!("{}: no CoSimulation element", xml.display()))?
                .to_string();
            let libraries = o
                .platforms
                .iter()
                .filter(|p| p.folder(standard).is_some())
                .map(|&p| {
                    let dir = match p {
                        Platform::Linux64 => &o.target,
                        Platform::Win64 => &o.win64,
                        Platform::Aarch64Linux => &o.aarch64,
                    };
                    (p, dir.join(library_file_name(&id, p)))
                })
                .collect();
            let file_name = xml.file_name().expect("a listed file has a name");
            let spec = FmuSpec {
                standard,
                model_description: standard.descriptions_in(&o.models).join(file_name),
                variables: xml.clone(),
                libraries,
            };
            let fmu = package_fmu(&spec, &o.out)?;
            println!("packaged {}", fmu.display());
            packaged.push(Packaged {
                standard,
                id,
                md,
                fmu,
            });
        }
    }
    for &standard in &o.standards {
        for (file, spec) in &specs {
            let ours: Vec<&Packaged> = packaged.iter().filter(|p| p.standard == standard).collect();
            let mut elements = Vec::new();
            for c in &spec.components {
                let p = ours.iter().find(|p| p.id == c.model).ok_or_else(|| {
                    format!(
                        "{}: component '{}': no model '{}' in {}",
                        file.display(),
                        c.name,
                        c.model,
                        o.models.display()
                    )
                })?;
                elements.push((c, *p));
            }
            let elements: Vec<Element> = elements
                .iter()
                .map(|(c, p)| Element {
                    name: &c.name,
                    md: &p.md,
                    parameters: &c.parameters,
                })
                .collect();
            let models: Vec<_> = elements.iter().map(|e| (e.name, e.md)).collect();
            check_connections(&connections(&elements), &models)
                .map_err(|e| format!("{}: {e}", file.display()))?;
            let ssd = system_structure_for(
                standard,
                &spec.name,
                &elements,
                spec.stop_time,
                spec.step_size,
            );
            let mut fmus: Vec<&std::path::Path> = Vec::new();
            for c in &spec.components {
                let p = ours.iter().find(|p| p.id == c.model).expect("found above");
                if !fmus.contains(&p.fmu.as_path()) {
                    fmus.push(&p.fmu);
                }
            }
            let ssp = o.out.join(standard.ssp_file_name(&spec.name));
            write_ssp(&ssp, ssd, &fmus)?;
            println!("packaged {}", ssp.display());
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-fmus: {e}");
            ExitCode::FAILURE
        }
    }
}
