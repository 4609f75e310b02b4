//! Heap bytes per instance of each packaged FMU (target ≤ 64 KiB): glibc's count of allocated
//! bytes (mallinfo2) before and after 200 live instances, divided by 200. The FMUs allocate
//! through the process's malloc, so this sees them; it includes the importer's small per-instance
//! bookkeeping, so it is an upper bound.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::Common;
use std::path::PathBuf;

fn allocated() -> usize {
    // SAFETY: mallinfo2 only reads allocator statistics.
    unsafe { libc::mallinfo2().uordblks }
}

fn measure(file: &str) -> f64 {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../dist")
        .join(file);
    let import: Fmi2Import =
        fmi::import::from_path(&path).expect("run packaging/build_fmus.sh first");
    // One instance first, so one-off costs (library load, lazy statics) are not counted.
    let mut warm = import.instantiate_cs("warm", false, false).unwrap();
    warm.setup_experiment(None, 0.0, None).unwrap();
    let n = 200;
    let before = allocated();
    let mut live = Vec::with_capacity(n);
    for i in 0..n {
        let mut inst = import
            .instantiate_cs(&format!("i{i}"), false, false)
            .unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        live.push(inst);
    }
    let per_instance = (allocated() - before) as f64 / n as f64;
    drop(live);
    per_instance
}

fn main() {
    // `cargo bench` passes --bench; a filter argument is ignored here.
    for file in ["MixingAdaptiveController.fmu", "QuadrotorPlant.fmu"] {
        let bytes = measure(file);
        println!(
            "{file}: {:.1} KiB per initialised instance (target ≤ 64 KiB)",
            bytes / 1024.0
        );
    }
}
