//! SSP 1.0 systems: components connected name to name (every input of one FMU that has a
//! same-named output in another), with bound parameters and a default experiment. The masters
//! (fmpy, libcosim, native Rust) read their wiring from the SSD, so it is written down once; the
//! reader here is this project's only SSD reader in Rust.

use crate::systems::ParameterSpec;
use crate::Standard;
use fmi2_description::model::{Causality, ModelDescription, VarType};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// One FMU of the system: its instance name in the SSD and its model description.
pub struct Element<'a> {
    pub name: &'a str,
    pub md: &'a ModelDescription,
    /// Parameter values bound in the SSD.
    pub parameters: &'a [ParameterSpec],
}

/// A connection `from.output -> to.input`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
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

/// Refuses wiring no master can run: a connection between unknown components or connectors, a
/// start that is not an output or an end that is not an input, mismatched types, and an input
/// fed by more than one connection. `models` gives each component's model description.
pub fn check_connections(
    connections: &[Connection],
    models: &[(&str, &ModelDescription)],
) -> Result<(), String> {
    let variable = |element: &str, connector: &str| {
        let (_, md) = models
            .iter()
            .find(|(name, _)| *name == element)
            .ok_or_else(|| format!("connection names unknown component '{element}'"))?;
        md.model_variables
            .variables
            .iter()
            .find(|v| v.name == connector)
            .ok_or_else(|| format!("component '{element}' has no variable '{connector}'"))
    };
    for (i, c) in connections.iter().enumerate() {
        let what = format!(
            "connection {}.{} -> {}.{}",
            c.from_element, c.from_connector, c.to_element, c.to_connector
        );
        let from =
            variable(&c.from_element, &c.from_connector).map_err(|e| format!("{what}: {e}"))?;
        let to = variable(&c.to_element, &c.to_connector).map_err(|e| format!("{what}: {e}"))?;
        if from.causality != Causality::Output {
            return Err(format!("{what}: the start is not an output"));
        }
        if to.causality != Causality::Input {
            return Err(format!("{what}: the end is not an input"));
        }
        if from.var_type() != to.var_type() {
            let name = |t: Option<VarType>| t.map(|t| t.as_str()).unwrap_or("?");
            return Err(format!(
                "{what}: type {} does not match type {}",
                name(from.var_type()),
                name(to.var_type())
            ));
        }
        let fed_before = connections[..i]
            .iter()
            .find(|d| d.to_element == c.to_element && d.to_connector == c.to_connector);
        if let Some(d) = fed_before {
            return Err(format!(
                "{what}: input {}.{} is already fed by {}.{}",
                c.to_element, c.to_connector, d.from_element, d.from_connector
            ));
        }
    }
    Ok(())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SystemStructure.ssd text of the FMI 2.0 system (components from
/// `resources/<id>.fmu`).
pub fn system_structure(
    name: &str,
    elements: &[Element],
    stop_time: f64,
    step_size: f64,
) -> String {
    system_structure_for(Standard::Fmi2, name, elements, stop_time, step_size)
}

/// The SystemStructure.ssd text of the system whose FMUs follow `standard`: the same for every
/// standard but each component's source, `resources/` + [`Standard::fmu_file_name`]. The
/// connectors are the FMI 2.0 descriptions' variables, which the FMI 3.0 descriptions present
/// as the same scalars (`k_v[3]` included).
pub fn system_structure_for(
    standard: Standard,
    name: &str,
    elements: &[Element],
    stop_time: f64,
    step_size: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd" version="1.0" name="{}" generationTool="mixing-adaptive packager">"#,
        escape(name)
    );
    let _ = writeln!(s, r#"  <ssd:System name="{}">"#, escape(name));
    let _ = writeln!(s, "    <ssd:Elements>");
    for e in elements {
        let _ = writeln!(
            s,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="resources/{}">"#,
            escape(e.name),
            escape(&standard.fmu_file_name(identifier(e.md)))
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
            for p in e.parameters {
                let _ = writeln!(
                    s,
                    r#"                  <ssv:Parameter name="{}"><ssv:{} value="{}"/></ssv:Parameter>"#,
                    escape(&p.name),
                    p.ty,
                    escape(&p.value)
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
    // OMSimulator's command line builds a system only with its own fixed-step master
    // annotation; the step is the system's own. Other tools ignore the annotation.
    let _ = writeln!(
        s,
        r#"    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations>
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="{step_size}"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>"#
    );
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

/// What a master needs from an SSD: components (with FMU source and bound parameters), the
/// connections, and the default experiment. `stop_time` and `step_size` are `None` where the
/// SSD does not give them: a master then needs them from its user.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SystemDescription {
    pub name: String,
    pub components: Vec<ComponentDescription>,
    pub connections: Vec<Connection>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
}

/// One component of the SSD: instance name, FMU source inside the SSP, bound parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentDescription {
    pub name: String,
    pub source: String,
    pub parameters: Vec<BoundParameter>,
}

/// A parameter value bound in the SSD: name, SSV type element (Real, Integer, ...), value text.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundParameter {
    pub name: String,
    pub ty: String,
    pub value: String,
}

/// An optional numeric attribute: absent is `None`, present but not a number is an error.
fn number(text: Option<String>, what: &str) -> Result<Option<f64>, String> {
    text.map(|t| {
        t.trim()
            .parse()
            .map_err(|_| format!("SystemStructure.ssd: {what} = '{t}' is not a number"))
    })
    .transpose()
}

/// Parses the SystemStructure.ssd text (the subset this project writes and SSP 1.0 defines).
pub fn read_system_structure(text: &str) -> Result<SystemDescription, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut sys = SystemDescription {
        name: String::new(),
        components: Vec::new(),
        connections: Vec::new(),
        stop_time: None,
        step_size: None,
    };
    let mut parameter: Option<String> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("SystemStructure.ssd: {e}"))?;
        let (Event::Start(e) | Event::Empty(e)) = &event else {
            if matches!(event, Event::Eof) {
                break;
            }
            continue;
        };
        let attr = |key: &str| -> Option<String> {
            e.attributes()
                .flatten()
                .find(|a| a.key.as_ref() == key.as_bytes())
                .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
        };
        let need = |key: &str| {
            attr(key).ok_or_else(|| format!("SystemStructure.ssd: element without {key}"))
        };
        let local = e.local_name();
        match local.as_ref() {
            b"SystemStructureDescription" => sys.name = attr("name").unwrap_or_default(),
            b"Component" => sys.components.push(ComponentDescription {
                name: need("name")?,
                source: need("source")?,
                parameters: Vec::new(),
            }),
            b"Parameter" => parameter = attr("name"),
            b"Real" | b"Integer" | b"Boolean" | b"String" if parameter.is_some() => {
                let ty = String::from_utf8_lossy(local.as_ref()).into_owned();
                let value = need("value")?;
                if let (Some(p), Some(c)) = (parameter.take(), sys.components.last_mut()) {
                    c.parameters.push(BoundParameter { name: p, ty, value });
                }
            }
            b"Connection" => sys.connections.push(Connection {
                from_element: need("startElement")?,
                from_connector: need("startConnector")?,
                to_element: need("endElement")?,
                to_connector: need("endConnector")?,
            }),
            b"DefaultExperiment" => sys.stop_time = number(attr("stopTime"), "stopTime")?,
            b"FixedStepAlgorithm" => sys.step_size = number(attr("baseStepSize"), "baseStepSize")?,
            _ => {}
        }
    }
    Ok(sys)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn md(path: &str) -> ModelDescription {
        let text = std::fs::read_to_string(format!(
            "{}/../../modelDescription/{path}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        fmi2_description::parse(&text).unwrap()
    }

    #[test]
    fn connects_every_measurement_and_every_pwm_name_to_name() {
        let (c, p) = (md("MixingAdaptiveController.xml"), md("QuadrotorPlant.xml"));
        let elements = [
            Element {
                name: "controller",
                md: &c,
                parameters: &[],
            },
            Element {
                name: "plant",
                md: &p,
                parameters: &[],
            },
        ];
        let conns = connections(&elements);
        let to_controller: Vec<_> = conns
            .iter()
            .filter(|c| c.to_element == "controller")
            .map(|c| c.to_connector.as_str())
            .collect();
        assert_eq!(to_controller, mixing_names());
        let to_plant: Vec<_> = conns
            .iter()
            .filter(|c| c.to_element == "plant")
            .map(|c| c.to_connector.as_str())
            .collect();
        assert_eq!(to_plant, ["u1", "u2", "u3", "u4"]);
        assert!(conns
            .iter()
            .all(|c| c.from_connector == c.to_connector && c.from_element != c.to_element));
    }

    fn mixing_names() -> Vec<&'static str> {
        vec![
            "x",
            "y",
            "z",
            "vx",
            "vy",
            "vz",
            "theta",
            "phi",
            "psi",
            "theta_dot",
            "phi_dot",
            "psi_dot",
        ]
    }

    #[test]
    fn what_is_written_is_read_back() {
        let (c, p) = (md("MixingAdaptiveController.xml"), md("QuadrotorPlant.xml"));
        let trajectory = [ParameterSpec {
            name: "trajectory".into(),
            ty: "Integer".into(),
            value: "1".into(),
        }];
        let elements = [
            Element {
                name: "controller",
                md: &c,
                parameters: &trajectory,
            },
            Element {
                name: "plant",
                md: &p,
                parameters: &[],
            },
        ];
        let text = system_structure("PaperExperiment", &elements, 93.0, 0.001);
        let sys = read_system_structure(&text).unwrap();
        assert_eq!(sys.name, "PaperExperiment");
        assert_eq!(sys.connections, connections(&elements));
        assert_eq!(sys.stop_time, Some(93.0));
        assert_eq!(sys.step_size, Some(0.001));
        assert_eq!(sys.components[0].name, "controller");
        assert_eq!(
            sys.components[0].source,
            "resources/MixingAdaptiveController.fmu"
        );
        let bound = BoundParameter {
            name: "trajectory".into(),
            ty: "Integer".into(),
            value: "1".into(),
        };
        assert_eq!(sys.components[0].parameters, vec![bound]);
        assert_eq!(sys.components[1].source, "resources/QuadrotorPlant.fmu");
        // The FMI 3.0 system: the same text but for the sources.
        let v3 = system_structure_for(Standard::Fmi3, "PaperExperiment", &elements, 93.0, 0.001);
        let sys3 = read_system_structure(&v3).unwrap();
        assert_eq!(
            sys3.components[1].source,
            "resources/QuadrotorPlant-fmi3.fmu"
        );
        assert_eq!(
            v3.replace("-fmi3.fmu", ".fmu"),
            text,
            "the FMI 3.0 SSD differs in more than its sources"
        );
    }

    fn paper_models() -> (ModelDescription, ModelDescription) {
        (md("MixingAdaptiveController.xml"), md("QuadrotorPlant.xml"))
    }

    fn conn(from: (&str, &str), to: (&str, &str)) -> Connection {
        Connection {
            from_element: from.0.into(),
            from_connector: from.1.into(),
            to_element: to.0.into(),
            to_connector: to.1.into(),
        }
    }

    #[test]
    fn the_generated_wiring_passes_the_connection_check() {
        let (c, p) = paper_models();
        let elements = [
            Element {
                name: "controller",
                md: &c,
                parameters: &[],
            },
            Element {
                name: "plant",
                md: &p,
                parameters: &[],
            },
        ];
        let models = [("controller", &c), ("plant", &p)];
        assert_eq!(check_connections(&connections(&elements), &models), Ok(()));
    }

    #[test]
    fn the_connection_check_refuses_double_feeds_and_mismatches() {
        let (c, p) = paper_models();
        let models = [("controller", &c), ("plant", &p)];
        let check = |conns: &[Connection]| check_connections(conns, &models).unwrap_err();
        let twice = [
            conn(("controller", "u1"), ("plant", "u1")),
            conn(("controller", "u2"), ("plant", "u1")),
        ];
        assert_eq!(
            check(&twice),
            "connection controller.u2 -> plant.u1: input plant.u1 is already fed by controller.u1"
        );
        // `saturated` is a Boolean output, u1 a Real input.
        let types = [conn(("controller", "saturated"), ("plant", "u1"))];
        assert_eq!(
            check(&types),
            "connection controller.saturated -> plant.u1: type Boolean does not match type Real"
        );
        let backwards = [conn(("plant", "u1"), ("controller", "u1"))];
        assert_eq!(
            check(&backwards),
            "connection plant.u1 -> controller.u1: the start is not an output"
        );
        let into_output = [conn(("plant", "x"), ("controller", "u1"))];
        assert_eq!(
            check(&into_output),
            "connection plant.x -> controller.u1: the end is not an input"
        );
        let unknown = [conn(("wind", "w"), ("plant", "u1"))];
        assert_eq!(
            check(&unknown),
            "connection wind.w -> plant.u1: connection names unknown component 'wind'"
        );
        let no_var = [conn(("controller", "u9"), ("plant", "u1"))];
        assert_eq!(
            check(&no_var),
            "connection controller.u9 -> plant.u1: component 'controller' has no variable 'u9'"
        );
    }

    #[test]
    fn an_ssd_without_default_experiment_has_no_stop_time_and_bad_numbers_are_errors() {
        let bare = r#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="S"><ssd:System name="S"/></ssd:SystemStructureDescription>"#;
        let sys = read_system_structure(bare).unwrap();
        assert_eq!((sys.stop_time, sys.step_size), (None, None));
        let bad = bare.replace(
            "<ssd:System name=\"S\"/>",
            "<ssd:System name=\"S\"/><ssd:DefaultExperiment stopTime=\"soon\"/>",
        );
        assert_eq!(
            read_system_structure(&bad).unwrap_err(),
            "SystemStructure.ssd: stopTime = 'soon' is not a number"
        );
    }
}
