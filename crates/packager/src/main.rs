//! `package-fmus [--target-dir DIR] [--win64-dir DIR] [--platforms linux64,win64] [--out DIR]
//! [--models DIR] [--systems DIR]`: packages the FMU of every model description in `--models`
//! (default modelDescription/) with its release build for each platform (linux64 from
//! `--target-dir`, default target/release; win64 from `--win64-dir`, default
//! target/x86_64-pc-windows-gnu/release), and the SSP of every system declared in `--systems`
//! (default packaging/systems/). Run through `packaging/build_fmus.sh`, which builds first.

#![deny(rustdoc::broken_intra_doc_links)]

use packager::ssp::{check_connections, connections, system_structure, write_ssp, Element};
use packager::systems::{system_files_in, SystemSpec};
use packager::{
    identifier_of, library_file_name, model_descriptions_in, package_fmu, read_model_description,
    FmuSpec, Platform,
};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
Usage: package-fmus [--target-dir DIR] [--win64-dir DIR] [--platforms linux64,win64] [--out DIR]
                    [--models DIR] [--systems DIR]

Packages the FMU of every model description in --models (default modelDescription/) with its
release build for each platform (linux64 from --target-dir, default target/release; win64 from
--win64-dir, default target/x86_64-pc-windows-gnu/release) into --out (default dist/), and the
SSP of every system declared in --systems (default packaging/systems/).
Run through packaging/build_fmus.sh, which builds first.
";

struct Options {
    target: PathBuf,
    win64: PathBuf,
    platforms: Vec<Platform>,
    out: PathBuf,
    models: PathBuf,
    systems: PathBuf,
}

/// The options, or `None` when `--help` asked for the usage.
fn options() -> Result<Option<Options>, String> {
    let mut o = Options {
        target: "target/release".into(),
        win64: "target/x86_64-pc-windows-gnu/release".into(),
        platforms: Platform::ALL.to_vec(),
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
            let list = args.next().ok_or("--platforms needs a value")?;
            o.platforms = list
                .split(',')
                .map(|name| {
                    Platform::ALL
                        .into_iter()
                        .find(|p| p.folder() == name)
                        .ok_or(format!(
                            "--platforms: unknown platform '{name}' (linux64, win64)"
                        ))
                })
                .collect::<Result<_, _>>()?;
            continue;
        }
        let slot = match a.as_str() {
            "--target-dir" => &mut o.target,
            "--win64-dir" => &mut o.win64,
            "--out" => &mut o.out,
            "--models" => &mut o.models,
            "--systems" => &mut o.systems,
            other => return Err(format!("unknown option '{other}'")),
        };
        *slot = args.next().ok_or(format!("{a} needs a value"))?.into();
    }
    Ok(Some(o))
}

/// A packaged model: identifier, description, and the .fmu written.
struct Packaged {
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
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let mut packaged = Vec::new();
    for xml in model_descriptions_in(&o.models)? {
        let md = read_model_description(&xml)?;
        let id = identifier_of(&md)
            .ok_or_else(|| format!("{}: no CoSimulation element", xml.display()))?
            .to_string();
        let libraries = o
            .platforms
            .iter()
            .map(|&p| {
                let dir = match p {
                    Platform::Linux64 => &o.target,
                    Platform::Win64 => &o.win64,
                };
                (p, dir.join(library_file_name(&id, p)))
            })
            .collect();
        let spec = FmuSpec {
            model_description: xml,
            libraries,
        };
        let fmu = package_fmu(&spec, &o.out)?;
        println!("packaged {}", fmu.display());
        packaged.push(Packaged { id, md, fmu });
    }
    for (file, spec) in &specs {
        let mut elements = Vec::new();
        for c in &spec.components {
            let p = packaged.iter().find(|p| p.id == c.model).ok_or_else(|| {
                format!(
                    "{}: component '{}': no model '{}' in {}",
                    file.display(),
                    c.name,
                    c.model,
                    o.models.display()
                )
            })?;
            elements.push((c, p));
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
        let ssd = system_structure(&spec.name, &elements, spec.stop_time, spec.step_size);
        let mut fmus: Vec<&std::path::Path> = Vec::new();
        for c in &spec.components {
            let p = packaged
                .iter()
                .find(|p| p.id == c.model)
                .expect("found above");
            if !fmus.contains(&p.fmu.as_path()) {
                fmus.push(&p.fmu);
            }
        }
        let ssp = o.out.join(format!("{}.ssp", spec.name));
        write_ssp(&ssp, ssd, &fmus)?;
        println!("packaged {}", ssp.display());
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
