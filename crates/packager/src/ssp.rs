//! The SSP 1.0 system of the paper's experiment: controller and plant, connected name to name
//! (every input of one FMU that has a same-named output in the other), with the parameter that
//! makes the controller fly the built-in square. The masters (fmpy, native Rust) read their
//! wiring from this file, so it is written down once.

use fmi2_description::model::{Causality, ModelDescription, VarType};
use std::fmt::Write;
use std::path::Path;

/// One FMU of the system: its instance name in the SSD and its model description.
pub struct Element<'a> {
    pub name: &'a str,
    pub md: &'a ModelDescription,
    /// Parameter values bound in the SSD (name, SSV type element, value).
    pub parameters: &'a [(&'a str, &'a str, &'a str)],
}

/// A connection `from.output -> to.input`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub from_element: String,
    pub from_connector: String,
    pub to_element: String,
    pub to_connector: String,
}

fn identifier(md: &ModelDescription) -> &str {
    md.co_simulation
        .as_ref()
        .map(|c| c.model_identifier.as_str())
        .unwrap_or("?")
}

/// Name-to-name connections between the elements' outputs and inputs.
pub fn connections(elements: &[Element]) -> Vec<Connection> {
    let mut out = Vec::new();
    for to in elements {
        for input in to
            .md
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            for from in elements.iter().filter(|e| e.name != to.name) {
                let matches = from.md.model_variables.variables.iter().any(|v| {
                    v.causality == Causality::Output
                        && v.name == input.name
                        && v.var_type() == input.var_type()
                });
                if matches {
                    out.push(Connection {
                        from_element: from.name.into(),
                        from_connector: input.name.clone(),
                        to_element: to.name.into(),
                        to_connector: input.name.clone(),
                    });
                }
            }
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SystemStructure.ssd text.
pub fn system_structure(
    name: &str,
    elements: &[Element],
    stop_time: f64,
    step_size: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="{}" generationTool="mixing-adaptive packager">"#,
        escape(name)
    );
    let _ = writeln!(s, r#"  <ssd:System name="{}">"#, escape(name));
    let _ = writeln!(s, "    <ssd:Elements>");
    for e in elements {
        let _ = writeln!(
            s,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="resources/{}.fmu">"#,
            escape(e.name),
            escape(identifier(e.md))
        );
        let _ = writeln!(s, "        <ssd:Connectors>");
        for v in &e.md.model_variables.variables {
            let kind = match v.causality {
                Causality::Input => "input",
                Causality::Output => "output",
                _ => continue,
            };
            let ty = match v.var_type() {
                Some(VarType::Real) => "Real",
                Some(VarType::Integer) => "Integer",
                Some(VarType::Boolean) => "Boolean",
                _ => continue,
            };
            let _ = writeln!(
                s,
                r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{ty}/></ssd:Connector>"#,
                escape(&v.name)
            );
        }
        let _ = writeln!(s, "        </ssd:Connectors>");
        if !e.parameters.is_empty() {
            let _ = writeln!(s, "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>");
            let _ = writeln!(
                s,
                r#"              <ssv:ParameterSet version="1.0" name="{}-parameters">"#,
                escape(e.name)
            );
            let _ = writeln!(s, "                <ssv:Parameters>");
            for (p, ty, value) in e.parameters {
                let _ = writeln!(
                    s,
                    r#"                  <ssv:Parameter name="{}"><ssv:{ty} value="{}"/></ssv:Parameter>"#,
                    escape(p),
                    escape(value)
                );
            }
            let _ = writeln!(
                s,
                "                </ssv:Parameters>\n              </ssv:ParameterSet>"
            );
            let _ = writeln!(s, "            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>");
        }
        let _ = writeln!(s, "      </ssd:Component>");
    }
    let _ = writeln!(s, "    </ssd:Elements>");
    let _ = writeln!(s, "    <ssd:Connections>");
    for c in connections(elements) {
        let _ = writeln!(
            s,
            r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
            escape(&c.from_element),
            escape(&c.from_connector),
            escape(&c.to_element),
            escape(&c.to_connector)
        );
    }
    let _ = writeln!(s, "    </ssd:Connections>");
    let _ = writeln!(s, "  </ssd:System>");
    // libcosim reads its fixed step from the OSP annotation; other tools ignore it.
    let _ = writeln!(
        s,
        r#"  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time}">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{step_size}"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>"#
    );
    let _ = writeln!(s, "</ssd:SystemStructureDescription>");
    s
}

/// Writes the `.ssp`: SystemStructure.ssd plus the FMUs under resources/.
pub fn write_ssp(path: &Path, ssd: String, fmus: &[&Path]) -> Result<(), String> {
    let mut entries = vec![("SystemStructure.ssd".to_string(), ssd.into_bytes())];
    for fmu in fmus {
        let data = std::fs::read(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let name = fmu
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("model.fmu");
        entries.push((format!("resources/{name}"), data));
    }
    crate::archive::write_zip(path, entries)
}
