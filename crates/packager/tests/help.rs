//! `package-fmus --help` prints the usage and succeeds (it packages nothing).

use std::process::Command;

#[test]
fn help_prints_the_usage_and_exits_0() {
    let out = Command::new(env!("CARGO_BIN_EXE_package-fmus"))
        .arg("--help")
        .output()
        .expect("package-fmus runs");
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("Usage: package-fmus"), "{text}");
    assert!(!text.contains("packaged"), "{text}");
}
