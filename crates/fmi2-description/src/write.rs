//! `modelDescription.xml` written from a model's declarations ([`fmi2::declare`]): the
//! variables in declaration order, start values read from a freshly instantiated model (so
//! they are the core's defaults), min/max from the declared ranges, the units the variables
//! use, the layer's log categories, and a ModelStructure derived from causality and the
//! declared InitialUnknowns dependencies. The GUID is the interface hash of the result.

use std::fmt::Write;
use std::path::Path;

use fmi2::declare::{self, Bounds, Declaration, Declared, Value};
use fmi2::logger::Category;
use fmi2::{Causality, Initial};

use crate::{interface_guid, parse, set_guid_in_xml, units, validate};

/// Set to rewrite the committed descriptions instead of comparing them (see
/// [`check_committed`]).
pub const WRITE_ENV: &str = "WRITE_MODEL_DESCRIPTIONS";

/// The command that rewrites every committed model description (the second run: the
/// controller's opt-in build of FMI 3.0 arrays, `modelDescription/fmi3-arrays/`).
pub const WRITE_COMMAND: &str = "WRITE_MODEL_DESCRIPTIONS=1 cargo test -p fmu-wind -p fmu-plant \
                                 -p fmu-controller committed_model_description && \
                                 WRITE_MODEL_DESCRIPTIONS=1 cargo test -p fmu-controller \
                                 --features fmi3-arrays committed_model_description_fmi3";

const PLACEHOLDER_GUID: &str = "{00000000-0000-0000-0000-000000000000}";

/// The model description of `M`, validated, with its interface GUID.
pub fn model_description<M: Declared>() -> Result<String, String> {
    let decls = M::declarations();
    let fresh = M::instantiate(None);
    let model = M::MODEL;
    let mut s = String::new();
    // Writing to a String cannot fail: the `let _ =` below discard `Ok(())`.
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{PLACEHOLDER_GUID}""#,
        model.identifier
    );
    write_about(&mut s, &model);
    let _ = writeln!(
        s,
        r#"  variableNamingConvention="flat" numberOfEventIndicators="0">"#
    );
    let _ = writeln!(
        s,
        concat!(
            r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true""#,
            r#" canGetAndSetFMUstate="true" canSerializeFMUstate="true""#,
            r#" canNotUseMemoryManagementFunctions="true" needsExecutionTool="false""#,
            r#" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false""#,
            r#" providesDirectionalDerivative="false"/>"#
        ),
        model.identifier
    );
    write_common(&mut s, &model, decls, false)?;
    let _ = writeln!(s, "  <ModelVariables>");
    for (i, d) in decls.iter().enumerate() {
        write_variable(&mut s, i + 1, d, &fresh)?;
    }
    let _ = writeln!(s, "  </ModelVariables>");
    write_structure(&mut s, decls)?;
    let _ = writeln!(s, "</fmiModelDescription>");

    let md = parse(&s).map_err(|e| format!("{}: {e}", model.identifier))?;
    let problems = validate(&md);
    if !problems.is_empty() {
        return Err(format!(
            "{}: the declarations give {} problem(s):\n  - {}",
            model.identifier,
            problems.len(),
            problems.join("\n  - ")
        ));
    }
    set_guid_in_xml(&s, &interface_guid(&md))
}

/// The committed description at `path` must be what `M` declares; with [`WRITE_ENV`] set it
/// is rewritten instead. `Err` says what differs and how to rewrite it.
pub fn check_committed<M: Declared>(path: &Path) -> Result<(), String> {
    compare_committed(path, &model_description::<M>()?, M::MODEL.identifier)
}

