//! What a run records: the columns and, per component, the outputs read into each row.

use crate::Unit;
use fmi2_description::model::{Causality, VarType};

pub(crate) fn real_outputs(u: &Unit) -> Vec<(String, u32)> {
    u.md.model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type() == Some(VarType::Real))
        .map(|v| (v.name.clone(), v.value_reference))
        .collect()
}

/// Column names: an output's own name, or `component.name` where two components share it.
pub(crate) fn column_names(units: &[Unit], recorded: &[Vec<(String, u32)>]) -> Vec<String> {
    let mut columns = vec!["time".to_string()];
    for (u, outs) in units.iter().zip(recorded) {
        for (name, _) in outs {
            let shared = recorded
                .iter()
                .filter(|o| o.iter().any(|(n, _)| n == name))
                .count()
                > 1;
            columns.push(if shared {
                format!("{}.{name}", u.name)
            } else {
                name.clone()
            });
        }
    }
    columns
}

/// The recorded outputs of one component: Real and Boolean value references, the row
/// columns they go to, and scratch buffers (allocated once, before the loop).
pub(crate) struct Recording {
    pub(crate) real_vrs: Vec<u32>,
    pub(crate) real_cols: Vec<usize>,
    pub(crate) reals: Vec<f64>,
    pub(crate) bool_vrs: Vec<u32>,
    pub(crate) bool_cols: Vec<usize>,
    pub(crate) bools: Vec<i32>,
}

impl Recording {
    fn new() -> Self {
        Recording {
            real_vrs: Vec::new(),
            real_cols: Vec::new(),
            reals: Vec::new(),
            bool_vrs: Vec::new(),
            bool_cols: Vec::new(),
            bools: Vec::new(),
        }
    }

    fn add(&mut self, vr: u32, column: usize, boolean: bool) {
        if boolean {
            self.bool_vrs.push(vr);
            self.bool_cols.push(column);
            self.bools.push(0);
        } else {
            self.real_vrs.push(vr);
            self.real_cols.push(column);
            self.reals.push(0.0);
        }
    }

    pub(crate) fn record(&mut self, unit: &mut Unit, row: &mut [f64]) -> Result<(), String> {
        if !self.real_vrs.is_empty() {
            unit.get_reals(&self.real_vrs, &mut self.reals)?;
            for (c, v) in self.real_cols.iter().zip(&self.reals) {
                row[*c] = *v;
            }
        }
        if !self.bool_vrs.is_empty() {
            unit.get_booleans(&self.bool_vrs, &mut self.bools)?;
            for (c, b) in self.bool_cols.iter().zip(&self.bools) {
                row[*c] = if *b != 0 { 1.0 } else { 0.0 };
            }
        }
        Ok(())
    }
}

/// The output `name` (bare, or `component.name`) as (component, value reference, Boolean?).
pub(crate) fn find_output(units: &[Unit], name: &str) -> Result<(usize, u32, bool), String> {
    let qualified = name
        .split_once('.')
        .and_then(|(c, n)| units.iter().position(|u| u.name == c).map(|i| (i, n)));
    let candidates: Vec<(usize, &str)> = match qualified {
        Some(found) => vec![found],
        None => (0..units.len()).map(|i| (i, name)).collect(),
    };
    let mut found = Vec::new();
    for (i, n) in candidates {
        let v = units[i].md.model_variables.variables.iter().find(|v| {
            v.name == n
                && v.causality == Causality::Output
                && matches!(v.var_type(), Some(VarType::Real | VarType::Boolean))
        });
        if let Some(v) = v {
            found.push((i, v.value_reference, v.var_type() == Some(VarType::Boolean)));
        }
    }
    match found.as_slice() {
        [one] => Ok(*one),
        [] => Err(format!(
            "--record '{name}': no component has a Real or Boolean output of that name"
        )),
        _ => Err(format!(
            "--record '{name}': several components output it; name it as component.{name}"
        )),
    }
}

/// Column names and one [`Recording`] per component: every Real output, or the selection.
pub(crate) fn recordings(
    units: &[Unit],
    select: &[String],
) -> Result<(Vec<String>, Vec<Recording>), String> {
    let mut plans: Vec<Recording> = units.iter().map(|_| Recording::new()).collect();
    if select.is_empty() {
        let recorded: Vec<Vec<(String, u32)>> = units.iter().map(real_outputs).collect();
        let mut column = 1;
        for (plan, outs) in plans.iter_mut().zip(&recorded) {
            for (_, vr) in outs {
                plan.add(*vr, column, false);
                column += 1;
            }
        }
        return Ok((column_names(units, &recorded), plans));
    }
    let mut columns = vec!["time".to_string()];
    for name in select {
        let (i, vr, boolean) = find_output(units, name)?;
        plans[i].add(vr, columns.len(), boolean);
        columns.push(name.clone());
    }
    Ok((columns, plans))
}
