//! `--help` prints the usage and succeeds.

#[test]
fn mac_px4_help() {
    mac_test_support::binary::assert_help(env!("CARGO_BIN_EXE_mac-px4"));
}
