//! `--help` prints the usage and succeeds, for each binary of the crate.

use mac_test_support::binary::assert_help;

#[test]
fn mac_sim_vehicle_help() {
    assert_help(env!("CARGO_BIN_EXE_mac-sim-vehicle"));
}

#[test]
fn mac_adapter_inprocess_help() {
    assert_help(env!("CARGO_BIN_EXE_mac-adapter-inprocess"));
}
