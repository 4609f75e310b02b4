//! Packaging: the `.fmu` archives of every model in modelDescription/, one per FMI standard
//! ([`Standard`]: FMI 2.0 and FMI 3.0, the same cdylib in both, each in its standard's platform
//! folders), and the SSPs of every system declared in packaging/systems/ (one per standard).
//! Both are deterministic (sorted entries, fixed timestamps and permissions), so the same inputs
//! give the same bytes.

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

/// The FMI standard an FMU follows. Every model ships one FMU per standard, from the same
/// cdylib (it exports both C APIs): `<id>.fmu` (FMI 2.0, description in
/// `modelDescription/<id>.xml`) and `<id>-fmi3.fmu` (FMI 3.0, description in
/// `modelDescription/fmi3/<id>.xml`). A system's SSP follows the same naming.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    pub const ALL: [Standard; 2] = [Standard::Fmi2, Standard::Fmi3];

    /// The `fmiVersion` attribute of its model descriptions (and the name on the command line).
    pub fn version(self) -> &'static str {
        match self {
            Standard::Fmi2 => "2.0",
            Standard::Fmi3 => "3.0",
        }
    }

    /// What its file names add to the model's or system's name.
    pub fn suffix(self) -> &'static str {
        match self {
            Standard::Fmi2 => "",
            Standard::Fmi3 => "-fmi3",
        }
    }

    /// `<id>.fmu` or `<id>-fmi3.fmu`.
    pub fn fmu_file_name(self, model_identifier: &str) -> String {
        format!("{model_identifier}{}.fmu", self.suffix())
    }

    /// `<system>.ssp` or `<system>-fmi3.ssp`.
    pub fn ssp_file_name(self, system: &str) -> String {
        format!("{system}{}.ssp", self.suffix())
    }

    /// Where its model descriptions are, given the FMI 2.0 folder (`modelDescription/`).
    pub fn descriptions_in(self, models: &Path) -> PathBuf {
        match self {
            Standard::Fmi2 => models.to_path_buf(),
            Standard::Fmi3 => models.join("fmi3"),
        }
    }
}

/// A platform an FMU ships a binary for. FMI 2.0 (section 2.1) names `linux64` and `win64` and
/// has no name for 64-bit ARM Linux; FMI 3.0 (section 2.5.1.1) names platform tuples
/// `<arch>-<sys>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Aarch64Linux,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Aarch64Linux];

    /// The name on `package-fmus --platforms`.
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The folder under `binaries/` in an FMU of `standard`, or `None` where that standard has
    /// no name for the platform (the FMU then ships no binary for it).
    pub fn folder(self, standard: Standard) -> Option<&'static str> {
        match (standard, self) {
            (Standard::Fmi2, Platform::Linux64) => Some("linux64"),
            (Standard::Fmi2, Platform::Win64) => Some("win64"),
            (Standard::Fmi2, Platform::Aarch64Linux) => None,
            (Standard::Fmi3, Platform::Linux64) => Some("x86_64-linux"),
            (Standard::Fmi3, Platform::Win64) => Some("x86_64-windows"),
            (Standard::Fmi3, Platform::Aarch64Linux) => Some("aarch64-linux"),
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
        }
    }

    /// What cargo names a cdylib on this platform (`lib` prefix on Linux only).
    fn cargo_prefix(self) -> &'static str {
        match self {
            Platform::Linux64 | Platform::Aarch64Linux => "lib",
            Platform::Win64 => "",
        }
    }
}

/// One FMU to package.
pub struct FmuSpec {
    /// The standard of `model_description`: it names the .fmu and the binaries' folders.
    pub standard: Standard,
    /// `modelDescription/<id>.xml` (FMI 2.0) or `modelDescription/fmi3/<id>.xml` (FMI 3.0).
    pub model_description: PathBuf,
    /// The FMI 2.0 description of the same model (`modelDescription/<id>.xml`; the same file
    /// for an FMI 2.0 FMU): the documentation's table of variables is written from it.
    pub variables: PathBuf,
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

/// What identifies a model description of either standard: its `fmiVersion`, the
/// co-simulation model identifier, and the token an importer passes to instantiate (FMI 2.0's
/// `guid`, FMI 3.0's `instantiationToken`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Identity {
    pub fmi_version: String,
    pub model_identifier: String,
    pub token: String,
}

