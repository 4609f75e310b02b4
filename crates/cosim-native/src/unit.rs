//! One loaded FMU instance (FMI 2.0 or 3.0) with its model description, and its loading.

use crate::component::{self, Component, Value};
use crate::interrupted;
use crate::Error;
use crate::{archive, fmu_log, FmiVersion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;
use fmi2_description::model::{Causality, ModelDescription, VarType};
use std::path::Path;

/// A loaded FMU instance with its model description (for names → value references): for an
/// FMI 3.0 FMU the scalar-only description [`component::flatten`] makes of it, whose array
/// elements (`k_v[3]`) have handles for value references.
pub struct Unit {
    pub name: String,
    pub md: ModelDescription,
    /// The standard the FMU was loaded through.
    pub fmi_version: FmiVersion,
    pub(crate) component: Box<dyn Component>,
}

impl Unit {
    pub(crate) fn variable(
        &self,
        name: &str,
    ) -> Result<&fmi2_description::model::ScalarVariable, String> {
        self.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("{} has no variable '{name}'", self.name))
    }

    /// setupExperiment(start) → enter → exit initialisation (parameters set before); for FMI
    /// 3.0, enter (start, no stop time) → exit.
    pub fn initialise(&mut self, start_time: f64) -> Result<(), String> {
        self.component.initialise(start_time, None, None)
    }

    /// As an importer running one FMU on recorded inputs does it (fmpy's simulate_fmu, the
    /// cross-check's importers): setupExperiment with the stop time, enter initialisation, the
    /// inputs at the start time, exit.
    pub fn initialise_with_inputs(
        &mut self,
        start_time: f64,
        stop_time: f64,
        vrs: &[u32],
        values: &[f64],
    ) -> Result<(), String> {
        self.component
            .initialise(start_time, Some(stop_time), Some((vrs, values)))
    }

    pub fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        self.component.get_booleans(vrs, values)
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        self.component.get_reals(vrs, values)
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        self.component.set_reals(vrs, values)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.component.do_step(t, h)
    }

    /// Terminates the instance (errors are ignored: the run is over).
    pub fn terminate(&mut self) {
        self.component.terminate();
    }

    /// Back to the state right after instantiation (see [`Component::reset`]).
    pub fn reset(&mut self) -> Result<(), String> {
        self.component.reset()
    }

    pub fn vr(&self, name: &str) -> Result<u32, String> {
        Ok(self.variable(name)?.value_reference)
    }

    /// Sets a parameter or input from text, by its declared type.
    pub fn set_by_name(&mut self, name: &str, text: &str) -> Result<(), String> {
        let v = self.variable(name)?.clone();
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(format!(
                "'{}.{name}' is not a parameter or input",
                self.name
            ));
        }
        let bad = |ty: &str| format!("'{}.{name}': '{text}' is not a valid {ty} value", self.name);
        let value = match v.var_type() {
            Some(VarType::Real) => Value::Real(text.parse().map_err(|_| bad("Real"))?),
            Some(VarType::Integer) => Value::Integer(text.parse().map_err(|_| bad("Integer"))?),
            Some(VarType::Boolean) => {
                // Case-insensitive, as the Python master (which also gets Python's True/False).
                match text.to_ascii_lowercase().as_str() {
                    "true" | "1" => Value::Boolean(true),
                    "false" | "0" => Value::Boolean(false),
                    _ => return Err(bad("Boolean")),
                }
            }
            _ => {
                return Err(format!(
                    "'{}.{name}' has a type the master does not set",
                    self.name
                ))
            }
        };
        self.component
            .set_value(v.value_reference, value)
            .map_err(|e| {
                let why = fmu_log::take_last(&self.name).unwrap_or(e);
                format!(
                    "'{}.{name}' = {text} refused by {}: {why}",
                    self.name, self.md.model_name
                )
            })
    }
}

/// Loads an FMU through the `fmi` crate and instantiates it for co-simulation as `name`,
/// through the FMI 2.0 or the FMI 3.0 importer as its model description's `fmiVersion` says.
/// The archive is unpacked here, through the checks of [`archive`], into a temporary directory
/// that the import owns and removes.
pub fn load(name: &str, path: &Path) -> Result<Unit, Error> {
    let label = path.display().to_string();
    let err = |e: &dyn std::fmt::Debug| format!("{label}: {e:?}");
    fmu_log::install();
    let mut zip = archive::Archive::open(path, &label)?;
    if !zip.has("modelDescription.xml") {
        return Err(format!("{label}: not an FMU (no modelDescription.xml)").into());
    }
    let text = zip.read_text("modelDescription.xml")?;
    let version = FmiVersion::of(&text).map_err(|e| format!("{label}: {e}"))?;
    let dir = tempfile::Builder::new()
        .prefix("fmu-")
        .tempdir()
        .map_err(|e| format!("{label}: {e}"))?;
    zip.extract_all(dir.path(), &interrupted)?;
    let (md, component): (_, Box<dyn Component>) = match version {
        FmiVersion::V2 => {
            let import = <Fmi2Import as FmiImport>::new(dir, &text).map_err(|e| err(&e))?;
            let md = fmi2_description::parse(&text).map_err(|e| err(&e))?;
            let unit = component::Fmi2::new(name, import).map_err(|e| err(&e))?;
            (md, Box::new(unit))
        }
        FmiVersion::V3 => {
            let import = <Fmi3Import as FmiImport>::new(dir, &text)
                .map_err(|e| format!("{label}: the FMI 3.0 model description: {e}"))?;
            let (md, layout) = component::flatten(import.model_description())
                .map_err(|e| format!("{label}: {e}"))?;
            let unit =
                component::Fmi3::new(name, import, layout).map_err(|e| format!("{label}: {e}"))?;
            (md, Box::new(unit))
        }
    };
    Ok(Unit {
        name: name.to_string(),
        md,
        fmi_version: version,
        component,
    })
}
