//! Where the packaged FMUs are, that they are what the sources build, and their unpacking.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The workspace root: `dist/`, `modelDescription/` and `target/` are found from there, so the
/// suites run the same from any directory.
pub fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root exists")
}

pub fn dist_dir() -> PathBuf {
    project_root().join("dist")
}

/// `dist/<id>.fmu`, or a failure that says how to make it. Refuses a stale dist/ (see
/// [`assert_dist_is_fresh`]): these tests are of what the sources build, not of an old package.
pub fn fmu_path(id: &str) -> PathBuf {
    let p = dist_dir().join(format!("{id}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: run packaging/build_fmus.sh (from {}) first; it builds the FMUs in \
         release mode and packages them into dist/",
        p.display(),
        project_root().display()
    );
    static FRESH: OnceLock<()> = OnceLock::new();
    FRESH.get_or_init(assert_dist_is_fresh);
    p
}

/// Newest modification time of the files under `dir`.
fn newest_under(dir: &Path) -> std::time::SystemTime {
    let mut newest = std::time::SystemTime::UNIX_EPOCH;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return newest;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let time = if path.is_dir() {
            newest_under(&path)
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .unwrap_or(newest)
        };
        newest = newest.max(time);
    }
    newest
}

/// The crate under crates/ whose `[lib] name` is `lib_name` (the binding of one FMU).
fn binding_crate(lib_name: &str) -> Option<PathBuf> {
    let crates = project_root().join("crates");
    std::fs::read_dir(crates).ok()?.flatten().find_map(|e| {
        let manifest = std::fs::read_to_string(e.path().join("Cargo.toml")).ok()?;
        manifest
            .contains(&format!("name = \"{lib_name}\""))
            .then(|| e.path())
    })
}

/// dist/ must hold what the sources build now: every model description in dist/ equals its
/// source, every packaged linux64 binary equals the release build, and that build is newer than
/// every source it comes from (the core, the fmi2 layer and its declare! macro, the shared
/// binding helpers, its own
/// binding crate and its model description).
pub fn assert_dist_is_fresh() {
    let root = project_root();
    let stale = |why: String| -> ! {
        panic!("dist/ is stale ({why}): run packaging/build_fmus.sh to rebuild and repackage")
    };
    let shared = [
        root.join("src"),
        root.join("crates/fmi2/src"),
        root.join("crates/fmi2-macros/src"),
        root.join("crates/fmu-common/src"),
    ];
    let newest_shared = shared.iter().map(|d| newest_under(d)).max().unwrap();
    let xmls = packager::model_descriptions_in(&root.join("modelDescription"))
        .unwrap_or_else(|e| panic!("{e}"));
    for xml in xmls {
        let text = std::fs::read_to_string(&xml).unwrap();
        let id = packager::model_identifier(&xml).unwrap_or_else(|e| panic!("{e}"));
        let archive = read_zip(&dist_dir().join(format!("{id}.fmu")));
        let entry = |name: &str| archive.iter().find(|e| e.name == name).map(|e| &e.data);
        if entry("modelDescription.xml").map(|d| d.as_slice()) != Some(text.as_bytes()) {
            stale(format!(
                "dist/{id}.fmu has another modelDescription.xml than modelDescription/"
            ));
        }
        // The packager's own rule for which library holds the model (`lib<crate lib name>.so`).
        let library = packager::library_file_name(&id, packager::Platform::Linux64);
        let lib_name = &library["lib".len()..library.len() - ".so".len()];
        let built = root.join("target/release").join(&library);
        let Ok(bytes) = std::fs::read(&built) else {
            stale(format!("{} is missing", built.display()))
        };
        if entry(&format!("binaries/linux64/{id}.so")) != Some(&bytes) {
            stale(format!(
                "dist/{id}.fmu holds another binary than {}",
                built.display()
            ));
        }
        let own =
            binding_crate(lib_name).unwrap_or_else(|| panic!("no crate builds lib {lib_name}"));
        let newest_source = newest_shared
            .max(newest_under(&own.join("src")))
            .max(std::fs::metadata(&xml).and_then(|m| m.modified()).unwrap());
        let built_at = std::fs::metadata(&built)
            .and_then(|m| m.modified())
            .unwrap();
        if built_at < newest_source {
            stale(format!(
                "a source changed after {} was built",
                built.display()
            ));
        }
    }
}

/// One entry of a zip archive, as stored.
pub struct ZipEntry {
    pub raw_name: Vec<u8>,
    pub name: String,
    pub compression: zip::CompressionMethod,
    pub is_dir: bool,
    pub is_symlink: bool,
    pub encrypted: bool,
    pub data: Vec<u8>,
}

pub fn read_zip(path: &Path) -> Vec<ZipEntry> {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut archive =
        zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (0..archive.len())
        .map(|i| {
            let mut f = archive.by_index(i).expect("zip entry");
            let name = f.name().expect("entry name").into_owned();
            let mut data = Vec::new();
            if f.is_file() {
                f.read_to_end(&mut data).expect("entry data");
            }
            ZipEntry {
                raw_name: f.name_raw().to_vec(),
                name,
                compression: f.compression(),
                is_dir: f.is_dir(),
                is_symlink: f.is_symlink(),
                encrypted: f.encrypted(),
                data,
            }
        })
        .collect()
}

/// Unzip `dist/<id>.fmu` into `dir`.
pub fn unzip_fmu(id: &str, dir: &Path) {
    for e in read_zip(&fmu_path(id)) {
        assert!(
            !e.name.starts_with('/') && !e.name.contains(".."),
            "unsafe entry {}",
            e.name
        );
        let target = dir.join(&e.name);
        if e.is_dir {
            std::fs::create_dir_all(&target).unwrap();
            continue;
        }
        std::fs::create_dir_all(target.parent().unwrap()).unwrap();
        std::fs::write(&target, &e.data).unwrap();
    }
}
