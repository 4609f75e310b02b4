//! Packaging: the `.fmu` archive of every model in modelDescription/ (its layout and description, as FMI 2.0 lays them out) and
//! the SSP of every system declared in packaging/systems/. Both are deterministic (sorted
//! entries, fixed timestamps and permissions), so the same inputs give the same bytes.

#![deny(rustdoc::broken_intra_doc_links)]

pub mod archive;
pub mod ssp;
pub mod systems;

use fmi2_description::model::{Causality, ModelDescription, StartValue};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Whether `name` can name a file in a directory and nothing else: not empty, not `.` or `..`,
/// no separator (`/` or `\`) and no NUL. System, component and model names become file names.
pub fn plain_file_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
}

/// A platform an FMU ships a binary for (FMI 2.0 section 2.1: `binaries/<platform>/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
        }
    }

    /// What cargo names a cdylib on this platform (`lib` prefix on Linux only).
    fn cargo_prefix(self) -> &'static str {
        match self {
            Platform::Linux64 => "lib",
            Platform::Win64 => "",
        }
    }
}

/// One FMU to package.
pub struct FmuSpec {
    /// `modelDescription/<id>.xml`, the interface source of truth.
    pub model_description: PathBuf,
    /// The cdylib cargo built for each platform (`lib<crate>.so`, `<crate>.dll`).
    pub libraries: Vec<(Platform, PathBuf)>,
}

/// Reads and parses a model description, naming the file in any error.
pub fn read_model_description(xml_path: &Path) -> Result<ModelDescription, String> {
    let text =
        std::fs::read_to_string(xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    fmi2_description::parse(&text).map_err(|e| format!("{}: {e}", xml_path.display()))
}

/// The co-simulation model identifier of a model description.
pub fn identifier_of(md: &ModelDescription) -> Option<&str> {
    md.co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.as_str())
}

/// The model identifier declared in a model description.
pub fn model_identifier(xml_path: &Path) -> Result<String, String> {
    let md = read_model_description(xml_path)?;
    identifier_of(&md)
        .map(str::to_string)
        .ok_or_else(|| format!("{}: no CoSimulation element", xml_path.display()))
}

/// The file name cargo gives, on `platform`, the cdylib of the crate that implements
/// `model_identifier`: the crate's `[lib] name` is the identifier in snake case
/// (`QuadrotorPlant` -> `quadrotor_plant`), so no table has to list which crate builds which FMU.
pub fn library_file_name(model_identifier: &str, platform: Platform) -> String {
    let mut snake = String::new();
    for (i, ch) in model_identifier.chars().enumerate() {
        if ch.is_ascii_uppercase() {
            if i > 0 {
                snake.push('_');
            }
            snake.push(ch.to_ascii_lowercase());
        } else {
            snake.push(ch);
        }
    }
    format!(
        "{}{snake}.{}",
        platform.cargo_prefix(),
        platform.extension()
    )
}

/// Every `*.xml` in `dir`, sorted by file name (so packaging order does not depend on the
/// filesystem).
pub fn model_descriptions_in(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let found = files_with_extension(dir, "xml")?;
    if found.is_empty() {
        return Err(format!("{}: no model descriptions (*.xml)", dir.display()));
    }
    Ok(found)
}

/// Every `*.<extension>` file in `dir`, sorted by name.
pub fn files_with_extension(dir: &Path, extension: &str) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut found = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if path.extension().is_some_and(|x| x == extension) {
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
}

/// Writes `<out>/<modelIdentifier>.fmu` and returns its path.
pub fn package_fmu(spec: &FmuSpec, out: &Path) -> Result<PathBuf, String> {
    let md = read_model_description(&spec.model_description)?;
    let id = identifier_of(&md).ok_or_else(|| {
        format!(
            "{}: no CoSimulation element",
            spec.model_description.display()
        )
    })?;
    // The identifier names the .fmu and its binaries: it must not reach outside `out`.
    if !plain_file_name(id) {
        return Err(format!(
            "{}: model identifier '{id}' is not a plain file name",
            spec.model_description.display()
        ));
    }
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
    let xml = read(&spec.model_description)?;
    let platforms: Vec<_> = spec.libraries.iter().map(|(p, _)| p.folder()).collect();
    let index = documentation_index(&md, &platforms);
    let mut entries = vec![
        ("modelDescription.xml".to_string(), xml),
        ("documentation/index.html".to_string(), index.into_bytes()),
        (
            "documentation/LICENSE.txt".to_string(),
            LICENSE_TEXT.as_bytes().to_vec(),
        ),
    ];
    for (platform, library) in &spec.libraries {
        let name = format!(
            "binaries/{}/{id}.{}",
            platform.folder(),
            platform.extension()
        );
        entries.push((name, read(library)?));
    }
    let path = out.join(format!("{id}.fmu"));
    archive::write_zip(&path, entries)?;
    Ok(path)
}

