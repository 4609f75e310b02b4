//! Recorded inputs for a standalone run: a CSV of times and one column per input.

use std::path::Path;

/// Recorded Real inputs: a CSV with `time` first, then one column per input, on the
/// communication grid.
pub struct InputTable {
    pub names: Vec<String>,
    /// (time, values) rows, times increasing.
    pub rows: Vec<(f64, Vec<f64>)>,
}

impl InputTable {
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let err = |line: usize, what: String| format!("{}:{line}: {what}", path.display());
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
        let mut names = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_string());
        if names.next().as_deref() != Some("time") {
            return Err(err(1, "the first column must be 'time'".into()));
        }
        let names: Vec<String> = names.collect();
        let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
        for (i, line) in lines {
            let cells: Result<Vec<f64>, _> = line.split(',').map(|c| c.trim().parse()).collect();
            let cells = cells.map_err(|_| err(i + 1, format!("not a row of numbers: '{line}'")))?;
            if let Some(bad) = cells.iter().find(|c| !c.is_finite()) {
                return Err(err(i + 1, format!("{bad} is not a finite number")));
            }
            if cells.len() != names.len() + 1 {
                return Err(err(
                    i + 1,
                    format!("{} values, the header has {}", cells.len(), names.len() + 1),
                ));
            }
            if rows.last().is_some_and(|(t, _)| cells[0] <= *t) {
                return Err(err(i + 1, format!("time {} does not increase", cells[0])));
            }
            rows.push((cells[0], cells[1..].to_vec()));
        }
        if rows.is_empty() {
            return Err(err(2, "no rows".into()));
        }
        Ok(InputTable { names, rows })
    }

    /// Refuses a table that does not give the inputs from the start time on: before its first
    /// row they would be taken from a later time.
    pub(crate) fn covers(&self, start: f64, tolerance: f64) -> Result<(), String> {
        let first = self.rows[0].0;
        if first > start + tolerance {
            return Err(format!(
                "the input file starts at {first} s, after the start time {start} s"
            ));
        }
        Ok(())
    }

    /// The row in force at `t`: the last one at or before it (inputs are held over a step).
    pub(crate) fn at(&self, t: f64, tolerance: f64) -> &[f64] {
        let n = self.rows.partition_point(|(rt, _)| *rt <= t + tolerance);
        &self.rows[n.saturating_sub(1)].1
    }
}
