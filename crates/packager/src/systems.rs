//! System declarations (`packaging/systems/<name>.toml`): which models a system couples, under
//! which instance names, in which order, with which bound parameters and default experiment.
//! The packager turns each into `<name>.ssp`; nothing in the code lists the systems.

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One system as declared.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSpec {
    pub name: String,
    /// Default experiment stop time in s.
    pub stop_time: f64,
    /// Fixed communication step in s (written as the OSP FixedStepAlgorithm annotation).
    pub step_size: f64,
    /// In stepping order.
    pub components: Vec<ComponentSpec>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSpec {
    /// Instance name in the SSD (`controller.Jx` names a parameter of it).
    pub name: String,
    /// Model identifier of its FMU (a model description in modelDescription/).
    pub model: String,
    #[serde(default)]
    pub parameters: Vec<ParameterSpec>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    pub name: String,
    /// SSV type element: Real, Integer, Boolean or String.
    #[serde(rename = "type")]
    pub ty: String,
    pub value: String,
}

impl SystemSpec {
    /// Parses one declaration; errors name the file, and TOML errors keep line and column.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let spec: SystemSpec =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        spec.check()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(spec)
    }

    fn check(&self) -> Result<(), String> {
        if !(self.stop_time.is_finite() && self.stop_time > 0.0) {
            return Err(format!("stop_time = {}: must be > 0", self.stop_time));
        }
        if !(self.step_size.is_finite() && self.step_size > 0.0) {
            return Err(format!("step_size = {}: must be > 0", self.step_size));
        }
        // The system's name is its SSP's file name, a component's the name its FMU is
        // extracted under: neither may reach outside the directory it is written to.
        if !crate::plain_file_name(&self.name) {
            return Err(format!(
                "system name '{}' is not a plain file name",
                self.name
            ));
        }
        if self.components.is_empty() {
            return Err("a system needs at least one component".into());
        }
        for (i, c) in self.components.iter().enumerate() {
            if !crate::plain_file_name(&c.name) {
                return Err(format!(
                    "component name '{}' is not a plain file name",
                    c.name
                ));
            }
            if self.components[..i].iter().any(|d| d.name == c.name) {
                return Err(format!("component name '{}' is used twice", c.name));
            }
            for p in &c.parameters {
                if !matches!(p.ty.as_str(), "Real" | "Integer" | "Boolean" | "String") {
                    return Err(format!(
                        "{}.{}: type '{}' is not Real, Integer, Boolean or String",
                        c.name, p.name, p.ty
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Every `*.toml` in `dir`, sorted by file name.
pub fn system_files_in(dir: &Path) -> Result<Vec<PathBuf>, String> {
    crate::files_with_extension(dir, "toml")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SystemSpec, String> {
        let spec: SystemSpec = toml::from_str(text).map_err(|e| e.to_string())?;
        spec.check()?;
        Ok(spec)
    }

    #[test]
    fn the_paper_experiment_declaration_reads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../packaging/systems/PaperExperiment.toml");
        let spec = SystemSpec::read(&path).unwrap();
        assert_eq!(spec.name, "PaperExperiment");
        let names: Vec<_> = spec.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["controller", "plant"]);
        assert_eq!(spec.components[0].parameters[0].name, "trajectory");
    }

    #[test]
    fn duplicate_names_bad_types_and_bad_times_are_refused() {
        let two = r#"name = "S"
stop_time = 1.0
step_size = 0.1
[[components]]
name = "a"
model = "M"
[[components]]
name = "a"
model = "N""#;
        assert_eq!(parse(two).unwrap_err(), "component name 'a' is used twice");
        let ty = r#"name = "S"
stop_time = 1.0
step_size = 0.1
[[components]]
name = "a"
model = "M"
parameters = [{ name = "p", type = "Float", value = "1" }]"#;
        assert_eq!(
            parse(ty).unwrap_err(),
            "a.p: type 'Float' is not Real, Integer, Boolean or String"
        );
        let stop = "name = \"S\"\nstop_time = 0.0\nstep_size = 0.1\ncomponents = []";
        assert_eq!(parse(stop).unwrap_err(), "stop_time = 0: must be > 0");
        let unknown =
            "name = \"S\"\nstop_time = 1.0\nstep_size = 0.1\nstopTime = 3\ncomponents = []";
        let e = parse(unknown).unwrap_err();
        assert!(
            e.contains("unknown field `stopTime`") && e.contains("line 4"),
            "{e}"
        );
    }
}
