//! Helper for binding crates' `build.rs`: validate, check the GUID, generate code.

use std::path::{Path, PathBuf};

use crate::{generate_rust, interface_guid, parse, validate};

/// Read `xml_path`, fail the build on any problem, write `$OUT_DIR/interface.rs`.
///
/// Panicking is the way a build script reports an error; the message lists every
/// problem so one build tells the whole story.
pub fn build_script(xml_path: &Path) {
    println!("cargo:rerun-if-changed={}", xml_path.display());
    let out_dir = std::env::var_os("OUT_DIR").expect("OUT_DIR not set: call from build.rs");
    let out = check_and_generate(xml_path).unwrap_or_else(|msg| panic!("{msg}"));
    let path = PathBuf::from(out_dir).join("interface.rs");
    std::fs::write(&path, out).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// Everything `build_script` does except touching the environment; `Err` is the
/// full error message.
pub fn check_and_generate(xml_path: &Path) -> Result<String, String> {
    let xml = std::fs::read_to_string(xml_path)
        .map_err(|e| format!("cannot read {}: {e}", xml_path.display()))?;
    let md = parse(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let problems = validate(&md);
    if !problems.is_empty() {
        return Err(format!(
            "{} has {} problem(s):\n  - {}",
            xml_path.display(),
            problems.len(),
            problems.join("\n  - ")
        ));
    }
    let guid = interface_guid(&md);
    if md.guid != guid {
        return Err(format!(
            "{}: guid=\"{}\" does not match the interface; set guid=\"{guid}\" \
             (or run: cargo run -p fmi2-description --bin fmi2-guid -- {} --write)",
            xml_path.display(),
            md.guid,
            xml_path.display()
        ));
    }
    Ok(generate_rust(&md))
}
