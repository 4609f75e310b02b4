//! `package-fmus` writes only inside `--out`: a system, component or model name that is not a
//! plain file name is refused before anything is written.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A scratch tree: models/ with the wind model's description, a fake linux64 library for it,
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
            t.path("a/b/out/Plain.ssp"),
            t.path("a/b/out/WindDisturbance.fmu")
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
    let xml = t.path("models/WindDisturbance.xml");
    let text = std::fs::read_to_string(&xml).unwrap();
    let evil = text.replace(
        "modelIdentifier=\"WindDisturbance\"",
        "modelIdentifier=\"../../escaped_by_model\"",
    );
    assert_ne!(evil, text);
    std::fs::write(&xml, evil).unwrap();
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
