//! A flight log read back (for tests and tools): the header, checked against the column table
//! ([`mac_adapter_core::log_record`]), and every full row as numbers.

use mac_adapter_core::log_record::{check_header, Layout};
use std::io;
use std::path::Path;

/// A flight log read back (for tests and tools).
#[derive(Debug, Clone, PartialEq)]
pub struct CsvLog {
    /// The column names: the column table's for [`CsvLog::layout`].
    pub header: Vec<String>,
    /// The number of candidates the log was written for.
    pub layout: Layout,
    pub rows: Vec<Vec<f64>>,
    /// The last line, if it was cut short (a log whose writer was stopped mid-line):
    /// its line number and text. Every full row before it is in `rows`.
    pub torn: Option<(usize, String)>,
}

impl CsvLog {
    /// The index of column `name`, looked up in the column table.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.layout.index(name)
    }

    /// Column `name` of every full row; `None` if the table has no such column.
    pub fn values(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.column(name)?;
        Some(self.rows.iter().map(|r| r[c]).collect())
    }
}

/// Reads a flight log: the header must be the column table's (an error names the first column
/// that is not); then every full row; a torn last line is reported, not an error. A bad line
/// anywhere else is an error naming it.
pub fn read_log(path: &Path) -> io::Result<CsvLog> {
    let text = std::fs::read_to_string(path)?;
    let ends_whole = text.ends_with('\n');
    let lines: Vec<&str> = text.lines().collect();
    let header: Vec<String> = lines
        .first()
        .copied()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    let layout = check_header(&header)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, format!("line 1: {e}")))?;
    let mut rows = Vec::new();
    let mut torn = None;
    let body = lines.len().saturating_sub(1);
    for (i, line) in lines.iter().skip(1).enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
        let problem = match row {
            Ok(r) if r.len() == header.len() => {
                rows.push(r);
                continue;
            }
            Ok(r) => format!("{} fields, header has {}", r.len(), header.len()),
            Err(e) => e.to_string(),
        };
        if i + 1 == body && !ends_whole {
            torn = Some((i + 2, line.to_string()));
        } else {
            return Err(io::Error::other(format!("line {}: {problem}", i + 2)));
        }
    }
    Ok(CsvLog {
        header,
        layout,
        rows,
        torn,
    })
}

/// Column names and full rows of a flight log (a torn last line is left out; see [`read_log`]).
pub fn read_csv(path: &Path) -> io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let l = read_log(path)?;
    Ok((l.header, l.rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use mac_adapter_core::log_record::header;

    /// A row of `n` fields, every one `v`.
    fn row(n: usize, v: u32) -> String {
        vec![v.to_string(); n].join(",")
    }

    #[test]
    fn a_torn_last_line_is_reported_and_the_full_rows_kept() {
        let dir = std::env::temp_dir().join(format!("mac-log-torn-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        let h = header(1);
        let n = h.split(',').count();
        std::fs::write(&path, format!("{h}\n{}\n{}\n7,8", row(n, 1), row(n, 4))).unwrap();
        let l = read_log(&path).unwrap();
        assert_eq!(l.rows, vec![vec![1.0; n], vec![4.0; n]]);
        assert_eq!(l.torn, Some((4, "7,8".to_string())));
        assert_eq!(read_csv(&path).unwrap().1.len(), 2);
        // A short line in the middle is damage, not a torn end.
        std::fs::write(&path, format!("{h}\n1,2\n{}\n", row(n, 4))).unwrap();
        let e = read_log(&path).unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_header_other_than_the_column_table_is_refused_naming_the_column() {
        let dir = std::env::temp_dir().join(format!("mac-log-header-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        let h = header(2).replace(",m_z,", ",z,");
        let n = h.split(',').count();
        std::fs::write(&path, format!("{h}\n{}\n", row(n, 1))).unwrap();
        let e = read_log(&path).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        let e = e.to_string();
        assert!(e.contains("\"z\"") && e.contains("\"m_z\""), "{e}");
        assert!(e.contains("column 12"), "{e}");
        // The table's header reads, and its columns are looked up through the table.
        std::fs::write(&path, format!("{}\n{}\n", header(2), row(n, 3))).unwrap();
        let l = read_log(&path).unwrap();
        assert_eq!(l.layout.candidates, 2);
        assert_eq!(l.column("m_z"), Some(11));
        assert_eq!(l.values("beta_roll_2"), Some(vec![3.0]));
        assert_eq!(l.values("z"), None);
        std::fs::remove_dir_all(&dir).ok();
    }
}
