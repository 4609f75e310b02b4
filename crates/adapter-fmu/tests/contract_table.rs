//! The I/O contract is one table in the code (`CONTRACT`, src/contract.rs) and the same table
//! in its module documentation, the book (docs/src/adapter/fmu-controller.md) and README.md.

use mac_adapter_fmu::contract::{Direction, Kind, CONTRACT};
use std::path::Path;

/// The lines of the first Markdown table whose header starts `| variable | causality |`.
fn table(text: &str, prefix: &str) -> Vec<String> {
    let lines: Vec<String> = text
        .lines()
        .map(|l| l.strip_prefix(prefix).unwrap_or(l).to_string())
        .collect();
    let start = lines
        .iter()
        .position(|l| l.starts_with("| variable | causality |"))
        .expect("no contract table");
    lines[start..]
        .iter()
        .take_while(|l| l.starts_with('|'))
        .cloned()
        .collect()
}

fn read(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

#[test]
fn the_book_and_the_readme_show_the_codes_table() {
    let code = table(&read("src/contract.rs"), "//! ");
    assert_eq!(
        table(&read("../../docs/src/adapter/fmu-controller.md"), ""),
        code
    );
    assert_eq!(table(&read("../../README.md"), ""), code);
    // Every row of CONTRACT is in the table, with its causality, type, unit and requirement.
    for row in &CONTRACT {
        let names = [format!("`{}`", row.name), format!("`{}[1..n]`", row.name)];
        let pwm = matches!(row.name, "u1" | "u2" | "u3" | "u4");
        let line = code
            .iter()
            .find(|l| {
                l.split('|').nth(1).is_some_and(|c| {
                    c.split(", ").any(|n| {
                        let n = n.trim();
                        names.iter().any(|m| m == n) || (pwm && n == "`u1`..`u4`")
                    })
                })
            })
            .unwrap_or_else(|| panic!("{} is not in the table", row.name));
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let causality = match row.direction {
            Direction::Input => "input",
            Direction::Output => "output",
        };
        let kind = match row.kind {
            Kind::Real => "Real",
            Kind::Boolean => "Boolean",
        };
        assert_eq!(cells[2], causality, "{}", row.name);
        assert_eq!(cells[3], kind, "{}", row.name);
        if let Some(u) = row.unit {
            assert_eq!(cells[4], u, "{}", row.name);
        }
        assert_eq!(
            cells[5],
            if row.required { "yes" } else { "no" },
            "{}",
            row.name
        );
    }
}
