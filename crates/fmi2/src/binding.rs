//! Small helpers for binding crates that check values by hand: value checks that name the
//! variable (bindings that declare their variables with [`crate::declare!`] get theirs from the
//! declarations).

use crate::model::ModelError;
use crate::number::Compact;

/// The variables of a model, for naming one in a message (looked up only when there is an error,
/// so the checks below cost nothing on the normal path).
pub type Table = &'static [crate::VariableInfo];

/// `shown` is the refused value; doubles come as [`Compact`] so that 1e300 reads as such.
fn refuse(table: Table, vr: u32, shown: impl std::fmt::Display, rule: &str) -> ModelError {
    ModelError::new(format!("{} = {shown}: {rule}", name_of(table, vr)))
}

/// An input or parameter must be a finite number.
pub fn finite(table: Table, vr: u32, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(refuse(table, vr, Compact(v), "must be a finite number"))
    }
}

/// A parameter that must be finite and > 0 (inertias, masses, periods...).
pub fn positive(table: Table, vr: u32, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(refuse(table, vr, Compact(v), "must be a finite number > 0"))
    }
}

/// A parameter that must be finite and ≥ 0 (weights, drag, noise levels...).
pub fn non_negative(table: Table, vr: u32, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(refuse(table, vr, Compact(v), "must be a finite number ≥ 0"))
    }
}

/// An integer parameter restricted to `lo..=hi`.
pub fn in_range(table: Table, vr: u32, v: i32, lo: i32, hi: i32) -> Result<i32, ModelError> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(refuse(table, vr, v, &format!("must be in {lo}..={hi}")))
    }
}

/// Name of a variable from the generated table (for messages).
pub fn name_of(table: Table, vr: u32) -> &'static str {
    table
        .iter()
        .find(|v| v.vr == vr)
        .map(|v| v.name)
        .unwrap_or("?")
}
