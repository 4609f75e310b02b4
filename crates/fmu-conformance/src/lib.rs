//! A small FMI 2.0 (and, in [`fmi3`], FMI 3.0) co-simulation importer for the conformance
//! suites in `tests/`: it unzips the
//! PACKAGED `.fmu` files from `dist/` (built by `packaging/build_fmus.sh`), dlopens the
//! `binaries/linux64/<id>.so` inside and resolves every `fmi2*` function with its C type, as
//! fmpy, libcosim or OMSimulator do. Statuses are read as plain `c_int` so that a misbehaving
//! FMU returning an out-of-range value is a test failure, not undefined behaviour.

#![deny(rustdoc::broken_intra_doc_links)]

use std::ffi::c_int;
use std::path::Path;
use std::sync::OnceLock;

mod api;
mod dist;
pub mod fmi3;
mod fmu;
mod instance;

pub use api::*;
pub use dist::*;
pub use fmu::*;
pub use instance::*;

pub use fmi2_test_logger::{Entry, Sink};

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub const ME: c_int = 0;
pub const CS: c_int = 1;

pub const CONTROLLER: &str = "MixingAdaptiveController";
pub const PLANT: &str = "QuadrotorPlant";

/// The model identifier of every model description in modelDescription/, sorted. The suites
/// run on all of them, so a new FMU is tested without an edit here.
pub fn ids() -> &'static [&'static str] {
    static IDS: OnceLock<Vec<&'static str>> = OnceLock::new();
    IDS.get_or_init(|| {
        let dir = project_root().join("modelDescription");
        let xmls = packager::model_descriptions_in(&dir).unwrap_or_else(|e| panic!("{e}"));
        let mut ids: Vec<&'static str> = xmls
            .iter()
            .map(|xml| {
                let id = packager::model_identifier(xml).unwrap_or_else(|e| panic!("{e}"));
                &*Box::leak(id.into_boxed_str())
            })
            .collect();
        ids.sort_unstable();
        assert!(ids.len() >= 2, "modelDescription/ has {ids:?}");
        ids
    })
}

pub fn status_name(s: c_int) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "(not an fmi2Status)",
    }
}

/// `file:///...` URI of a path, percent-encoding everything but unreserved characters and `/`.
pub fn file_uri(path: &Path, triple_slash: bool) -> String {
    use std::os::unix::ffi::OsStrExt;
    let mut s = String::from(if triple_slash { "file://" } else { "file:" });
    for &b in path.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

/// Relative comparison: |a − b| ≤ tol·max(|a|, |b|) (exact equality for zeros).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    a == b || (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// CRC-32 (IEEE) as the FMU-state format uses it, written here bitwise so the tests that reseal
/// tampered states do not share the FMU's implementation.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &byte in data {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}
