//! FMUs that misbehave in ways no FMI status reports (the foreign PD controller with
//! `foreign/misbehave.c`'s doStep), and a lockstep flight of one through the FMU host.
#![allow(dead_code)]

use mac_adapter::RunReport;
use mac_adapter_core::config::{AdapterConfig, FieldError};
use mac_adapter_fmu::HostOptions;
use mac_adapter_sim::config::SimServerConfig;
use mac_adapter_sim::sim_server::SimStatus;
use mac_test_support::adapter::fly_controller;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the doStep does from its misbehaving step on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Misbehaviour {
    Hang,
    Spin,
    Segv,
    Abort,
    Exit,
    Scribble,
    Nap,
}

impl Misbehaviour {
    fn define(self) -> &'static str {
        match self {
            Misbehaviour::Hang => "-DMISBEHAVE_HANG",
            Misbehaviour::Spin => "-DMISBEHAVE_SPIN",
            Misbehaviour::Segv => "-DMISBEHAVE_SEGV",
            Misbehaviour::Abort => "-DMISBEHAVE_ABORT",
            Misbehaviour::Exit => "-DMISBEHAVE_EXIT",
            Misbehaviour::Scribble => "-DMISBEHAVE_SCRIBBLE",
            Misbehaviour::Nap => "-DMISBEHAVE_NAP",
        }
    }
}

fn here() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/foreign")
}

/// Compiles misbehave.c for `m` (from step `after` on) and zips it with the PD controller's
/// model description into `dir`/PdHover-<m>-<after>.fmu.
pub fn misbehaving_fmu(dir: &Path, m: Misbehaviour, after: u32) -> PathBuf {
    let so = dir.join(format!("PdHover-{m:?}-{after}.so"));
    let out = Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-o"])
        .arg(&so)
        .arg(here().join("misbehave.c"))
        .arg(m.define())
        .arg(format!("-DMISBEHAVE_AFTER={after}"))
        .arg("-lm")
        .output()
        .expect("cannot run cc");
    assert!(
        out.status.success(),
        "cc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let xml = std::fs::read(here().join("model_description.xml")).unwrap();
    let fmu = dir.join(format!("PdHover-{m:?}-{after}.fmu"));
    let mut z = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("modelDescription.xml", opts).unwrap();
    z.write_all(&xml).unwrap();
    z.start_file("binaries/linux64/PdHover.so", opts).unwrap();
    z.write_all(&std::fs::read(&so).unwrap()).unwrap();
    z.finish().unwrap();
    fmu
}

/// The FMU host: this package's binary.
pub fn host_options() -> HostOptions {
    HostOptions {
        exe: PathBuf::from(env!("CARGO_BIN_EXE_mac-adapter-fmu")),
        abandon: None,
    }
}

/// Validates `cfg`, loads its FMU in the host (`Err`: refused before arming) and flies it
/// against a simulated vehicle on another thread: the report and the vehicle's last status.
pub fn fly_isolated(
    sim: &SimServerConfig,
    cfg: &mut AdapterConfig,
) -> Result<(RunReport, SimStatus), FieldError> {
    cfg.validate()?;
    let (ctrl, designed) = mac_adapter_fmu::load_isolated(cfg, &host_options())?;
    Ok(fly_controller(sim, cfg, ctrl, designed))
}