/// `fresh` against the committed file at `path` (or written there with [`WRITE_ENV`] set).
pub(crate) fn compare_committed(path: &Path, fresh: &str, identifier: &str) -> Result<(), String> {
    if std::env::var_os(WRITE_ENV).is_some() {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        return std::fs::write(path, fresh).map_err(|e| format!("{}: {e}", path.display()));
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    if committed == fresh {
        return Ok(());
    }
    let first = committed
        .lines()
        .zip(fresh.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(committed.lines().count().min(fresh.lines().count()));
    Err(format!(
        "{} is not what the declarations of {} generate (first difference at line {}:\n  \
         committed: {}\n  generated: {})\nrewrite it with: {WRITE_COMMAND}",
        path.display(),
        identifier,
        first + 1,
        committed.lines().nth(first).unwrap_or("(end of file)"),
        fresh.lines().nth(first).unwrap_or("(end of file)"),
    ))
}

/// The project that writes the descriptions: `generationTool` is its name and version.
pub const GENERATION_TOOL: &str = "mixing-adaptive";

/// The root element's description, author, version, copyright, license and generationTool
/// (both standards), the last five from the workspace's Cargo metadata.
pub(crate) fn write_about(s: &mut String, model: &declare::ModelInfo) {
    let authors = env!("CARGO_PKG_AUTHORS").replace(':', ", ");
    let version = env!("CARGO_PKG_VERSION");
    let _ = writeln!(s, r#"  description="{}""#, escape(&model.description()));
    let _ = writeln!(s, r#"  author="{}" version="{version}""#, escape(&authors));
    let _ = writeln!(
        s,
        r#"  copyright="Copyright {}" license="{}""#,
        escape(&authors),
        escape(env!("CARGO_PKG_LICENSE"))
    );
    let _ = writeln!(s, r#"  generationTool="{GENERATION_TOOL} {version}""#);
}

/// UnitDefinitions, LogCategories and DefaultExperiment: the same elements in FMI 2.0 and 3.0;
/// with `types` (FMI 3.0) the TypeDefinitions of the units too.
pub(crate) fn write_common(
    s: &mut String,
    model: &declare::ModelInfo,
    decls: &[Declaration],
    types: bool,
) -> Result<(), String> {
    write_units_to(s, decls, types)?;
    let _ = writeln!(s, "  <LogCategories>");
    for c in Category::ALL {
        let _ = writeln!(
            s,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name().to_string_lossy(),
            escape(c.description())
        );
    }
    let _ = writeln!(s, "  </LogCategories>");
    let [start, stop, step] = model.default_experiment;
    let _ = writeln!(
        s,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        bound(start),
        bound(stop),
        bound(step)
    );
    Ok(())
}

/// The UnitDefinitions of the units `decls` use (the same element in FMI 2.0 and 3.0); with
/// `types`, the FMI 3.0 TypeDefinitions after it: one `Float64Type` per unit, named by its
/// quantity, which the variables of that unit declare as their `declaredType`.
fn write_units_to(s: &mut String, decls: &[Declaration], types: bool) -> Result<(), String> {
    let used = units::used(decls)?;
    if used.is_empty() {
        return Ok(());
    }
    let _ = writeln!(s, "  <UnitDefinitions>");
    for u in &used {
        let exps: Vec<String> = u
            .base
            .iter()
            .map(|(b, e)| format!(r#"{b}="{e}""#))
            .collect();
        let _ = writeln!(
            s,
            r#"    <Unit name="{}"><BaseUnit {}/></Unit>"#,
            escape(u.name),
            exps.join(" ")
        );
    }
    let _ = writeln!(s, "  </UnitDefinitions>");
    if types {
        let _ = writeln!(s, "  <TypeDefinitions>");
        for u in &used {
            let _ = writeln!(
                s,
                r#"    <Float64Type name="{q}" quantity="{q}" unit="{}"/>"#,
                escape(u.name),
                q = u.quantity
            );
        }
        let _ = writeln!(s, "  </TypeDefinitions>");
    }
    Ok(())
}

fn write_variable<M: Declared>(
    s: &mut String,
    index: usize,
    d: &Declaration,
    fresh: &M,
) -> Result<(), String> {
    let v = &d.info;
    let mut head = format!(
        r#"    <!-- {index} --><ScalarVariable name="{}" valueReference="{}""#,
        escape(v.name),
        v.vr
    );
    let description = d.description();
    if !description.is_empty() {
        let _ = write!(head, r#" description="{}""#, escape(&description));
    }
    let _ = write!(
        head,
        r#" causality="{}" variability="{}""#,
        v.causality.as_str(),
        v.variability.as_str()
    );
    if let Some(i) = d.initial {
        let _ = write!(head, r#" initial="{}""#, i.as_str());
    }
    let _ = writeln!(s, "{head}>");
    let mut attrs = String::new();
    match d.bounds {
        Bounds::None => {}
        Bounds::Real { min, max } => {
            let _ = write!(attrs, r#" min="{}" max="{}""#, bound(min), bound(max));
        }
        Bounds::Integer { min, max } => {
            let _ = write!(attrs, r#" min="{min}" max="{max}""#);
        }
    }
    if let Some(u) = d.unit {
        let _ = write!(attrs, r#" unit="{}""#, escape(u));
    }
    let has_start = v.causality == Causality::Input
        || matches!(d.initial, Some(Initial::Exact | Initial::Approx));
    if has_start {
        let start = declare::value_of(fresh, d)
            .map_err(|e| format!("variable '{}': no start value: {e}", v.name))?;
        let text = match start {
            Value::Real(x) => repr(x),
            other => other.to_string(),
        };
        let _ = write!(attrs, r#" start="{text}""#);
    }
    let _ = writeln!(s, "      <{}{attrs}/>", v.ty.as_str());
    let _ = writeln!(s, "    </ScalarVariable>");
    Ok(())
}

fn write_structure(s: &mut String, decls: &[Declaration]) -> Result<(), String> {
    let indices = |f: &dyn Fn(&Declaration) -> bool| -> Vec<usize> {
        (1..=decls.len()).filter(|&i| f(&decls[i - 1])).collect()
    };
    let outputs = indices(&|d| d.info.causality == Causality::Output);
    let initial = indices(&|d| match d.info.causality {
        Causality::Output => matches!(d.initial, Some(Initial::Approx | Initial::Calculated)),
        Causality::CalculatedParameter => true,
        _ => false,
    });
    let _ = writeln!(s, "  <ModelStructure>");
    if !outputs.is_empty() {
        // The outputs after a step are computed from the state: no input feeds through.
        let _ = writeln!(s, "    <Outputs>");
        for i in outputs {
            let _ = writeln!(s, r#"      <Unknown index="{i}" dependencies=""/>"#);
        }
        let _ = writeln!(s, "    </Outputs>");
    }
    if !initial.is_empty() {
        let _ = writeln!(s, "    <InitialUnknowns>");
        for i in initial {
            let d = &decls[i - 1];
            match d.initial_dependencies {
                None => {
                    let _ = writeln!(s, r#"      <Unknown index="{i}"/>"#);
                }
                Some(vrs) => {
                    let mut deps = vrs
                        .iter()
                        .map(|&vr| known_index(decls, vr, d.info.name))
                        .collect::<Result<Vec<_>, _>>()?;
                    deps.sort_unstable();
                    deps.dedup();
                    let deps: Vec<String> = deps.iter().map(usize::to_string).collect();
                    let _ = writeln!(
                        s,
                        r#"      <Unknown index="{i}" dependencies="{}"/>"#,
                        deps.join(" ")
                    );
                }
            }
        }
        let _ = writeln!(s, "    </InitialUnknowns>");
    }
    let _ = writeln!(s, "  </ModelStructure>");
    Ok(())
}

/// The index of the input or parameter with value reference `vr` (the dependency of `of`).
fn known_index(decls: &[Declaration], vr: u32, of: &str) -> Result<usize, String> {
    let found: Vec<usize> = (1..=decls.len())
        .filter(|&i| decls[i - 1].is_known() && decls[i - 1].info.vr == vr)
        .collect();
    match found.as_slice() {
        [i] => Ok(*i),
        [] => Err(format!(
            "'{of}' depends on value reference {vr}, which is no input or parameter"
        )),
        _ => Err(format!(
            "'{of}' depends on value reference {vr}, which several inputs or parameters share"
        )),
    }
}

pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// A start value: the shortest text that reads back as `x`, in Python's `repr` style
/// (`0.0`, `1000000000.0`, `1e-05`), as the descriptions have always been written.
pub(crate) fn repr(x: f64) -> String {
    if x == 0.0 || (1e-4..1e16).contains(&x.abs()) {
        let t = format!("{x}");
        if t.contains('.') {
            t
        } else {
            format!("{t}.0")
        }
    } else if x.is_finite() {
        let t = format!("{x:e}");
        let (mantissa, exp) = t.split_once('e').unwrap_or((&t, "0"));
        let exp: i32 = exp.parse().unwrap_or(0);
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exp.abs())
    } else {
        format!("{x}")
    }
}

/// A min, max or experiment time: integral values without a fraction (`-10000`), others as
/// [`repr`].
pub(crate) fn bound(x: f64) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e17 {
        format!("{}", x as i64)
    } else {
        repr(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_as_before() {
        for (x, want) in [
            (0.0, "0.0"),
            (0.0286125, "0.0286125"),
            (1e9, "1000000000.0"),
            (1e-5, "1e-05"),
            (0.0005, "0.0005"),
            (-0.5, "-0.5"),
            (1e16, "1e+16"),
            (2200.0, "2200.0"),
        ] {
            assert_eq!(repr(x), want);
            assert_eq!(repr(x).parse::<f64>().unwrap(), x);
        }
        for (x, want) in [
            (-1e4, "-10000"),
            (1e12, "1000000000000"),
            (1e-6, "1e-06"),
            (1e-9, "1e-09"),
            (0.001, "0.001"),
            (93.0, "93"),
        ] {
            assert_eq!(bound(x), want);
        }
    }

    #[test]
    fn attribute_text_is_escaped() {
        assert_eq!(escape(r#"a < b & "c""#), "a &lt; b &amp; &quot;c&quot;");
    }
}
