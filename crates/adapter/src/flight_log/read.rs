//! A flight log read back (for tests and tools): the header and every full row as numbers.

use std::io;
use std::path::Path;

/// A flight log read back (for tests and tools).
#[derive(Debug, Clone, PartialEq)]
pub struct CsvLog {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// The last line, if it was cut short (a log whose writer was stopped mid-line):
    /// its line number and text. Every full row before it is in `rows`.
    pub torn: Option<(usize, String)>,
}

/// Reads a flight log: every full row; a torn last line is reported, not an error. A bad line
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
    Ok(CsvLog { header, rows, torn })
}

/// Column names and full rows of a flight log (a torn last line is left out; see [`read_log`]).
pub fn read_csv(path: &Path) -> io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let l = read_log(path)?;
    Ok((l.header, l.rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_last_line_is_reported_and_the_full_rows_kept() {
        let dir = std::env::temp_dir().join(format!("mac-log-torn-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("log.csv");
        std::fs::write(&path, "a,b,c\n1,2,3\n4,5,6\n7,8").unwrap();
        let l = read_log(&path).unwrap();
        assert_eq!(l.rows, vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
        assert_eq!(l.torn, Some((4, "7,8".to_string())));
        assert_eq!(read_csv(&path).unwrap().1.len(), 2);
        // A short line in the middle is damage, not a torn end.
        std::fs::write(&path, "a,b,c\n1,2\n4,5,6\n").unwrap();
        let e = read_log(&path).unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
