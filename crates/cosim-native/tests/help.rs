//! `cosim-native --help` prints the usage and succeeds (it runs nothing, so needs no dist/).

use std::process::Command;

#[test]
fn help_prints_the_usage_and_exits_0() {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim-native"))
        .args(["--ssp", "no-such.ssp", "--help"])
        .output()
        .expect("cosim-native runs");
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("Usage: cosim-native"), "{text}");
    assert!(
        text.contains("FMI 2.0 and FMI 3.0 (co-simulation) FMUs are both accepted"),
        "{text}"
    );
}
