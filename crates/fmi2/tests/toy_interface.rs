//! The toy's declarations give a sorted, typed table and an index into it.

mod common;

#[test]
fn declared_table_is_sorted_and_typed() {
    use fmi2::{Causality, VarType, Variability};
    let v = common::toy::VARIABLES;
    assert!(fmi2::variables::check_sorted(v).is_ok());
    assert_eq!(v.len(), 9);
    assert_eq!(v[0].name, "gain");
    assert_eq!(
        (v[0].ty, v[0].causality, v[0].variability),
        (VarType::Real, Causality::Parameter, Variability::Fixed)
    );
    let last = v.last().unwrap();
    assert_eq!((last.name, last.ty), ("label", VarType::String));
    assert_eq!(common::toy::VR_PANIC_AT, 1);
    assert_eq!(common::toy::MODEL_IDENTIFIER, "toy");
    for (i, var) in v.iter().enumerate() {
        assert_eq!(
            common::toy::variable_index(var.ty, var.vr),
            Some(i),
            "{}",
            var.name
        );
    }
    assert_eq!(common::toy::variable_index(VarType::Boolean, 1), None);
}
