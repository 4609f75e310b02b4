//! Checks of a parsed model description against the FMI 2.0 rules this project relies on
//! (names, value references, causality/variability/initial, units, log categories, model
//! structure). Every problem is reported, not just the first.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::model::{Causality, Initial, ModelDescription, ScalarVariable, Variability};
use crate::rules::{allowed_initials, combination_allowed, initial_str};
use crate::REQUIRED_LOG_CATEGORIES;

/// All problems found; empty means the description is usable with crate `fmi2`.
pub fn validate(md: &ModelDescription) -> Vec<String> {
    let mut p = Vec::new();
    check_root(md, &mut p);
    check_variables(md, &mut p);
    check_units(md, &mut p);
    check_log_categories(md, &mut p);
    check_model_structure(md, &mut p);
    p
}

fn check_root(md: &ModelDescription, p: &mut Vec<String>) {
    if md.fmi_version != "2.0" {
        p.push(format!(
            "fmiVersion is '{}', expected '2.0'",
            md.fmi_version
        ));
    }
    if md.model_exchange.is_some() {
        p.push("ModelExchange is declared but the fmi2 layer only does co-simulation".into());
    }
    let Some(cs) = &md.co_simulation else {
        p.push("no CoSimulation element".into());
        return;
    };
    let id = &cs.model_identifier;
    let valid_id = id
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !valid_id {
        p.push(format!("modelIdentifier '{id}' is not a C identifier"));
    }
    // Capabilities the layer does not implement must not be claimed: an importer relies on them.
    if cs.provides_directional_derivative {
        p.push("providesDirectionalDerivative=true but the fmi2 layer does not implement fmi2GetDirectionalDerivative".into());
    }
    if cs.can_interpolate_inputs {
        p.push("canInterpolateInputs=true but the fmi2 layer does not implement fmi2SetRealInputDerivatives".into());
    }
    if cs.max_output_derivative_order > 0 {
        p.push("maxOutputDerivativeOrder>0 but the fmi2 layer does not implement fmi2GetRealOutputDerivatives".into());
    }
    if cs.can_run_asynchronuously {
        p.push("canRunAsynchronuously=true but fmi2DoStep is synchronous".into());
    }
    if cs.needs_execution_tool {
        p.push("needsExecutionTool=true: the fmi2 layer needs no tool".into());
    }
}

fn check_variables(md: &ModelDescription, p: &mut Vec<String>) {
    let vars = &md.model_variables.variables;
    let mut names = HashSet::new();
    let mut vrs = HashMap::new();
    for v in vars {
        if !names.insert(v.name.as_str()) {
            p.push(format!("duplicate variable name '{}'", v.name));
        }
        let Some(ty) = v.var_type() else {
            p.push(format!(
                "variable '{}': needs exactly one of Real, Integer, Boolean, String (Enumeration is not supported)",
                v.name
            ));
            continue;
        };
        if let Some(other) = vrs.insert((ty, v.value_reference), v.name.as_str()) {
            p.push(format!(
                "value reference {} of type {} used by both '{}' and '{}'",
                v.value_reference,
                ty.as_str(),
                other,
                v.name
            ));
        }
        if v.variability == Variability::Continuous && ty != crate::model::VarType::Real {
            p.push(format!(
                "variable '{}': only Real variables can be continuous",
                v.name
            ));
        }
        check_combination(v, p);
    }
}

fn check_combination(v: &ScalarVariable, p: &mut Vec<String>) {
    let (c, var) = (v.causality, v.variability);
    let combo = format!("{}/{}", c.as_str(), var.as_str());
    if !combination_allowed(c, var) {
        p.push(format!(
            "variable '{}': {combo} is not a legal combination",
            v.name
        ));
        return;
    }
    let allowed = allowed_initials(c, var);
    if let Some(i) = v.initial {
        if !allowed.contains(&i) {
            p.push(format!(
                "variable '{}': initial={} is not allowed for {combo}",
                v.name,
                initial_str(Some(i))
            ));
        }
    }
    let has_start = v.start().is_some();
    match (c, v.effective_initial()) {
        (Causality::Input, _) => {
            if !has_start {
                p.push(format!("input '{}' has no start value", v.name));
            }
        }
        (Causality::Independent, _) => {
            if has_start {
                p.push(format!(
                    "independent variable '{}' must not have a start value",
                    v.name
                ));
            }
        }
        (_, Some(Initial::Calculated)) => {
            if has_start {
                p.push(format!(
                    "variable '{}': initial=calculated must not have a start value",
                    v.name
                ));
            }
        }
        (_, Some(Initial::Exact | Initial::Approx)) => {
            if !has_start {
                p.push(format!(
                    "variable '{}': initial={} needs a start value",
                    v.name,
                    initial_str(v.effective_initial())
                ));
            }
        }
        (_, None) => {}
    }
}