const LICENSE_TEXT: &str = "This FMU is part of the mixing-adaptive project and is licensed under \
MIT OR Apache-2.0, at your option. It statically links the Rust standard library (MIT OR \
Apache-2.0) and crates under MIT/Apache-2.0 licenses: nalgebra (Apache-2.0), serde, postcard, \
crc32fast, percent-encoding, rand, rand_chacha, rand_distr.\n";

fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`, written from the model description alone: its description and a
/// table of the inputs, outputs and parameters. A new FMU therefore needs no text here.
pub fn documentation_index(md: &ModelDescription, platforms: &[&str]) -> String {
    let id = html(identifier_of(md).unwrap_or(&md.model_name));
    let about = html(md.description.as_deref().unwrap_or(""));
    let mut rows = String::new();
    for v in &md.model_variables.variables {
        let causality = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
            _ => continue,
        };
        let ty = v.var_type().map(|t| t.as_str()).unwrap_or("?");
        let unit = v
            .real
            .as_ref()
            .and_then(|r| r.unit.as_deref())
            .unwrap_or("");
        let start = match v.start() {
            Some(StartValue::Real(x)) => format!("{x:?}"),
            Some(StartValue::Integer(i)) => i.to_string(),
            Some(StartValue::Boolean(b)) => b.to_string(),
            Some(StartValue::String(t)) => t,
            None => String::new(),
        };
        let _ = writeln!(
            rows,
            "<tr><td>{}</td><td>{causality}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            html(&v.name),
            html(unit),
            html(&start),
            html(v.description.as_deref().unwrap_or(""))
        );
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title></head>\n\
         <body><h1>{id}</h1><p>{about}</p><p>FMI 2.0 co-simulation, {}. See LICENSE.txt.</p>\n\
         <table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th>\
         <th>description</th></tr>\n{rows}</table></body></html>\n",
        platforms.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn models_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modelDescription")
    }

    #[test]
    fn library_names_follow_the_crates_lib_names() {
        let linux = Platform::Linux64;
        assert_eq!(
            library_file_name("MixingAdaptiveController", linux),
            "libmixing_adaptive_controller.so"
        );
        assert_eq!(
            library_file_name("QuadrotorPlant", Platform::Win64),
            "quadrotor_plant.dll"
        );
        assert_eq!(library_file_name("Wind", linux), "libwind.so");
    }

    /// Every model in modelDescription/ is found, and the cdylib its crate declares has the
    /// name the packager looks for (so a new FMU crate is packaged without a table entry).
    #[test]
    fn every_model_has_a_crate_whose_cdylib_the_packager_finds() {
        let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut lib_names = Vec::new();
        for entry in std::fs::read_dir(&crates).unwrap() {
            let manifest = entry.unwrap().path().join("Cargo.toml");
            let Ok(text) = std::fs::read_to_string(&manifest) else {
                continue;
            };
            let toml: toml::Value = toml::from_str(&text).unwrap();
            if let Some(lib) = toml.get("lib") {
                let cdylib = lib
                    .get("crate-type")
                    .and_then(|t| t.as_array())
                    .is_some_and(|t| t.iter().any(|x| x.as_str() == Some("cdylib")));
                if cdylib {
                    let name = lib.get("name").and_then(|n| n.as_str()).unwrap();
                    lib_names.push(format!("lib{name}.so"));
                }
            }
        }
        let xmls = model_descriptions_in(&models_dir()).unwrap();
        assert!(xmls.len() >= 2, "{xmls:?}");
        for xml in xmls {
            let id = model_identifier(&xml).unwrap();
            let expected = library_file_name(&id, Platform::Linux64);
            assert!(
                lib_names.contains(&expected),
                "{id}: no crate builds {expected} (found {lib_names:?})"
            );
        }
    }

    #[test]
    fn documentation_is_written_from_the_model_description() {
        for xml in model_descriptions_in(&models_dir()).unwrap() {
            let md = read_model_description(&xml).unwrap();
            let page = documentation_index(&md, &["linux64", "win64"]);
            assert!(page.contains("FMI 2.0 co-simulation, linux64, win64."));
            let about = md.description.clone().unwrap();
            assert!(page.contains(&html(&about)), "{}", xml.display());
            for v in &md.model_variables.variables {
                let listed = page.contains(&format!("<tr><td>{}</td>", html(&v.name)));
                let public = matches!(
                    v.causality,
                    Causality::Input | Causality::Output | Causality::Parameter
                );
                assert_eq!(listed, public, "{}: {}", xml.display(), v.name);
            }
        }
    }
}
