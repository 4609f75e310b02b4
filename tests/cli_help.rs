//! Every binary of the core answers `--help` with its usage, on stdout, and exits 0.

use std::process::Command;

fn help_of(binary: &str) -> String {
    let out = Command::new(binary).arg("--help").output().unwrap();
    assert!(
        out.status.success(),
        "{binary} --help exited {:?}",
        out.status
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn closed_loop_answers_help() {
    let text = help_of(env!("CARGO_BIN_EXE_closed-loop"));
    assert!(text.starts_with("Usage: closed-loop"), "{text}");
    assert!(text.contains("--builtin-reference"), "{text}");
}

#[test]
fn rate_table_answers_help() {
    let text = help_of(env!("CARGO_BIN_EXE_rate-table"));
    assert!(text.starts_with("Usage: rate-table"), "{text}");
    assert!(text.contains("--delay-only"), "{text}");
}

#[test]
fn an_unknown_option_is_still_an_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_closed-loop"))
        .arg("--no-such-option")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("unknown option '--no-such-option'"), "{err}");
}
