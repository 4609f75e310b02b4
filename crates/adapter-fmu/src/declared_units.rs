//! The unit each Real variable of a controller FMU declares, as the contract checks it: the
//! variable's own `unit` attribute, or else the unit of the type its `declaredType` names
//! (FMI 2.0 `SimpleType`/`Real`, FMI 3.0 `Float64Type`/`Float32Type`).
//!
//! An FMI 2.0 description is read as the importer parsed it. The importer's flat description
//! of an FMI 3.0 FMU carries no units (the `fmi` crate's 3.0 schema refuses unit attributes on
//! variables), so its units are read here from the archive's own modelDescription.xml.

use cosim_native::{FmiVersion, Unit};
use fmi2_description::model::ModelDescription;
use std::collections::HashMap;
use std::path::Path;

/// Declared units by variable name (an FMI 3.0 array's elements, `beta_pitch[3]`, share the
/// array's).
#[derive(Debug, Clone, Default)]
pub struct DeclaredUnits {
    by_name: HashMap<String, String>,
}

impl DeclaredUnits {
    /// The units of the FMU `unit` loaded from `path`. `Err`: its description is unreadable.
    pub fn of(unit: &Unit, path: &Path) -> Result<DeclaredUnits, String> {
        match unit.fmi_version {
            FmiVersion::V3 => {
                let label = path.display().to_string();
                let mut zip = cosim_native::archive::Archive::open(path, &label)?;
                let xml = zip.read_text("modelDescription.xml")?;
                from_fmi3_xml(&xml)
            }
            FmiVersion::V2 => Ok(from_fmi2(&unit.md)),
        }
    }

    /// The unit variable `name` declares, directly or through its type; `None`: none.
    pub fn get(&self, name: &str) -> Option<&str> {
        let base = name.split_once('[').map_or(name, |(b, _)| b);
        self.by_name
            .get(name)
            .or_else(|| self.by_name.get(base))
            .map(String::as_str)
    }
}

fn from_fmi2(md: &ModelDescription) -> DeclaredUnits {
    let types: HashMap<&str, &str> = md
        .type_definitions
        .iter()
        .flat_map(|t| &t.simple_types)
        .filter_map(|t| Some((t.name.as_str(), t.real.as_ref()?.unit.as_deref()?)))
        .collect();
    let by_name = md
        .model_variables
        .variables
        .iter()
        .filter_map(|v| {
            let r = v.real.as_ref()?;
            let unit = r
                .unit
                .as_deref()
                .or_else(|| types.get(r.declared_type.as_deref()?).copied())?;
            Some((v.name.clone(), unit.to_string()))
        })
        .collect();
    DeclaredUnits { by_name }
}

/// A Float variable or type element's attributes this module reads.
#[derive(Default)]
struct Attributes {
    name: Option<String>,
    unit: Option<String>,
    declared_type: Option<String>,
}

fn attributes(e: &quick_xml::events::BytesStart<'_>) -> Result<Attributes, String> {
    let mut a = Attributes::default();
    for attr in e.attributes() {
        let attr = attr.map_err(|x| format!("modelDescription.xml: {x}"))?;
        let value = attr
            .unescape_value()
            .map_err(|x| format!("modelDescription.xml: {x}"))?
            .into_owned();
        match attr.key.as_ref() {
            b"name" => a.name = Some(value),
            b"unit" => a.unit = Some(value),
            b"declaredType" => a.declared_type = Some(value),
            _ => {}
        }
    }
    Ok(a)
}

/// The units of an FMI 3.0 description: `Float64Type`/`Float32Type` in `TypeDefinitions`,
/// and every `Float64`/`Float32` variable's own unit or its type's.
fn from_fmi3_xml(xml: &str) -> Result<DeclaredUnits, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut types: HashMap<String, String> = HashMap::new();
    let mut variables: Vec<Attributes> = Vec::new();
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let e = match &event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => e,
            _ => continue,
        };
        match e.name().as_ref() {
            b"Float64Type" | b"Float32Type" => {
                let a = attributes(e)?;
                if let (Some(name), Some(unit)) = (a.name, a.unit) {
                    types.insert(name, unit);
                }
            }
            b"Float64" | b"Float32" => variables.push(attributes(e)?),
            _ => {}
        }
    }
    let by_name = variables
        .into_iter()
        .filter_map(|a| {
            let unit = a
                .unit
                .or_else(|| types.get(a.declared_type.as_deref()?).cloned())?;
            Some((a.name?, unit))
        })
        .collect();
    Ok(DeclaredUnits { by_name })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fmi3_unit_is_the_variables_or_its_declared_types() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0">
          <UnitDefinitions><Unit name="m"/></UnitDefinitions>
          <TypeDefinitions><Float64Type name="Position" unit="m"/></TypeDefinitions>
          <ModelVariables>
            <Float64 name="x" valueReference="1" causality="input" declaredType="Position"/>
            <Float64 name="vx" valueReference="2" causality="input" unit="m/s"/>
            <Float64 name="z" valueReference="3" causality="input" declaredType="Position" unit="cm"/>
            <Float64 name="beta_pitch" valueReference="4" causality="output">
              <Dimension start="7"/>
            </Float64>
            <Float64 name="theta_ref" valueReference="5" causality="output" declaredType="Angle"/>
          </ModelVariables></fmiModelDescription>"#;
        let u = from_fmi3_xml(xml).unwrap();
        assert_eq!(u.get("x"), Some("m"));
        assert_eq!(u.get("vx"), Some("m/s"));
        // The variable's own attribute wins over its type's.
        assert_eq!(u.get("z"), Some("cm"));
        assert_eq!(u.get("beta_pitch[3]"), None);
        // A type that is not defined gives no unit.
        assert_eq!(u.get("theta_ref"), None);
    }
}
