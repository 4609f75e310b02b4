//! The units a declaration may name: each with its SI base-unit exponents (the
//! `UnitDefinitions` of both standards) and its quantity, which names the FMI 3.0
//! `Float64Type` a variable of that unit declares as its `declaredType`.

use fmi2::declare::Declaration;

/// One unit of the table.
pub(crate) struct Unit {
    pub name: &'static str,
    /// The physical quantity: the FMI 3.0 type's `name` and `quantity`.
    pub quantity: &'static str,
    /// FMI `BaseUnit` exponents.
    pub base: &'static [(&'static str, i32)],
}

const fn unit(
    name: &'static str,
    quantity: &'static str,
    base: &'static [(&'static str, i32)],
) -> Unit {
    Unit {
        name,
        quantity,
        base,
    }
}

/// Every unit a variable may declare, in the order the descriptions list them.
const UNITS: &[Unit] = &[
    unit("m", "Length", &[("m", 1)]),
    unit("m/s", "Velocity", &[("m", 1), ("s", -1)]),
    unit("m/s2", "Acceleration", &[("m", 1), ("s", -2)]),
    unit("rad", "Angle", &[("rad", 1)]),
    unit("rad/s", "AngularVelocity", &[("rad", 1), ("s", -1)]),
    unit("s", "Time", &[("s", 1)]),
    unit("kg", "Mass", &[("kg", 1)]),
    unit("kg.m2", "MomentOfInertia", &[("kg", 1), ("m", 2)]),
    unit("N", "Force", &[("kg", 1), ("m", 1), ("s", -2)]),
    unit("m/N", "Compliance", &[("kg", -1), ("s", 2)]),
    unit("1/s", "Frequency", &[("s", -1)]),
    unit(
        "1/kg.m2",
        "InverseMomentOfInertia",
        &[("kg", -1), ("m", -2)],
    ),
];

/// The units `decls` use, in table order; `Err` names a declaration whose unit is not in the
/// table.
pub(crate) fn used(decls: &[Declaration]) -> Result<Vec<&'static Unit>, String> {
    if let Some(d) = decls
        .iter()
        .find(|d| d.unit.is_some_and(|u| of(u).is_none()))
    {
        return Err(format!(
            "variable '{}': unit '{}' is not in the unit table of fmi2-description (units.rs)",
            d.info.name,
            d.unit.unwrap_or("")
        ));
    }
    Ok(UNITS
        .iter()
        .filter(|u| decls.iter().any(|d| d.unit == Some(u.name)))
        .collect())
}

/// The table's entry of unit `name`.
pub(crate) fn of(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_quantities_are_unique() {
        for (i, a) in UNITS.iter().enumerate() {
            for b in &UNITS[i + 1..] {
                assert_ne!(a.name, b.name);
                assert_ne!(a.quantity, b.quantity);
            }
        }
    }
}
