//! Opening an SSP: its system description and its FMUs extracted to a temporary directory.

use crate::archive;
use crate::interrupted;
use crate::Error;
use packager::ssp::{read_system_structure, SystemDescription};
use std::path::Path;

/// An SSP opened for running: its description and the FMUs extracted next to it.
pub struct System {
    pub description: SystemDescription,
    pub(crate) _dir: tempfile::TempDir,
    pub(crate) fmu_paths: Vec<(String, std::path::PathBuf)>,
}

/// Opens an SSP: checks the archive, reads its SSD, and extracts each component's FMU to
/// `<component>.fmu` in a new temporary directory (removed when the System is dropped). Two
/// components may have FMUs of one file name in different folders.
pub fn open_ssp(path: &Path) -> Result<System, Error> {
    let label = path.display().to_string();
    let err = |e: &dyn std::fmt::Display| format!("{label}: {e}");
    let mut zip = archive::Archive::open(path, &label)?;
    if !zip.has("SystemStructure.ssd") {
        return Err(format!("{label} has no SystemStructure.ssd").into());
    }
    let text = zip.read_text("SystemStructure.ssd")?;
    let description = read_system_structure(&text)?;
    let mut names = std::collections::HashSet::new();
    for c in &description.components {
        if !packager::plain_file_name(&c.name) {
            return Err(format!(
                "{label}: component name '{}' is not a plain file name",
                c.name
            )
            .into());
        }
        if !names.insert(c.name.as_str()) {
            return Err(format!("{label}: component name '{}' is used twice", c.name).into());
        }
    }
    let dir = tempfile::Builder::new()
        .prefix("ssp-")
        .tempdir()
        .map_err(|e| err(&e))?;
    let mut fmu_paths = Vec::new();
    for c in &description.components {
        let (name, source) = (&c.name, &c.source);
        if !zip.has(source) {
            return Err(format!(
                "{label}: component '{name}' names {source}, which the archive does not hold"
            )
            .into());
        }
        let target = dir.path().join(format!("{name}.fmu"));
        zip.extract(source, &target, &interrupted)?;
        // The FMU's own entries pass the same checks now, before it is unpacked.
        archive::Archive::open(&target, &format!("{label}: {source}"))?;
        fmu_paths.push((name.clone(), target));
    }
    Ok(System {
        description,
        _dir: dir,
        fmu_paths,
    })
}
