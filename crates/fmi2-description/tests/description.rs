//! Parsing, validation and GUID on a small but complete description.

use fmi2_description::*;

const GOOD: &str = include_str!("data/good.xml");

fn good() -> ModelDescription {
    parse(GOOD).expect("good.xml parses")
}

/// Apply a textual edit to good.xml, parse, and return the problems.
fn problems_after(from: &str, to: &str) -> Vec<String> {
    assert!(GOOD.contains(from), "fixture does not contain {from:?}");
    let xml = GOOD.replacen(from, to, 1);
    validate(&parse(&xml).expect("edited xml parses"))
}

fn assert_problem(problems: &[String], needle: &str) {
    assert!(
        problems.iter().any(|p| p.contains(needle)),
        "expected a problem containing {needle:?}, got {problems:#?}"
    );
}

#[test]
fn parses_all_parts() {
    let md = good();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "Toy");
    assert_eq!(md.generation_tool.as_deref(), Some("hand"));
    assert_eq!(md.variable_naming_convention.as_deref(), Some("structured"));
    assert_eq!(md.number_of_event_indicators, Some(0));
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "toy");
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
    assert!(cs.can_not_use_memory_management_functions);
    assert!(!cs.needs_execution_tool && !cs.provides_directional_derivative);
    assert_eq!(md.unit_definitions.as_ref().unwrap().units.len(), 2);
    assert_eq!(md.log_categories.as_ref().unwrap().categories.len(), 6);
    let de = md.default_experiment.as_ref().unwrap();
    assert_eq!(
        (de.start_time, de.stop_time, de.step_size),
        (Some(0.0), Some(10.0), Some(0.01))
    );
    let v = &md.model_variables.variables;
    assert_eq!(v.len(), 7);
    assert_eq!(v[0].name, "gain");
    assert_eq!(v[0].causality, Causality::Parameter);
    assert_eq!(v[0].variability, Variability::Fixed);
    assert_eq!(v[0].real.as_ref().unwrap().min, Some(0.0));
    assert_eq!(v[0].start(), Some(StartValue::Real(2.0)));
    assert_eq!(
        v[1].variability,
        Variability::Continuous,
        "default variability"
    );
    assert_eq!(v[2].effective_initial(), Some(Initial::Calculated));
    assert_eq!(v[2].real.as_ref().unwrap().unit.as_deref(), Some("m"));
    assert_eq!(v[4].var_type(), Some(VarType::Integer));
    assert_eq!(v[5].start(), Some(StartValue::Boolean(true)));
    let outs = md.model_structure.outputs.as_ref().unwrap();
    assert_eq!(outs.unknowns[0].dependency_indices(), Some(Ok(vec![2])));
    // An empty attribute is "no dependencies", not "absent".
    assert_eq!(outs.unknowns[1].dependency_indices(), Some(Ok(vec![])));
}

#[test]
fn good_description_has_no_problems() {
    assert_eq!(validate(&good()), Vec::<String>::new());
}

#[test]
fn parse_error_is_reported() {
    assert!(parse("<fmiModelDescription fmiVersion=\"2.0\">").is_err());
    assert!(parse(&GOOD.replace("valueReference=\"0\"", "valueReference=\"x\"")).is_err());
}

#[test]
fn duplicate_names_and_vrs() {
    let p = problems_after("name=\"u\"", "name=\"gain\"");
    assert_problem(&p, "duplicate variable name 'gain'");
    let p = problems_after(
        "name=\"u\" valueReference=\"1\"",
        "name=\"u\" valueReference=\"0\"",
    );
    assert_problem(
        &p,
        "value reference 0 of type Real used by both 'gain' and 'u'",
    );
    // Same VR on different types is fine (count, enabled and gain all use 0).
    assert!(!validate(&good())
        .iter()
        .any(|p| p.contains("value reference")));
}

#[test]
fn illegal_combinations_and_initials() {
    let p = problems_after(
        "causality=\"parameter\" variability=\"fixed\" description=\"gain k\"",
        "causality=\"parameter\" variability=\"continuous\"",
    );
    assert_problem(
        &p,
        "'gain': parameter/continuous is not a legal combination",
    );
    let p = problems_after(
        "causality=\"input\"",
        "causality=\"input\" initial=\"exact\"",
    );
    assert_problem(&p, "'u': initial=exact is not allowed for input/continuous");
    let p = problems_after("<Real start=\"0\" unit=\"m\"/>", "<Real unit=\"m\"/>");
    assert_problem(&p, "input 'u' has no start value");
    let p = problems_after("<Real unit=\"m\"/>", "<Real start=\"1\" unit=\"m\"/>");
    assert_problem(&p, "'y': initial=calculated must not have a start value");
    let p = problems_after("<Real start=\"0.5\"/>", "<Real/>");
    assert_problem(&p, "'beta_pitch[1]': initial=exact needs a start value");
    let p = problems_after(
        "variability=\"discrete\" initial=\"exact\"",
        "variability=\"continuous\" initial=\"exact\"",
    );
    assert_problem(&p, "'count': only Real variables can be continuous");
}

#[test]
fn undeclared_unit() {
    let p = problems_after("<Unit name=\"m\"><BaseUnit m=\"1\"/></Unit>", "");
    assert_problem(&p, "variable 'u' uses unit 'm' which is not declared");
    assert_problem(&p, "variable 'y' uses unit 'm' which is not declared");
}

