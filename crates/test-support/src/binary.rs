//! The command-line contract every binary keeps: `--help` prints its usage and succeeds.

use std::process::Command;

/// Runs `exe --help` and asserts that it exits 0 with a usage text on stdout.
pub fn assert_help(exe: &str) {
    let out = Command::new(exe)
        .arg("--help")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {exe}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{exe} --help: {:?}", out.status);
    assert!(
        stdout.starts_with("Usage: "),
        "{exe} --help printed no usage: {stdout:?}"
    );
}
