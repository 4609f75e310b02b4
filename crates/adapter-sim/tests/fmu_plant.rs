//! The simulated vehicle flying the PACKAGED plant FMU (dist/QuadrotorPlant.fmu, loaded through
//! the fmi crate) gives the same flight, sample for sample, as the in-process core plant: the
//! binary validated in co-simulation is the one the adapter is tested against. Without dist/,
//! the test builds and packages the FMU itself.

use mac_adapter_core::config::Clocking;
use mac_adapter_sim::config::PlantBackendKind;
use mac_test_support::adapter::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// dist/QuadrotorPlant.fmu if packaging/build_fmus.sh made it; otherwise the one
/// [`package_plant_fmu`] makes.
fn plant_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let dist = workspace_root().join("dist/QuadrotorPlant.fmu");
        if dist.exists() {
            dist
        } else {
            package_plant_fmu(&temp_dir("fmu-dist"))
        }
    })
    .clone()
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What a machine without dist/ does: build the FMU libraries (release, as build_fmus.sh does)
/// and package them into `out`. The packager packages every model description, so every FMU
/// library is built, not only the plant's.
fn package_plant_fmu(out: &Path) -> PathBuf {
    let root = workspace_root();
    // `cargo test` holds the lock of its own profile's build directory while tests run:
    // a debug test builds release in the same target directory (shared, mostly built);
    // a release test needs a target directory of its own.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let target = if cfg!(debug_assertions) {
        target
    } else {
        target.join("adapter-fmu-test")
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release"])
        .args(["-p", "fmu-controller", "-p", "fmu-plant", "-p", "fmu-wind"])
        .args(["-p", "packager"])
        .arg("--target-dir")
        .arg(&target)
        .current_dir(&root)
        .status()
        .expect("cannot run cargo to build the FMU libraries");
    assert!(
        status.success(),
        "building the FMU libraries failed: {status}"
    );
    let status = Command::new(target.join("release/package-fmus"))
        .arg("--target-dir")
        .arg(target.join("release"))
        // Only what this test flies: the win64 cross build needs mingw-w64.
        .args(["--platforms", "linux64"])
        .arg("--out")
        .arg(out)
        .current_dir(&root)
        .status()
        .expect("cannot run package-fmus");
    assert!(status.success(), "packaging the FMUs failed: {status}");
    out.join("QuadrotorPlant.fmu")
}

#[test]
fn without_dist_the_test_packages_the_plant_fmu_itself() {
    // The test command always builds dist/ first, so this path is exercised here on purpose.
    let out = temp_dir("fmu-fallback");
    let fmu = package_plant_fmu(&out);
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    for entry in ["modelDescription.xml", "binaries/linux64/QuadrotorPlant.so"] {
        assert!(
            archive.by_name(entry).is_ok(),
            "{} lacks {entry}",
            fmu.display()
        );
    }
    std::fs::remove_dir_all(&out).ok();
}

fn flight_log(backend: PlantBackendKind, name: &str) -> (Log, u64) {
    let dir = temp_dir(name);
    let log = dir.join("flight.csv");
    let mut cfg = adapter_config(Clocking::Lockstep, &log);
    cfg.loop_timing.flight_s = Some(12.0); // hover, then the whole first leg of the square
    let mut sim = sim_config(Clocking::Lockstep);
    sim.physics.plant_backend = backend;
    sim.physics.plant_fmu = Some(plant_fmu());
    let (report, status) = fly(&sim, &mut cfg);
    assert_eq!(report.failsafes, 0);
    assert_eq!(status.last_command, [0.0; 4]);
    (Log::read(&log), report.flight_periods)
}

#[test]
fn fmu_backed_vehicle_flies_exactly_like_the_core_plant() {
    let (fmu, periods) = flight_log(PlantBackendKind::Fmu, "fmu-plant");
    let (core, core_periods) = flight_log(PlantBackendKind::Core, "core-plant");
    assert_eq!(periods, 24_000);
    assert_eq!(periods, core_periods);
    assert_eq!(fmu.rows.len(), core.rows.len());
    for name in [
        "m_x",
        "m_y",
        "m_z",
        "m_theta",
        "m_phi",
        "m_theta_dot",
        "alpha_hat_pitch",
        "pwm_sent_1",
        "pwm_sent_4",
    ] {
        let (a, b) = (fmu.values(name), core.values(name));
        assert_eq!(a, b, "{name} differs between the FMU and the core plant");
    }
    // And the vehicle really flew the first leg.
    let x = fmu.values("m_x");
    assert!(
        (x[x.len() - 1] - 0.5).abs() < 0.02,
        "x at the end {}",
        x[x.len() - 1]
    );
}

#[test]
fn fmu_backend_without_a_path_is_a_named_error() {
    let mut sim = sim_config(Clocking::Lockstep);
    sim.physics.plant_backend = PlantBackendKind::Fmu;
    sim.physics.plant_fmu = None;
    let e = mac_adapter_sim::sim_server::SimServer::new(&sim)
        .err()
        .expect("must be refused");
    assert_eq!(e.field, "physics.plant_fmu", "{e}");
    sim.physics.plant_fmu = Some(PathBuf::from("/nonexistent/QuadrotorPlant.fmu"));
    let e = mac_adapter_sim::sim_server::SimServer::new(&sim)
        .err()
        .expect("must be refused");
    assert_eq!(e.field, "physics.plant_fmu", "{e}");
}
