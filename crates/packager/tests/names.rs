//! `package-fmus` writes only inside `--out`: a system, component or model name that is not a
//! plain file name is refused before anything is written.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A scratch tree: models/ with the wind model's descriptions (FMI 2.0, and FMI 3.0 in
/// models/fmi3/), a fake linux64 library for it,
/// systems/ with one declaration, and the output directory two levels down.
struct Tree {
    root: tempfile::TempDir,
}

impl Tree {
    fn new(system: &str) -> Tree {
        let root = tempfile::tempdir().unwrap();
        let dir = |p: &str| {
            let d = root.path().join(p);
            std::fs::create_dir_all(&d).unwrap();
            d
        };
        let models = dir("models");
        let xml = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/WindDisturbance.xml");
        std::fs::copy(xml, models.join("WindDisturbance.xml")).unwrap();
        let xml3 = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/fmi3/WindDisturbance.xml");
        std::fs::copy(xml3, dir("models/fmi3").join("WindDisturbance.xml")).unwrap();
        std::fs::write(dir("lib").join("libwind_disturbance.so"), b"not a library").unwrap();
        std::fs::write(dir("systems").join("s.toml"), system).unwrap();
        dir("a/b/out");
        Tree { root }
    }

    fn path(&self, p: &str) -> PathBuf {
        self.root.path().join(p)
    }

    fn package(&self) -> std::process::Output {
        Command::new(env!("CARGO_BIN_EXE_package-fmus"))
            .args(["--platforms", "linux64", "--target-dir"])
            .arg(self.path("lib"))
            .arg("--models")
            .arg(self.path("models"))
            .arg("--systems")
            .arg(self.path("systems"))
            .arg("--out")
            .arg(self.path("a/b/out"))
            .output()
            .unwrap()
    }

    /// Every file under the scratch tree outside models/, lib/ and systems/.
    fn written(&self) -> Vec<PathBuf> {
        fn walk(d: &Path, out: &mut Vec<PathBuf>) {
            for e in std::fs::read_dir(d).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(&p, out);
                } else {
                    out.push(p);
                }
            }
        }
        let mut out = Vec::new();
        walk(self.root.path(), &mut out);
        out.retain(|p| {
            !["models", "lib", "systems"]
                .iter()
                .any(|d| p.starts_with(self.path(d)))
        });
        out.sort();
        out
    }
}

fn declaration(system: &str, component: &str) -> String {
    format!(
        "name = \"{system}\"\nstop_time = 1.0\nstep_size = 0.001\n\
         [[components]]\nname = \"{component}\"\nmodel = \"WindDisturbance\"\n"
    )
}

#[test]
fn a_plain_system_is_packaged_inside_out() {
    let t = Tree::new(&declaration("Plain", "wind"));
    let o = t.package();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        t.written(),
        [
            t.path("a/b/out/Plain-fmi3.ssp"),
            t.path("a/b/out/Plain.ssp"),
            t.path("a/b/out/WindDisturbance-fmi3.fmu"),
            t.path("a/b/out/WindDisturbance.fmu"),
        ]
    );
}

#[test]
fn system_and_component_names_that_are_not_plain_file_names_are_refused() {
    let cases = [
        (
            "../../escaped_by_name",
            "wind",
            "system name '../../escaped_by_name'",
        ),
        ("/tmp/absolute", "wind", "system name '/tmp/absolute'"),
        ("..", "wind", "system name '..'"),
        ("a\\b", "wind", "system name 'a\\b'"),
        ("", "wind", "system name ''"),
        ("S", "../wind", "component name '../wind'"),
    ];
    for (system, component, needle) in cases {
        let t = Tree::new(&declaration(&system.replace('\\', "\\\\"), component));
        let o = t.package();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{system}/{component}: accepted");
        assert!(
            err.contains(needle) && err.contains("not a plain file name"),
            "{system}/{component}: {err}"
        );
        assert!(
            !t.path("a/escaped_by_name.ssp").exists(),
            "{system}: written outside --out"
        );
        // Refused while reading the declarations: nothing at all is written.
        assert_eq!(t.written(), Vec::<PathBuf>::new(), "{system}/{component}");
    }
}

#[test]
fn a_model_identifier_that_is_not_a_plain_file_name_is_refused() {
    let t = Tree::new(&declaration("S", "wind"));
    for xml in [
        "models/WindDisturbance.xml",
        "models/fmi3/WindDisturbance.xml",
    ] {
        let xml = t.path(xml);
        let text = std::fs::read_to_string(&xml).unwrap();
        let evil = text.replace(
            "modelIdentifier=\"WindDisturbance\"",
            "modelIdentifier=\"../../escaped_by_model\"",
        );
        assert_ne!(evil, text);
        std::fs::write(&xml, evil).unwrap();
    }
    let o = t.package();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("model identifier '../../escaped_by_model'")
            && err.contains("not a plain file name"),
        "{err}"
    );
    assert_eq!(t.written(), Vec::<PathBuf>::new());
}

#[test]
fn only_fmi2_is_packaged_when_asked_and_an_fmi3_description_without_a_twin_is_refused() {
    let t = Tree::new(&declaration("Plain", "wind"));
    let o = Command::new(env!("CARGO_BIN_EXE_package-fmus"))
        .args([
            "--platforms",
            "linux64",
            "--fmi-versions",
            "2.0",
            "--target-dir",
        ])
        .arg(t.path("lib"))
        .arg("--models")
        .arg(t.path("models"))
        .arg("--systems")
        .arg(t.path("systems"))
        .arg("--out")
        .arg(t.path("a/b/out"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        t.written(),
        [
            t.path("a/b/out/Plain.ssp"),
            t.path("a/b/out/WindDisturbance.fmu")
        ]
    );
    let t = Tree::new(&declaration("Plain", "wind"));
    std::fs::copy(
        t.path("models/fmi3/WindDisturbance.xml"),
        t.path("models/fmi3/Orphan.xml"),
    )
    .unwrap();
    let o = t.package();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("Orphan.xml: no FMI 2.0 description of the same name"),
        "{err}"
    );
    assert_eq!(t.written(), Vec::<PathBuf>::new());
}

#[test]
fn an_unknown_platform_or_version_is_named() {
    for (option, value, needle) in [
        (
            "--platforms",
            "linux64,riscv",
            "--platforms: unknown value 'riscv' (linux64, win64, aarch64-linux)",
        ),
        (
            "--fmi-versions",
            "1.0",
            "--fmi-versions: unknown value '1.0' (2.0, 3.0)",
        ),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_package-fmus"))
            .args([option, value])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{err}");
    }
}