#[test]
fn log_categories_must_match() {
    let p = problems_after(
        "<Category name=\"logAll\"/>",
        "<Category name=\"logVerbose\"/>",
    );
    assert_problem(&p, "log category 'logAll' is not declared");
    assert_problem(
        &p,
        "log category 'logVerbose' is declared but the fmi2 layer never logs it",
    );
}

#[test]
fn outputs_need_explicit_dependencies() {
    let p = problems_after(
        "<Unknown index=\"5\" dependencies=\"\"/>",
        "<Unknown index=\"5\"/>",
    );
    assert_problem(&p, "Unknown index=5 has no dependencies attribute");
    let p = problems_after("<Unknown index=\"5\" dependencies=\"\"/>", "");
    assert_problem(&p, "Outputs: missing indices [5]");
    let p = problems_after(
        "<Unknown index=\"3\" dependencies=\"2\"/>",
        "<Unknown index=\"3\" dependencies=\"2\"/><Unknown index=\"4\" dependencies=\"\"/>",
    );
    assert_problem(&p, "Outputs: indices [4] must not be listed");
    let p = problems_after(
        "<Unknown index=\"3\" dependencies=\"2\"/>",
        "<Unknown index=\"3\" dependencies=\"1\"/>",
    );
    assert_problem(&p, "dependency 1 ('gain') is not an input");
}

#[test]
fn initial_unknowns_exact_and_sorted() {
    let p = problems_after("<Unknown index=\"7\" dependencies=\"1\"/>", "");
    assert_problem(&p, "InitialUnknowns: missing indices [7]");
    let p = problems_after(
        "<Unknown index=\"3\" dependencies=\"1 2\"/>\n      <Unknown index=\"7\" dependencies=\"1\"/>",
        "<Unknown index=\"7\" dependencies=\"1\"/>\n      <Unknown index=\"3\" dependencies=\"1 2\"/>",
    );
    assert_problem(&p, "InitialUnknowns: indices [7, 3] are not sorted");
    // count has initial=exact: it must not be an initial unknown.
    let p = problems_after(
        "<Unknown index=\"7\" dependencies=\"1\"/>",
        "<Unknown index=\"5\"/><Unknown index=\"7\" dependencies=\"1\"/>",
    );
    assert_problem(&p, "InitialUnknowns: indices [5] must not be listed");
}

#[test]
fn unsupported_capabilities_are_problems() {
    let p = problems_after(
        "providesDirectionalDerivative=\"false\"",
        "providesDirectionalDerivative=\"true\"",
    );
    assert_problem(&p, "providesDirectionalDerivative=true");
    let p = problems_after(
        "canInterpolateInputs=\"false\"",
        "canInterpolateInputs=\"true\"",
    );
    assert_problem(&p, "canInterpolateInputs=true");
    let p = problems_after("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
    assert_problem(&p, "fmiVersion is '3.0'");
}

#[test]
fn interface_guid_is_stable_and_sensitive() {
    let md = good();
    let g = interface_guid(&md);
    assert_eq!(g, interface_guid(&md));
    assert_eq!(g, interface_guid(&good()));
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_eq!(&g[15..16], "5", "UUID version 5: {g}");
    // The fixture carries its own interface GUID.
    assert_eq!(md.guid, g);

    let changed =
        |from: &str, to: &str| interface_guid(&parse(&GOOD.replacen(from, to, 1)).unwrap());
    // Ignored: the guid attribute itself, descriptions, start values.
    assert_eq!(
        changed(&md.guid, "{11111111-1111-1111-1111-111111111111}"),
        g
    );
    assert_eq!(
        changed("description=\"gain k\"", "description=\"another text\""),
        g
    );
    assert_eq!(
        changed(
            "<Real start=\"2.0\" min=\"0\"/>",
            "<Real start=\"3.0\" min=\"0\"/>"
        ),
        g
    );
    // Interface changes: rename, retype, VR, causality, added variable, identifier.
    assert_ne!(changed("name=\"gain\"", "name=\"gain2\""), g);
    assert_ne!(
        changed("<Real start=\"2.0\" min=\"0\"/>", "<Integer start=\"2\"/>"),
        g
    );
    assert_ne!(
        changed(
            "name=\"u\" valueReference=\"1\"",
            "name=\"u\" valueReference=\"9\""
        ),
        g
    );
    assert_ne!(
        changed("variability=\"tunable\"", "variability=\"fixed\""),
        g
    );
    assert_ne!(
        changed("modelIdentifier=\"toy\"", "modelIdentifier=\"toy2\""),
        g
    );
    assert_ne!(
        changed(
            "</ModelVariables>",
            "<ScalarVariable name=\"z\" valueReference=\"9\" causality=\"local\"><Real/></ScalarVariable></ModelVariables>"
        ),
        g
    );
}

#[test]
fn set_guid_rewrites_only_the_attribute() {
    let new = "{22222222-2222-2222-2222-222222222222}";
    let out = set_guid_in_xml(GOOD, new).unwrap();
    assert_eq!(parse(&out).unwrap().guid, new);
    assert_eq!(out.len(), GOOD.len());
    assert_eq!(out.replace(new, &good().guid), GOOD);
    // Single quotes and an attribute named e.g. "xguid" are handled.
    let xml = "<fmiModelDescription xguid=\"a\"\n guid = 'old' fmiVersion=\"2.0\">";
    assert_eq!(
        set_guid_in_xml(xml, "N").unwrap(),
        "<fmiModelDescription xguid=\"a\"\n guid = 'N' fmiVersion=\"2.0\">"
    );
    assert!(set_guid_in_xml("<fmiModelDescription fmiVersion=\"2.0\">", "N").is_err());
}