fn check_units(md: &ModelDescription, p: &mut Vec<String>) {
    let declared: HashSet<&str> = md
        .unit_definitions
        .iter()
        .flat_map(|u| u.units.iter().map(|u| u.name.as_str()))
        .collect();
    let mut used: Vec<(String, &str)> = Vec::new();
    for t in md.type_definitions.iter().flat_map(|t| &t.simple_types) {
        if let Some(r) = &t.real {
            for u in r.unit.iter().chain(&r.display_unit) {
                used.push((format!("type '{}'", t.name), u));
            }
        }
    }
    for v in &md.model_variables.variables {
        if let Some(r) = &v.real {
            for u in r.unit.iter().chain(&r.display_unit) {
                used.push((format!("variable '{}'", v.name), u));
            }
        }
    }
    for (who, u) in used {
        if !declared.contains(u) {
            p.push(format!(
                "{who} uses unit '{u}' which is not declared in UnitDefinitions"
            ));
        }
    }
}

fn check_log_categories(md: &ModelDescription, p: &mut Vec<String>) {
    let declared: BTreeSet<&str> = md
        .log_categories
        .iter()
        .flat_map(|l| l.categories.iter().map(|c| c.name.as_str()))
        .collect();
    let required: BTreeSet<&str> = REQUIRED_LOG_CATEGORIES.iter().copied().collect();
    for missing in required.difference(&declared) {
        p.push(format!(
            "log category '{missing}' is not declared in LogCategories"
        ));
    }
    for extra in declared.difference(&required) {
        p.push(format!(
            "log category '{extra}' is declared but the fmi2 layer never logs it"
        ));
    }
}

fn check_model_structure(md: &ModelDescription, p: &mut Vec<String>) {
    let vars = &md.model_variables.variables;
    let n = vars.len();
    let is =
        |c: Causality| -> Vec<usize> { (1..=n).filter(|&i| vars[i - 1].causality == c).collect() };

    let outputs = md.model_structure.outputs.clone().unwrap_or_default();
    check_list("Outputs", &outputs.indices(), &is(Causality::Output), p);
    for u in &outputs.unknowns {
        match u.dependency_indices() {
            None => p.push(format!(
                "Outputs: Unknown index={} has no dependencies attribute (write dependencies=\"\" if it depends on no input)",
                u.index
            )),
            Some(Err(e)) => p.push(format!("Outputs: Unknown index={}: {e}", u.index)),
            Some(Ok(deps)) => {
                for d in deps {
                    if d == 0 || d > n {
                        p.push(format!("Outputs: Unknown index={}: dependency {d} out of range", u.index));
                    } else if !matches!(vars[d - 1].causality, Causality::Input) {
                        p.push(format!(
                            "Outputs: Unknown index={}: dependency {d} ('{}') is not an input",
                            u.index,
                            vars[d - 1].name
                        ));
                    }
                }
            }
        }
    }

    let expected_initial: Vec<usize> = (1..=n)
        .filter(|&i| {
            let v = &vars[i - 1];
            let approx_or_calc = matches!(
                v.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            );
            match v.causality {
                Causality::Output => approx_or_calc,
                Causality::CalculatedParameter => true,
                _ => false,
            }
        })
        .collect();
    let initial = md
        .model_structure
        .initial_unknowns
        .clone()
        .unwrap_or_default();
    check_list("InitialUnknowns", &initial.indices(), &expected_initial, p);
    for u in &initial.unknowns {
        if let Some(Err(e)) = u.dependency_indices() {
            p.push(format!("InitialUnknowns: Unknown index={}: {e}", u.index));
        }
    }
    if let Some(d) = &md.model_structure.derivatives {
        if !d.unknowns.is_empty() {
            p.push("Derivatives listed but the model exposes no continuous states".into());
        }
    }
}

/// `got` must equal `expected` (already ascending) element for element.
fn check_list(what: &str, got: &[usize], expected: &[usize], p: &mut Vec<String>) {
    if !got.windows(2).all(|w| w[0] < w[1]) {
        p.push(format!(
            "{what}: indices {got:?} are not sorted ascending without repeats"
        ));
    }
    let g: BTreeSet<usize> = got.iter().copied().collect();
    let e: BTreeSet<usize> = expected.iter().copied().collect();
    let missing: Vec<_> = e.difference(&g).collect();
    let extra: Vec<_> = g.difference(&e).collect();
    if !missing.is_empty() {
        p.push(format!("{what}: missing indices {missing:?}"));
    }
    if !extra.is_empty() {
        p.push(format!("{what}: indices {extra:?} must not be listed"));
    }
}
