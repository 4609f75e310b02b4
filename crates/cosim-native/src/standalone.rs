//! One FMU on its own, driven by an [`InputTable`], as the FMI cross-check runs it.

use crate::recording::real_outputs;
use crate::Error;
use crate::{load, Case, InputTable, Run};
use fmi2_description::model::{Causality, VarType};
use std::path::Path;

/// Values (rows times columns) a standalone run holds in memory: 8 bytes each, 800 MB in all.
pub const STANDALONE_CELLS: usize = 100_000_000;

/// The number of steps from 0 to `stop` at `h`, and the tolerance on times: refused unless
/// `stop` is finite, positive and a whole number of steps (the rows end at the stop time).
pub(crate) fn standalone_steps(stop: f64, h: f64) -> Result<(usize, f64), String> {
    if !(stop.is_finite() && stop > 0.0) {
        return Err(format!("stop time must be positive, got {stop}"));
    }
    let tolerance = 1e-9 * h;
    let steps = (stop / h).round();
    if (steps * h - stop).abs() > 1e-9 * stop.max(h) {
        return Err(format!(
            "stop time {stop} s is not a whole number of steps of {h} s"
        ));
    }
    if steps >= STANDALONE_CELLS as f64 {
        return Err(format!(
            "{steps} steps are more than a standalone run records ({STANDALONE_CELLS} values)"
        ));
    }
    Ok((steps as usize, tolerance))
}

/// One FMU on its own, as the FMI cross-check runs it: inputs from `inputs` (held over each
/// step), outputs recorded after initialisation (row 0, at the start time) and after every
/// step (row k at t_k = k·h): the rows fmpy's simulate_fmu gives for the same inputs.
pub fn run_standalone(fmu: &Path, inputs: &InputTable, case: &Case) -> Result<Run, Error> {
    if !(case.step.is_finite() && case.step > 0.0) {
        return Err(format!("communication step must be positive, got {}", case.step).into());
    }
    if !case.overrides.is_empty() {
        return Err(
            "parameter overrides are for SSP runs; a standalone run uses start values".into(),
        );
    }
    if !case.record.is_empty() {
        return Err("--record is for SSP runs; a standalone run records every Real output".into());
    }
    let h = case.step;
    let stop = case.stop_time.ok_or("a standalone run needs a stop time")?;
    let (steps, tolerance) = standalone_steps(stop, h)?;
    inputs.covers(0.0, tolerance)?;
    let mut unit = load("model", fmu)?;
    let mut input_vrs = Vec::new();
    for name in &inputs.names {
        let v = unit.variable(name)?;
        if v.causality != Causality::Input || v.var_type() != Some(VarType::Real) {
            return Err(
                format!("input file column '{name}' is not a Real input of the FMU").into(),
            );
        }
        input_vrs.push(v.value_reference);
    }
    unit.initialise_with_inputs(0.0, stop, &input_vrs, inputs.at(0.0, tolerance))?;
    let outputs = real_outputs(&unit);
    let out_vrs: Vec<u32> = outputs.iter().map(|v| v.1).collect();
    let width = 1 + out_vrs.len();
    let cells = (steps + 1)
        .checked_mul(width)
        .filter(|&n| n <= STANDALONE_CELLS)
        .ok_or_else(|| {
            format!(
                "{} steps of {width} columns are more than a standalone run records ({STANDALONE_CELLS} values)",
                steps + 1
            )
        })?;
    let mut data = vec![0.0; cells];
    let started = std::time::Instant::now();
    let mut rows = data.chunks_mut(width);
    if let Some(first) = rows.next() {
        unit.get_reals(&out_vrs, &mut first[1..])?;
    }
    for (k, row) in rows.enumerate() {
        let t = k as f64 * h;
        unit.set_reals(&input_vrs, inputs.at(t, tolerance))?;
        unit.do_step(t, h)?;
        row[0] = (k + 1) as f64 * h;
        unit.get_reals(&out_vrs, &mut row[1..])?;
    }
    let wall_time = started.elapsed().as_secs_f64();
    unit.terminate();
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let (row, column) = (i / width, i % width);
        return Err(format!(
            "output '{}' is {} at t = {} s: a result that is not a finite number is refused",
            outputs[column - 1].0,
            data[i],
            data[row * width]
        )
        .into());
    }
    let mut columns = vec!["time".to_string()];
    columns.extend(outputs.into_iter().map(|v| v.0));
    Ok(Run {
        columns,
        data,
        wall_time,
        stopped: None,
    })
}

#[cfg(test)]
mod standalone_inputs {
    use super::{standalone_steps, InputTable, STANDALONE_CELLS};

    fn table(text: &str) -> Result<InputTable, String> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.csv");
        std::fs::write(&path, text).unwrap();
        InputTable::read(&path)
    }

    #[test]
    fn a_cell_that_is_not_finite_is_refused() {
        for cell in ["nan", "inf", "-inf", "NaN"] {
            let e = table(&format!("time,u\n0,1\n0.001,{cell}\n"))
                .err()
                .unwrap();
            assert!(
                e.contains(":3: ") && e.contains("is not a finite number"),
                "{e}"
            );
        }
        assert!(table("time,u\n0,1\n0.001,2\n").is_ok());
    }

    #[test]
    fn a_table_that_starts_after_the_start_time_is_refused() {
        let t = table("time,u\n0.5,1\n1,2\n").unwrap();
        let e = t.covers(0.0, 1e-12).unwrap_err();
        assert!(e.contains("starts at 0.5 s"), "{e}");
        assert!(table("time,u\n0,1\n").unwrap().covers(0.0, 1e-12).is_ok());
    }

    #[test]
    fn a_stop_time_that_is_not_finite_positive_or_a_whole_number_of_steps_is_refused() {
        for stop in [f64::INFINITY, f64::NAN, -1.0, 0.0] {
            assert!(standalone_steps(stop, 0.001)
                .unwrap_err()
                .contains("must be positive"));
        }
        let e = standalone_steps(0.0015, 0.001).unwrap_err();
        assert!(e.contains("not a whole number of steps"), "{e}");
        // A stop time whose rows could not be held (nor their count multiplied out).
        let e = standalone_steps(1e300, 1.0).unwrap_err();
        assert!(e.contains(&STANDALONE_CELLS.to_string()), "{e}");
        assert_eq!(standalone_steps(93.0, 0.001).unwrap().0, 93_000);
        assert_eq!(standalone_steps(10.0, 0.1).unwrap().0, 100);
    }
}
