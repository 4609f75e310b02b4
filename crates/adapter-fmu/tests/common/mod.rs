//! The tests' FMUs and flights: the foreign PD controller compiled from C into an .fmu (with
//! its fault variants), the packaged MixingAdaptiveController.fmu, and a lockstep flight of
//! an FMU against mac-sim-vehicle's engine over MAVLink/UDP.
#![allow(dead_code)]

use mac_adapter::RunReport;
use mac_adapter_core::config::{AdapterConfig, FieldError, FmuSection, ParameterValue};
use mac_adapter_sim::config::SimServerConfig;
use mac_test_support::adapter::fly_controller;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A variant of the foreign controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    Healthy,
    Nan,
    Error,
    Fatal,
    /// fmi2DoStep answers fmi2Pending, which no synchronous step may.
    Pending,
    /// Pending from its first step (before arming, too).
    PendingAlways,
    Slow,
    /// Slow (2 ms) from its first step.
    SlowAlways,
    /// The model description lacks u4.
    MissingU4,
    /// x is declared in cm.
    WrongUnit,
    /// u1 is declared a parameter's causality (an input).
    WrongCausality,
}

fn here() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/foreign")
}

/// Compiles tests/foreign/pd_hover.c for `v` with `cc -shared -fPIC` and zips it with its
/// model description into `dir`/PdHover-<v>.fmu.
pub fn foreign_fmu(dir: &Path, v: Variant) -> PathBuf {
    let so = dir.join(format!("PdHover-{v:?}.so"));
    let mut cc = Command::new("cc");
    cc.args(["-shared", "-fPIC", "-O2", "-o"]).arg(&so);
    cc.arg(here().join("pd_hover.c")).arg("-lm");
    match v {
        Variant::Nan => {
            cc.arg("-DFAULT_NAN");
        }
        Variant::Error => {
            cc.arg("-DFAULT_ERROR");
        }
        Variant::Fatal => {
            cc.arg("-DFAULT_FATAL");
        }
        Variant::Pending => {
            cc.arg("-DFAULT_PENDING");
        }
        Variant::PendingAlways => {
            cc.args(["-DFAULT_PENDING", "-DFAULT_AFTER=0"]);
        }
        Variant::Slow => {
            cc.arg("-DFAULT_SLOW");
        }
        Variant::SlowAlways => {
            cc.args(["-DFAULT_SLOW", "-DFAULT_AFTER=0", "-DSLOW_NS=2e6"]);
        }
        _ => {}
    }
    let out = cc.output().expect("cannot run cc");
    assert!(
        out.status.success(),
        "cc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut xml = std::fs::read_to_string(here().join("model_description.xml")).unwrap();
    match v {
        Variant::MissingU4 => {
            xml = xml
                .lines()
                .filter(|l| !l.contains("<!--U4-->") && !l.contains("index=\"24\""))
                .collect::<Vec<_>>()
                .join("\n")
                .replace("index=\"25\"", "index=\"24\"");
        }
        Variant::WrongUnit => {
            xml = xml.replacen(
                "<Real unit=\"m\" start=\"0\"/>",
                "<Real unit=\"cm\" start=\"0\"/>",
                1,
            );
        }
        Variant::WrongCausality => {
            xml = xml.replace(
                "name=\"u1\" valueReference=\"21\" causality=\"output\" variability=\"discrete\" initial=\"calculated\"",
                "name=\"u1\" valueReference=\"21\" causality=\"input\" variability=\"continuous\"",
            );
        }
        _ => {}
    }
    let fmu = dir.join(format!("PdHover-{v:?}.fmu"));
    let f = std::fs::File::create(&fmu).unwrap();
    let mut z = zip::ZipWriter::new(f);
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("modelDescription.xml", opts).unwrap();
    z.write_all(xml.as_bytes()).unwrap();
    z.start_file("binaries/linux64/PdHover.so", opts).unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    fmu
}

/// The packaged controller FMU: `bash packaging/build_fmus.sh --linux64` writes it.
pub fn packaged_fmu() -> PathBuf {
    let p =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../dist/MixingAdaptiveController.fmu");
    assert!(
        p.exists(),
        "{} is missing: run `bash packaging/build_fmus.sh --linux64` first",
        p.display()
    );
    p
}

/// The packaged controller FMU for FMI 3.0 (written with the 2.0 one).
pub fn packaged_fmu3() -> PathBuf {
    let p = packaged_fmu().with_file_name("MixingAdaptiveController-fmi3.fmu");
    assert!(p.exists(), "{} is missing", p.display());
    p
}

/// The lockstep tests' step budget, periods (10 ms at 2 kHz): the tests share two cores with
/// compilers, whose load shows in a step's CPU time on a virtual machine too. The slow variant's
/// 20 ms step is over it.
pub const TEST_BUDGET: f64 = 20.0;

/// The FMU section of a test configuration: `path`, [`TEST_BUDGET`], and `parameters`.
pub fn section(path: &Path, parameters: &[(&str, ParameterValue)]) -> FmuSection {
    FmuSection {
        path: path.to_path_buf(),
        parameters: parameters
            .iter()
            .map(|(n, v)| (n.to_string(), *v))
            .collect(),
        step_budget: TEST_BUDGET,
        delay_margin: None,
    }
}

/// Validates `cfg`, loads its FMU (`Err`: refused before arming) and flies it against a
/// simulated vehicle on another thread.
pub fn fly_fmu(sim: &SimServerConfig, cfg: &mut AdapterConfig) -> Result<RunReport, FieldError> {
    cfg.validate()?;
    let (ctrl, designed) = mac_adapter_fmu::load(cfg)?;
    Ok(fly_controller(sim, cfg, ctrl, designed).0)
}
