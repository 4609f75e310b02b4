//! `package-fmus [--target-dir DIR] [--out DIR]`: packages the two FMUs from a release build and
//! the SSP of the paper's experiment. Run through `packaging/build_fmus.sh`, which builds first.

use packager::ssp::{system_structure, write_ssp, Element};
use packager::{package_fmu, FmuSpec};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn parse(path: &Path) -> Result<fmi2_description::model::ModelDescription, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    fmi2_description::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut target = PathBuf::from("target/release");
    let mut out = PathBuf::from("dist");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--target-dir" => target = args.next().ok_or("--target-dir needs a value")?.into(),
            "--out" => out = args.next().ok_or("--out needs a value")?.into(),
            other => return Err(format!("unknown option '{other}'")),
        }
    }
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let controller_xml = PathBuf::from("modelDescription/MixingAdaptiveController.xml");
    let plant_xml = PathBuf::from("modelDescription/QuadrotorPlant.xml");
    let controller = package_fmu(
        &FmuSpec {
            model_description: controller_xml.clone(),
            library: target.join("libmixing_adaptive_controller.so"),
        },
        &out,
    )?;
    let plant = package_fmu(
        &FmuSpec {
            model_description: plant_xml.clone(),
            library: target.join("libquadrotor_plant.so"),
        },
        &out,
    )?;
    let (cmd, pmd) = (parse(&controller_xml)?, parse(&plant_xml)?);
    let elements = [
        Element {
            name: "controller",
            md: &cmd,
            parameters: &[("trajectory", "Integer", "1")],
        },
        Element {
            name: "plant",
            md: &pmd,
            parameters: &[],
        },
    ];
    let ssd = system_structure("PaperExperiment", &elements, 93.0, 0.001);
    let ssp = out.join("PaperExperiment.ssp");
    write_ssp(&ssp, ssd, &[&controller, &plant])?;
    for p in [&controller, &plant, &ssp] {
        println!("packaged {}", p.display());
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
