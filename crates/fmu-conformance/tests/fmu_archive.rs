//! The packaged archives and what is inside them (the archive's static structure): zip
//! layout, deterministic packaging, the binary's exports and runtime dependencies, and the
//! model description shipped in the archive.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use fmi2_description::model::{Causality, Initial};
use fmu_conformance::fmi3::FMI3_FUNCTIONS;
use fmu_conformance::*;

fn unzipped(id: &str) -> tempfile::TempDir {
    let dir = tempfile::Builder::new()
        .prefix("fmu-archive-test-")
        .tempdir()
        .unwrap();
    unzip_fmu(id, dir.path());
    dir
}

fn so_in(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("binaries/linux64/{id}.so"))
}

fn run(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn archive_has_model_description_at_root_and_only_safe_forward_slash_names() {
    for &id in ids() {
        let entries = read_zip(&fmu_path(id));
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert!(
            names.contains(&"modelDescription.xml"),
            "{id}: no modelDescription.xml at the root: {names:?}"
        );
        for e in &entries {
            assert!(
                !e.raw_name.contains(&b'\\'),
                "{id}: backslash in entry {:?}",
                e.name
            );
            assert!(
                !e.name.starts_with('/') && !e.name.starts_with('.'),
                "{id}: entry {:?} starts with / or .",
                e.name
            );
            assert!(
                !e.name.split('/').any(|c| c == ".."),
                "{id}: entry {:?} climbs out",
                e.name
            );
        }
    }
}

#[test]
fn archive_entries_are_stored_or_deflated_plain_files() {
    for &id in ids() {
        for e in read_zip(&fmu_path(id)) {
            assert!(
                matches!(
                    e.compression,
                    zip::CompressionMethod::Stored | zip::CompressionMethod::Deflated
                ),
                "{id}: {} uses {:?}",
                e.name,
                e.compression
            );
            assert!(!e.is_symlink, "{id}: {} is a symlink", e.name);
            assert!(!e.encrypted, "{id}: {} is encrypted", e.name);
        }
    }
}

#[test]
fn archive_has_binary_named_after_model_identifier_without_lib_prefix() {
    for &id in ids() {
        let entries = read_zip(&fmu_path(id));
        let binaries: Vec<&str> = entries
            .iter()
            .map(|e| e.name.as_str())
            .filter(|n| n.starts_with("binaries/"))
            .filter(|n| !n.ends_with('/'))
            .collect();
        // linux64 and win64 (tests/python/test_windows.py flies the win64 DLLs under wine).
        assert_eq!(
            binaries,
            [
                format!("binaries/linux64/{id}.so"),
                format!("binaries/win64/{id}.dll")
            ],
            "{id}"
        );
        let md = &fmu(id).md;
        assert_eq!(md.co_simulation.as_ref().unwrap().model_identifier, id);
        let so = entries.iter().find(|e| e.name == binaries[0]).unwrap();
        assert_eq!(&so.data[..4], b"\x7fELF", "{id}: binary is not an ELF file");
        assert_eq!(so.data[4], 2, "{id}: binary is not 64-bit");
    }
}

#[test]
fn archive_has_documentation_index_and_license() {
    for &id in ids() {
        let entries = read_zip(&fmu_path(id));
        let index = entries
            .iter()
            .find(|e| e.name == "documentation/index.html")
            .unwrap_or_else(|| panic!("{id}: no documentation/index.html"));
        let text = String::from_utf8(index.data.clone()).unwrap();
        assert!(text.contains("<html") && text.contains(id), "{id}: {text}");
        assert!(
            entries
                .iter()
                .any(|e| e.name.starts_with("documentation/") && e.name.contains("LICENSE")),
            "{id}: no license in documentation/"
        );
    }
}

/// A copy of the linux64 cdylibs in `target/release` whose files carry `mtime`.
fn libraries_dated(release: &Path, mtime: SystemTime) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(release).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with("lib") && name.ends_with(".so") {
            let copy = dir.path().join(&name);
            std::fs::copy(&path, &copy).unwrap();
            std::fs::File::options()
                .write(true)
                .open(&copy)
                .unwrap()
                .set_modified(mtime)
                .unwrap();
        }
    }
    dir
}

/// Two-second windows since the epoch: the resolution of a zip entry's timestamp.
fn zip_time_window(t: SystemTime) -> u64 {
    t.duration_since(UNIX_EPOCH).unwrap().as_secs() / 2
}

