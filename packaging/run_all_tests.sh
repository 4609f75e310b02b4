#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what is missing (Debian packages,
# the Python venv, mdBook), checks formatting, lints and the API docs, renders the book and checks
# its links, builds every FMU (linux64 and win64; FMI 3.0 also aarch64-linux), the baseline, the
# native masters and the cross-check bundle, runs the Rust tests (unit, integration, and those
# against the packaged FMUs), flies the aarch64 adapter and native master under qemu, then the
# Python tests (fmpy, libcosim; the sweeps also on a cluster of separate dask processes).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

ensure_debian_packages
ensure_venv
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace
build_book
echo "== pytest docs/tests (the book's link check)"
.venv/bin/python -m pytest -q docs/tests
# Before build_fmus: the FMI 3.0 FMUs' aarch64-linux binaries need it (and so does the
# companion-computer build below).
ensure_aarch64_toolchain
build_fmus
build_windows_importer
echo "== writing the cross-check bundle"
bash packaging/build_cross_check.sh
echo "== cargo test"
cargo test --workspace
echo "== the controller's opt-in FMI 3.0 arrays (feature fmi3-arrays): its description is current"
cargo test -p fmu-controller --features fmi3-arrays
echo "== mac-adapter for aarch64: the lockstep square under qemu-aarch64"
bash crates/adapter/cross/aarch64-square.sh
echo "== cosim-native for aarch64: the FMI 3.0 paper flight under qemu-aarch64"
bash crates/cosim-native/cross/aarch64-fmi3.sh
echo "== pytest"
.venv/bin/python -m pytest -q tests/python
