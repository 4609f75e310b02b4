//! The flight binary links no simulator: mac-adapter's normal dependency tree holds
//! neither the simulated vehicle's crate nor, through its FMU plant, the FMI importer, zip,
//! tempfile or the packager. The FMI importer is linked by mac-adapter-fmu only, the binary
//! that flies a controller FMU. The simulator reaches the adapter's tests only as a dev-dependency.
//! And mac-adapter-core does no I/O: its normal tree holds no MAVLink, serial port, signal,
//! queue or libc crate.

use std::process::Command;

/// Package names in `cargo tree -p PACKAGE -e normal`.
fn normal_dependencies(package: &str) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "-p", package, "-e", "normal", "--prefix", "none"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cannot run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn the_flight_binary_links_no_simulator_and_no_fmi_importer() {
    let deps = normal_dependencies("mac-adapter");
    // The tree is the real one: the adapter, the core, the adapter's core, the MAVLink
    // backend and the MAVLink crate are in it.
    for present in [
        "mac-adapter",
        "mixing-adaptive",
        "mac-adapter-core",
        "vehicle-mavlink",
        "mavlink",
    ] {
        assert!(
            deps.iter().any(|d| d == present),
            "{present} missing: {deps:?}"
        );
    }
    for absent in [
        "mac-adapter-sim",
        "mac-test-support",
        "cosim-native",
        "fmu-plant",
        "fmi2",
        "fmi",
        "fmi2-description",
        "packager",
        "zip",
        "tempfile",
    ] {
        assert!(
            !deps.iter().any(|d| d == absent),
            "{absent} is linked: {deps:?}"
        );
    }
}

/// The FMU path is the one binary that links the FMI importer: mac-adapter-fmu's tree has
/// the fmi crate and the adapter, and no simulator.
#[test]
fn the_fmu_binary_is_the_one_that_links_the_fmi_importer() {
    let deps = normal_dependencies("mac-adapter-fmu");
    for present in ["mac-adapter-fmu", "mac-adapter", "mac-adapter-core", "fmi"] {
        assert!(
            deps.iter().any(|d| d == present),
            "{present} missing: {deps:?}"
        );
    }
    for absent in ["mac-adapter-sim", "mac-test-support", "fmu-plant"] {
        assert!(
            !deps.iter().any(|d| d == absent),
            "{absent} is linked: {deps:?}"
        );
    }
}

/// I/O crates the adapter uses: the core's tree holds none of them.
const IO_CRATES: [&str; 9] = [
    "mac-adapter",
    "vehicle-mavlink",
    "mavlink",
    "mavlink-core",
    "serialport",
    "signal-hook",
    "rtrb",
    "rustdds",
    "mac-adapter-sim",
];

#[test]
fn the_adapter_core_links_no_io_crate() {
    let deps = normal_dependencies("mac-adapter-core");
    for present in ["mac-adapter-core", "mixing-adaptive"] {
        assert!(
            deps.iter().any(|d| d == present),
            "{present} missing: {deps:?}"
        );
    }
    for absent in IO_CRATES {
        assert!(
            !deps.iter().any(|d| d == absent),
            "{absent} is linked by mac-adapter-core: {deps:?}"
        );
    }
    // libc is in the control core's tree (rand's getrandom); the adapter core adds no libc,
    // nor any other crate of the list, of its own.
    let control = normal_dependencies("mixing-adaptive");
    let own: Vec<&String> = deps.iter().filter(|d| !control.contains(d)).collect();
    for absent in IO_CRATES.iter().chain(&["libc"]) {
        assert!(
            !own.iter().any(|d| d == absent),
            "{absent} is linked by mac-adapter-core itself: {own:?}"
        );
    }
}