/// Packaged twice from the same cdylibs, once with the files dated 2001 and once 2011, the
/// second run in a later zip timestamp window than the first ended in: the archives are equal
/// byte for byte, so neither the inputs' dates nor the clock reaches them.
#[test]
fn packaging_is_deterministic() {
    let root = project_root();
    let bin = root.join("target/release/package-fmus");
    assert!(
        bin.is_file(),
        "{} is missing: run packaging/build_fmus.sh first",
        bin.display()
    );
    let release = root.join("target/release");
    let year = Duration::from_secs(365 * 24 * 3600);
    let mut last_run_ended = None;
    let outs: Vec<tempfile::TempDir> = [31, 41]
        .into_iter()
        .map(|years_after_1970| {
            if let Some(ended) = last_run_ended {
                while zip_time_window(SystemTime::now()) <= zip_time_window(ended) {
                    std::thread::sleep(Duration::from_millis(50));
                }
            }
            let libraries = libraries_dated(&release, UNIX_EPOCH + years_after_1970 * year);
            let out = tempfile::tempdir().unwrap();
            run(Command::new(&bin)
                .current_dir(&root)
                .arg("--target-dir")
                .arg(libraries.path())
                .args(["--platforms", "linux64", "--out"])
                .arg(out.path()));
            last_run_ended = Some(SystemTime::now());
            out
        })
        .collect();
    for name in [
        "MixingAdaptiveController.fmu",
        "QuadrotorPlant.fmu",
        "MixingAdaptiveController-fmi3.fmu",
        "PaperExperiment.ssp",
    ] {
        let a = std::fs::read(outs[0].path().join(name)).unwrap();
        let b = std::fs::read(outs[1].path().join(name)).unwrap();
        assert!(!a.is_empty());
        assert!(
            a == b,
            "{name}: two packagings of the same build, at other times and from files of other \
             dates, differ"
        );
    }
}

/// Defined dynamic symbols of a shared library (`nm -D --defined-only`).
fn exported_symbols(so: &Path) -> BTreeSet<String> {
    run(Command::new("nm").args(["-D", "--defined-only"]).arg(so))
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
        .collect()
}

#[test]
fn binary_exports_exactly_the_fmi2_common_and_cs_and_the_fmi3_functions() {
    assert_eq!(FMI2_CS_FUNCTIONS.len(), 34);
    assert_eq!(FMI3_FUNCTIONS.len(), 75);
    let expected: BTreeSet<String> = FMI2_CS_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS)
        .map(|s| s.to_string())
        .collect();
    assert_eq!(expected.len(), 34 + 75);
    for &id in ids() {
        let dir = unzipped(id);
        let got = exported_symbols(&so_in(dir.path(), id));
        let missing: Vec<_> = expected.difference(&got).collect();
        let extra: Vec<_> = got.difference(&expected).collect();
        assert!(missing.is_empty(), "{id}: missing exports {missing:?}");
        assert!(extra.is_empty(), "{id}: unexpected exports {extra:?}");
    }
}

#[test]
fn binary_needs_only_libc_libm_ld_linux_and_libgcc_s() {
    // libgcc_s is accepted explicitly: Rust's panic unwinding (which the layer relies on to
    // contain panics at the C boundary instead of aborting the importer) uses its _Unwind_*
    // functions. It is part of every GCC-based Linux system, like libc.
    let allowed = [
        "libc.so.6",
        "libm.so.6",
        "ld-linux-x86-64.so.2",
        "libgcc_s.so.1",
    ];
    for &id in ids() {
        let dir = unzipped(id);
        let so = so_in(dir.path(), id);
        let needed: Vec<String> = run(Command::new("readelf").arg("-d").arg(&so))
            .lines()
            .filter(|l| l.contains("(NEEDED)"))
            .filter_map(|l| {
                let start = l.find('[')? + 1;
                let end = l.rfind(']')?;
                Some(l[start..end].to_string())
            })
            .collect();
        assert!(!needed.is_empty(), "{id}: readelf found no NEEDED entries");
        for n in &needed {
            assert!(
                allowed.contains(&n.as_str()),
                "{id}: unexpected runtime dependency {n} (all: {needed:?})"
            );
        }
        // ldd resolves them all (nothing "not found").
        let ldd = run(Command::new("ldd").arg(&so));
        assert!(!ldd.contains("not found"), "{id}: {ldd}");
    }
}

#[test]
fn model_description_in_archive_equals_source_xml() {
    for &id in ids() {
        let entries = read_zip(&fmu_path(id));
        let inside = &entries
            .iter()
            .find(|e| e.name == "modelDescription.xml")
            .unwrap()
            .data;
        let source = project_root().join(format!("modelDescription/{id}.xml"));
        let source = std::fs::read(&source).unwrap();
        assert!(
            *inside == source,
            "{id}: dist/{id}.fmu has a stale modelDescription.xml: rerun packaging/build_fmus.sh"
        );
    }
}

