//! The FMI 3.0 `modelDescription.xml`, written from the same declarations as the 2.0 one: Real
//! is Float64, Integer Int32, and a declared array is the 2.0 scalars `k_v[1]`…`k_v[7]` or, in
//! a build that presents arrays (`fmi3_arrays` of `fmi2::declare!`), the 3.0 array `k_v` with
//! `<Dimension start="7"/>`. Value references, ranges, start values and log categories are the
//! 2.0 description's; each unit is a `Float64Type` of its quantity that the variables reference
//! by `declaredType`. The GUID is the 3.0 `instantiationToken` (one interface hash for one set
//! of declarations). Adding a variable stays one declaration.

use std::fmt::Write;
use std::path::Path;

use fmi2::declare::{self, Bounds, Declaration, Declared, Value};
use fmi2::fmi3::{type_name, TIME};
use fmi2::{Causality, Initial, Variable3};

use crate::write::{bound, compare_committed, escape, repr, write_about, write_common};
use crate::{model_description, parse, units};

/// The FMI 3.0 model description of `M`.
pub fn model_description3<M: Declared>() -> Result<String, String> {
    let model = M::MODEL;
    let variables = M::variables3().map_err(|e| format!("{}: {e}", model.identifier))?;
    // The token is the 2.0 description's GUID: the same interface, hashed once.
    let v2 = model_description::<M>()?;
    let guid = parse(&v2)
        .map_err(|e| format!("{}: {e}", model.identifier))?
        .guid;
    let decls = M::declarations();
    let fresh = M::instantiate(None);
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{guid}""#,
        model.identifier
    );
    write_about(&mut s, &model);
    // Elements of arrays presented as scalars carry the structured convention's `name[n]`.
    let convention = if variables.iter().any(|v| v.name.contains('[')) {
        "structured"
    } else {
        "flat"
    };
    let _ = writeln!(s, r#"  variableNamingConvention="{convention}">"#);
    let _ = writeln!(
        s,
        concat!(
            r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true""#,
            r#" canGetAndSetFMUState="true" canSerializeFMUState="true""#,
            r#" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false""#,
            r#" providesDirectionalDerivatives="false" providesAdjointDerivatives="false""#,
            r#" providesPerElementDependencies="false" hasEventMode="false""#,
            r#" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false""#,
            r#" providesEvaluateDiscreteStates="false"/>"#
        ),
        model.identifier
    );
    write_common(&mut s, &model, decls, true)?;
    let _ = writeln!(s, "  <ModelVariables>");
    let _ = writeln!(
        s,
        r#"    <Float64 name="{}" valueReference="{}" description="{}" causality="independent" variability="continuous"/>"#,
        TIME.name, TIME.vr, TIME.doc
    );
    // In declaration order: each 3.0 variable where its first element is declared.
    let mut order = Vec::new();
    for d in decls {
        if let Some(v) = variables
            .iter()
            .find(|v| v.elements.first() == Some(&d.info.vr))
        {
            write_variable(&mut s, v, d, decls, &fresh)?;
            order.push((v, d));
        }
    }
    let _ = writeln!(s, "  </ModelVariables>");
    let _ = writeln!(s, "  <ModelStructure>");
    for (v, d) in &order {
        if d.info.causality == Causality::Output {
            // The outputs after a step are computed from the state: no input feeds through.
            let _ = writeln!(
                s,
                r#"    <Output valueReference="{}" dependencies=""/>"#,
                v.vr
            );
        }
    }
    for (v, _) in &order {
        if !v.initial_unknown {
            continue;
        }
        match v.initial_dependencies {
            None => {
                let _ = writeln!(s, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
            }
            Some(deps) => {
                let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
                let kinds = vec!["dependent"; deps.len()];
                let _ = writeln!(
                    s,
                    r#"    <InitialUnknown valueReference="{}" dependencies="{}" dependenciesKind="{}"/>"#,
                    v.vr,
                    deps.join(" "),
                    kinds.join(" ")
                );
            }
        }
    }
    let _ = writeln!(s, "  </ModelStructure>");
    let _ = writeln!(s, "</fmiModelDescription>");
    Ok(s)
}

fn write_variable<M: Declared>(
    s: &mut String,
    v: &Variable3,
    d: &Declaration,
    decls: &[Declaration],
    fresh: &M,
) -> Result<(), String> {
    let info = &d.info;
    let mut attrs = format!(
        r#"    <{} name="{}" valueReference="{}""#,
        type_name(v.ty),
        escape(v.name),
        v.vr
    );
    if !v.doc.is_empty() {
        let _ = write!(attrs, r#" description="{}""#, escape(v.doc));
    }
    let _ = write!(
        attrs,
        r#" causality="{}" variability="{}""#,
        info.causality.as_str(),
        info.variability.as_str()
    );
    if let Some(i) = d.initial {
        let _ = write!(attrs, r#" initial="{}""#, i.as_str());
    }
    // The unit through its type, as importers whose schemas know no `unit` on a variable read it.
    if let Some(u) = d.unit.and_then(units::of) {
        let _ = write!(attrs, r#" declaredType="{}""#, u.quantity);
    }
    match d.bounds {
        Bounds::None => {}
        Bounds::Real { min, max } => {
            let _ = write!(attrs, r#" min="{}" max="{}""#, bound(min), bound(max));
        }
        Bounds::Integer { min, max } => {
            let _ = write!(attrs, r#" min="{min}" max="{max}""#);
        }
    }
    let has_start = info.causality == Causality::Input
        || matches!(d.initial, Some(Initial::Exact | Initial::Approx));
    if has_start {
        let mut starts = Vec::new();
        for &e in v.elements {
            let element = decls
                .iter()
                .find(|x| x.info.vr == e && x.info.ty == v.ty)
                .ok_or_else(|| format!("'{}': element {e} is not declared", v.name))?;
            let value = declare::value_of(fresh, element).map_err(|err| {
                format!("variable '{}': no start value: {err}", element.info.name)
            })?;
            starts.push(match value {
                Value::Real(x) => repr(x),
                other => other.to_string(),
            });
        }
        let _ = write!(attrs, r#" start="{}""#, starts.join(" "));
    }
    match v.dimension {
        None => {
            let _ = writeln!(s, "{attrs}/>");
        }
        Some(n) => {
            let _ = writeln!(s, "{attrs}>");
            let _ = writeln!(s, r#"      <Dimension start="{n}"/>"#);
            let _ = writeln!(s, "    </{}>", type_name(v.ty));
        }
    }
    Ok(())
}

/// The committed 3.0 description at `path` must be what `M` declares; with [`crate::WRITE_ENV`] set
/// it is rewritten instead.
pub fn check_committed3<M: Declared>(path: &Path) -> Result<(), String> {
    compare_committed(path, &model_description3::<M>()?, M::MODEL.identifier)
}
