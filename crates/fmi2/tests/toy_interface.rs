//! The toy's XML is valid and its checked-in generated interface is up to date.
//! `UPDATE_GOLDEN=1 cargo test -p fmi2 --test toy_interface` rewrites it.

mod common;

const XML: &str = include_str!("toy/modelDescription.xml");
const GENERATED: &str = include_str!("toy/interface.rs");

#[test]
fn toy_description_is_valid_and_guid_matches() {
    let md = fmi2_description::parse(XML).unwrap();
    assert_eq!(fmi2_description::validate(&md), Vec::<String>::new());
    assert_eq!(md.guid, fmi2_description::interface_guid(&md));
    assert_eq!(common::toy::GUID, md.guid);
}

#[test]
fn generated_interface_is_current() {
    let md = fmi2_description::parse(XML).unwrap();
    let fresh = fmi2_description::generate_rust(&md);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/toy/interface.rs");
        std::fs::write(path, &fresh).unwrap();
        return;
    }
    assert_eq!(
        GENERATED, fresh,
        "run with UPDATE_GOLDEN=1 to refresh tests/toy/interface.rs"
    );
}

#[test]
fn generated_table_is_sorted_and_typed() {
    use fmi2::{Causality, Start, VarType, Variability};
    let v = common::toy::VARIABLES;
    assert!(fmi2::variables::check_sorted(v).is_ok());
    assert_eq!(v.len(), 9);
    assert_eq!(v[0].name, "gain");
    assert_eq!(
        (v[0].ty, v[0].causality, v[0].variability),
        (VarType::Real, Causality::Parameter, Variability::Fixed)
    );
    assert_eq!(v[0].start, Start::Real(2.0));
    let last = v.last().unwrap();
    assert_eq!(
        (last.name, last.ty, last.start),
        ("label", VarType::String, Start::String("toy"))
    );
    assert_eq!(common::toy::VR_PANIC_AT, 1);
    assert_eq!(common::toy::MODEL_IDENTIFIER, "toy");
}