#[test]
fn model_description_validates_without_problems() {
    for fmu in all() {
        let problems = fmi2_description::validate(&fmu.md);
        assert!(problems.is_empty(), "{}: {problems:#?}", fmu.id);
        assert_eq!(fmu.md.fmi_version, "2.0");
    }
}

#[test]
fn model_description_guid_is_the_interface_guid() {
    for fmu in all() {
        assert_eq!(
            fmu.md.guid,
            fmi2_description::interface_guid(&fmu.md),
            "{}",
            fmu.id
        );
    }
}

#[test]
fn guid_changes_with_the_interface_and_not_with_documentation() {
    for fmu in all() {
        let guid = fmi2_description::interface_guid(&fmu.md);
        let mut doc = fmu.md.clone();
        doc.description = Some("another description".into());
        doc.model_variables.variables[0].description = Some("renamed doc".into());
        assert_eq!(fmi2_description::interface_guid(&doc), guid, "{}", fmu.id);
        let mut renamed = fmu.md.clone();
        renamed.model_variables.variables[0]
            .name
            .push_str("_renamed");
        assert_ne!(fmi2_description::interface_guid(&renamed), guid);
        let mut renumbered = fmu.md.clone();
        renumbered.model_variables.variables[0].value_reference += 10_000;
        assert_ne!(fmi2_description::interface_guid(&renumbered), guid);
    }
}

#[test]
fn model_structure_outputs_are_exactly_the_outputs_with_explicit_dependencies() {
    for fmu in all() {
        let vars = fmu.variables();
        let expected: Vec<usize> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect();
        let outputs = fmu.md.model_structure.outputs.as_ref().expect("Outputs");
        assert_eq!(outputs.indices(), expected, "{}", fmu.id);
        for u in &outputs.unknowns {
            // Sample-and-hold controller and plant without direct feedthrough: "".
            assert_eq!(
                u.dependencies.as_deref(),
                Some(""),
                "{}: output {} needs dependencies=\"\"",
                fmu.id,
                vars[u.index - 1].name
            );
        }
        let initial: Vec<usize> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                (v.causality == Causality::Output
                    && matches!(
                        v.effective_initial(),
                        Some(Initial::Approx | Initial::Calculated)
                    ))
                    || v.causality == Causality::CalculatedParameter
            })
            .map(|(i, _)| i + 1)
            .collect();
        let listed = fmu
            .md
            .model_structure
            .initial_unknowns
            .as_ref()
            .map(|l| l.indices())
            .unwrap_or_default();
        assert_eq!(listed, initial, "{}: InitialUnknowns", fmu.id);
    }
}

#[test]
fn inputs_have_start_values_and_no_initial() {
    for fmu in all() {
        for v in fmu.vars_with(Causality::Input) {
            assert!(
                v.start().is_some(),
                "{}: input {} has no start",
                fmu.id,
                v.name
            );
            assert!(
                v.initial.is_none(),
                "{}: input {} has initial",
                fmu.id,
                v.name
            );
        }
        for v in fmu.variables() {
            if v.effective_initial() == Some(Initial::Calculated) {
                assert!(
                    v.start().is_none(),
                    "{}: calculated {} has a start value",
                    fmu.id,
                    v.name
                );
            }
        }
    }
}

#[test]
fn capability_flags_are_declared_as_importers_need() {
    for fmu in all() {
        let cs = fmu.md.co_simulation.as_ref().unwrap();
        // Each "true" flag is exercised by tests/fmu_calls.rs (variable steps, FMU state,
        // serialisation) and fmu_resources.rs (several instances per process).
        assert!(cs.can_handle_variable_communication_step_size, "{}", fmu.id);
        assert!(cs.can_get_and_set_fmu_state, "{}", fmu.id);
        assert!(cs.can_serialize_fmu_state, "{}", fmu.id);
        assert!(cs.can_not_use_memory_management_functions, "{}", fmu.id);
        assert!(!cs.needs_execution_tool, "{}", fmu.id);
        assert!(!cs.can_be_instantiated_only_once_per_process, "{}", fmu.id);
        assert!(!cs.provides_directional_derivative, "{}", fmu.id);
        assert!(!cs.can_interpolate_inputs, "{}", fmu.id);
        assert_eq!(cs.max_output_derivative_order, 0, "{}", fmu.id);
        let de = fmu
            .md
            .default_experiment
            .as_ref()
            .expect("DefaultExperiment");
        assert!(de.start_time.is_some() && de.stop_time.is_some() && de.step_size.is_some());
    }
}