/// Reads the [`Identity`] of a model description (FMI 2.0 or 3.0), naming the file in any
/// error.
pub fn read_identity(xml_path: &Path) -> Result<Identity, String> {
    use quick_xml::events::Event;
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", xml_path.display());
    let text = std::fs::read_to_string(xml_path).map_err(|e| err(&e))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut id = Identity {
        fmi_version: String::new(),
        model_identifier: String::new(),
        token: String::new(),
    };
    let mut root_seen = false;
    loop {
        match reader.read_event().map_err(|e| err(&e))? {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name();
                for a in e.attributes() {
                    let a = a.map_err(|e| err(&e))?;
                    let value = a
                        .decode_and_unescape_value(reader.decoder())
                        .map_err(|e| err(&e))?
                        .into_owned();
                    match (name.as_ref(), a.key.as_ref()) {
                        (b"fmiModelDescription", b"fmiVersion") => id.fmi_version = value,
                        (b"fmiModelDescription", b"guid" | b"instantiationToken") => {
                            id.token = value
                        }
                        (b"CoSimulation", b"modelIdentifier") => id.model_identifier = value,
                        _ => {}
                    }
                }
                root_seen |= name.as_ref() == b"fmiModelDescription";
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !root_seen {
        return Err(err(&"no fmiModelDescription element"));
    }
    if id.model_identifier.is_empty() {
        return Err(err(&"no CoSimulation element"));
    }
    Ok(id)
}

/// Writes `<out>/<modelIdentifier>.fmu` (FMI 2.0) or `<out>/<modelIdentifier>-fmi3.fmu`
/// (FMI 3.0) and returns its path. The description must declare the spec's standard; an FMI 3.0
/// description must have the model identifier and, as instantiation token, the guid of the
/// FMI 2.0 description beside it (the binary checks the token of either API against the same
/// value). A library for a platform the standard has no folder for is left out.
pub fn package_fmu(spec: &FmuSpec, out: &Path) -> Result<PathBuf, String> {
    let md = read_model_description(&spec.variables)?;
    let identity = read_identity(&spec.model_description)?;
    let id = identity.model_identifier.as_str();
    let shown = spec.model_description.display();
    // The identifier names the .fmu and its binaries: it must not reach outside `out`.
    if !plain_file_name(id) {
        return Err(format!(
            "{shown}: model identifier '{id}' is not a plain file name"
        ));
    }
    if identity.fmi_version != spec.standard.version() {
        return Err(format!(
            "{shown}: fmiVersion is '{}', expected '{}'",
            identity.fmi_version,
            spec.standard.version()
        ));
    }
    if spec.standard != Standard::Fmi2 {
        let v2 = read_identity(&spec.variables)?;
        if v2.model_identifier != identity.model_identifier || v2.token != identity.token {
            return Err(format!(
                "{shown}: model identifier '{id}' and token '{}' differ from the FMI 2.0 \
                 description {} ('{}', '{}')",
                identity.token,
                spec.variables.display(),
                v2.model_identifier,
                v2.token
            ));
        }
    }
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
    let xml = read(&spec.model_description)?;
    let shipped: Vec<_> = spec
        .libraries
        .iter()
        .filter_map(|(p, lib)| p.folder(spec.standard).map(|f| (*p, f, lib)))
        .collect();
    let folders: Vec<_> = shipped.iter().map(|(_, f, _)| *f).collect();
    let index = documentation_index(&md, spec.standard, &folders);
    let mut entries = vec![
        ("modelDescription.xml".to_string(), xml),
        ("documentation/index.html".to_string(), index.into_bytes()),
        (
            "documentation/LICENSE.txt".to_string(),
            LICENSE_TEXT.as_bytes().to_vec(),
        ),
    ];
    for (platform, folder, library) in shipped {
        let name = format!("binaries/{folder}/{id}.{}", platform.extension());
        entries.push((name, read(library)?));
    }
    let path = out.join(spec.standard.fmu_file_name(id));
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
/// `standard` and `platforms` (the binaries' folders) are named on the page; the variables are
/// the FMI 2.0 description's, an array's elements one row each.
pub fn documentation_index(
    md: &ModelDescription,
    standard: Standard,
    platforms: &[&str],
) -> String {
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
         <body><h1>{id}</h1><p>{about}</p><p>FMI {} co-simulation, {}. See LICENSE.txt.</p>\n\
         <table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th>\
         <th>description</th></tr>\n{rows}</table></body></html>\n",
        standard.version(),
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
            let page = documentation_index(&md, Standard::Fmi2, &["linux64", "win64"]);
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
    #[test]
    fn each_standard_names_its_files_and_platform_folders() {
        assert_eq!(Standard::Fmi2.fmu_file_name("Wind"), "Wind.fmu");
        assert_eq!(Standard::Fmi3.fmu_file_name("Wind"), "Wind-fmi3.fmu");
        assert_eq!(Standard::Fmi2.ssp_file_name("S"), "S.ssp");
        assert_eq!(Standard::Fmi3.ssp_file_name("S"), "S-fmi3.ssp");
        assert_eq!(Standard::Fmi3.version(), "3.0");
        let folders = |s: Standard| Platform::ALL.map(|p| p.folder(s));
        assert_eq!(
            folders(Standard::Fmi2),
            [Some("linux64"), Some("win64"), None]
        );
        assert_eq!(
            folders(Standard::Fmi3),
            [
                Some("x86_64-linux"),
                Some("x86_64-windows"),
                Some("aarch64-linux")
            ]
        );
        assert_eq!(
            library_file_name("QuadrotorPlant", Platform::Aarch64Linux),
            "libquadrotor_plant.so"
        );
        assert_eq!(
            Standard::Fmi3.descriptions_in(Path::new("m")),
            Path::new("m/fmi3")
        );
    }

    /// Every FMI 2.0 description has an FMI 3.0 twin with the same identifier and, as
    /// instantiation token, the same guid (the binary checks either against one value).
    #[test]
    fn every_model_has_an_fmi3_twin_with_its_identifier_and_token() {
        let v2s = model_descriptions_in(&models_dir()).unwrap();
        let v3s = model_descriptions_in(&Standard::Fmi3.descriptions_in(&models_dir())).unwrap();
        assert_eq!(v2s.len(), v3s.len());
        for v2 in v2s {
            let v3 = Standard::Fmi3
                .descriptions_in(&models_dir())
                .join(v2.file_name().unwrap());
            let (a, b) = (read_identity(&v2).unwrap(), read_identity(&v3).unwrap());
            assert_eq!(a.fmi_version, "2.0");
            assert_eq!(b.fmi_version, "3.0");
            assert_eq!(a.model_identifier, b.model_identifier);
            assert_eq!(a.token, b.token);
            assert!(a.token.starts_with('{'), "{a:?}");
            assert_eq!(
                a.model_identifier,
                model_identifier(&v2).unwrap(),
                "{}",
                v2.display()
            );
        }
    }

    fn fake_libraries(dir: &Path, id: &str) -> Vec<(Platform, PathBuf)> {
        Platform::ALL
            .iter()
            .map(|&p| {
                let path = dir.join(p.name()).join(library_file_name(id, p));
                std::fs::create_dir_all(path.parent().unwrap()).unwrap();
                std::fs::write(&path, format!("{} binary", p.name())).unwrap();
                (p, path)
            })
            .collect()
    }

    fn entries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
        use std::io::Read;
        let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        (0..zip.len())
            .map(|i| {
                let mut f = zip.by_index(i).unwrap();
                let mut data = Vec::new();
                f.read_to_end(&mut data).unwrap();
                (f.name().unwrap().to_string(), data)
            })
            .collect()
    }

    #[test]
    fn both_standards_package_the_same_libraries_in_their_own_folders() {
        let tmp = tempfile::tempdir().unwrap();
        let id = "WindDisturbance";
        let libraries = fake_libraries(tmp.path(), id);
        let v2 = models_dir().join("WindDisturbance.xml");
        let v3 = Standard::Fmi3
            .descriptions_in(&models_dir())
            .join("WindDisturbance.xml");
        let mut written = Vec::new();
        for (standard, xml) in [(Standard::Fmi2, &v2), (Standard::Fmi3, &v3)] {
            let spec = FmuSpec {
                standard,
                model_description: xml.clone(),
                variables: v2.clone(),
                libraries: libraries.clone(),
            };
            let fmu = package_fmu(&spec, tmp.path()).unwrap();
            assert_eq!(fmu, tmp.path().join(standard.fmu_file_name(id)));
            written.push(entries(&fmu));
        }
        let names = |e: &[(String, Vec<u8>)]| e.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(&written[0]),
            [
                "binaries/linux64/WindDisturbance.so",
                "binaries/win64/WindDisturbance.dll",
                "documentation/LICENSE.txt",
                "documentation/index.html",
                "modelDescription.xml"
            ]
        );
        assert_eq!(
            names(&written[1]),
            [
                "binaries/aarch64-linux/WindDisturbance.so",
                "binaries/x86_64-linux/WindDisturbance.so",
                "binaries/x86_64-windows/WindDisturbance.dll",
                "documentation/LICENSE.txt",
                "documentation/index.html",
                "modelDescription.xml"
            ]
        );
        let data =
            |e: &[(String, Vec<u8>)], n: &str| e.iter().find(|(m, _)| m == n).unwrap().1.clone();
        assert_eq!(
            data(&written[1], "binaries/x86_64-linux/WindDisturbance.so"),
            b"linux64 binary"
        );
        assert_eq!(
            data(&written[1], "binaries/x86_64-windows/WindDisturbance.dll"),
            data(&written[0], "binaries/win64/WindDisturbance.dll")
        );
        assert_eq!(
            data(&written[1], "binaries/aarch64-linux/WindDisturbance.so"),
            b"aarch64-linux binary"
        );
        assert_eq!(
            data(&written[1], "modelDescription.xml"),
            std::fs::read(&v3).unwrap()
        );
        let page = String::from_utf8(data(&written[1], "documentation/index.html")).unwrap();
        assert!(
            page.contains("FMI 3.0 co-simulation, x86_64-linux, x86_64-windows, aarch64-linux."),
            "{page}"
        );
    }

    #[test]
    fn a_description_of_another_standard_or_token_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let libraries = fake_libraries(tmp.path(), "WindDisturbance");
        let v2 = models_dir().join("WindDisturbance.xml");
        let v3 = Standard::Fmi3
            .descriptions_in(&models_dir())
            .join("WindDisturbance.xml");
        let spec = |standard, xml: &Path| FmuSpec {
            standard,
            model_description: xml.to_path_buf(),
            variables: v2.clone(),
            libraries: libraries.clone(),
        };
        let err = package_fmu(&spec(Standard::Fmi3, &v2), tmp.path()).unwrap_err();
        assert!(err.contains("fmiVersion is '2.0', expected '3.0'"), "{err}");
        let err = package_fmu(&spec(Standard::Fmi2, &v3), tmp.path()).unwrap_err();
        assert!(err.contains("fmiVersion is '3.0', expected '2.0'"), "{err}");
        let text = std::fs::read_to_string(&v3).unwrap();
        let token = read_identity(&v3).unwrap().token;
        let other = tmp.path().join("WindDisturbance.xml");
        std::fs::write(
            &other,
            text.replace(&token, "{00000000-0000-0000-0000-000000000000}"),
        )
        .unwrap();
        let err = package_fmu(&spec(Standard::Fmi3, &other), tmp.path()).unwrap_err();
        assert!(err.contains("differ from the FMI 2.0 description"), "{err}");
        assert!(!tmp.path().join("WindDisturbance-fmi3.fmu").exists());
    }
}
