#!/usr/bin/env bash
# Builds the hardware adapter and its simulated vehicle: mac-adapter (the flight binary),
# mac-sim-vehicle (the plant over MAVLink/UDP) and mac-adapter-inprocess (the adapter's loop with
# the plant in the same process). One cargo invocation for the three, so they share one feature
# resolution: built one by one, `-p mac-adapter` alone resolves libc, signal-hook, syn and
# block-buffer with fewer features than beside the simulator, and cargo compiles those crates,
# and every crate above them, a second time.
# Installs libclang-dev if missing (the simulator's FMU plant loads through the fmi crate).
#
#   packaging/build_adapter.sh           release, into target/release/ (the book's flights)
#   packaging/build_adapter.sh --debug   debug, into target/debug/: the feature set and profile
#                                        the test command builds these binaries with
#                                        (crates/adapter/cross/aarch64-square.sh), so after it
#                                        nothing is compiled
#
# Prints the binaries' paths. Builds go to $CARGO_TARGET_DIR (default target/).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

profile=(--release)
profile_dir=release
for arg in "$@"; do
    case "$arg" in
        --debug) profile=(); profile_dir=debug ;;
        *) echo "build_adapter.sh: unknown option '$arg' (--debug)" >&2; exit 2 ;;
    esac
done
ensure_debian_packages libclang-dev
echo "== building mac-adapter, mac-sim-vehicle and mac-adapter-inprocess ($profile_dir)"
cargo build "${profile[@]}" -p mac-adapter -p mac-adapter-sim --bins
bin_dir="${CARGO_TARGET_DIR:-target}/$profile_dir"
for bin in mac-adapter mac-sim-vehicle mac-adapter-inprocess; do
    [ -x "$bin_dir/$bin" ] || { echo "build_adapter.sh: $bin_dir/$bin was not built" >&2; exit 1; }
    echo "$bin_dir/$bin"
done
