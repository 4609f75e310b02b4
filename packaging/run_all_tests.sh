#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what is missing (Debian packages,
# the Python venv, mdBook), checks formatting, lints and the API docs, renders the book and checks
# its links, builds every FMU (linux64 and win64; FMI 3.0 also aarch64-linux), the baseline, the
# native masters and the cross-check bundle, runs the Rust tests (unit, integration, and those
# against the packaged FMUs), flies the aarch64 adapter and native master under qemu, checks that
# the documented commands work without cross toolchains, runs the win64 binaries under wine, then
# the other Python tests (fmpy, libcosim; the sweeps also on a cluster of separate dask
# processes). Ends with a table of each phase's wall time and the total, also when a phase fails.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
start_phase_table

phase "install"
ensure_debian_packages
ensure_venv
# Before build_fmus: the FMI 3.0 FMUs' aarch64-linux binaries need it (and so does the
# companion-computer build below).
ensure_aarch64_toolchain
ensure_rust_targets
ensure_mdbook
phase "lint (fmt, clippy)"
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
phase "docs and book"
echo "== cargo doc"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace
build_book
echo "== pytest docs/tests (the book's link check)"
.venv/bin/python -m pytest -q docs/tests
phase "builds (FMUs, masters, bundle)"
build_fmus
build_windows_importer
echo "== writing the cross-check bundle"
bash packaging/build_cross_check.sh --no-build
phase "cargo test"
echo "== cargo test"
cargo test --workspace
echo "== the controller's opt-in FMI 3.0 arrays (feature fmi3-arrays): its description is current"
cargo test -p fmu-controller --features fmi3-arrays
phase "qemu runs (aarch64)"
echo "== mac-adapter for aarch64: the lockstep square under qemu-aarch64"
bash crates/adapter/cross/aarch64-square.sh
echo "== cosim-native for aarch64: the FMI 3.0 paper flight under qemu-aarch64"
bash crates/cosim-native/cross/aarch64-fmi3.sh
phase "scripts without cross toolchains"
bash packaging/test_scripts_without_cross.sh
phase "wine runs (win64)"
echo "== pytest tests/python/test_windows.py (the win64 binaries under wine)"
.venv/bin/python -m pytest -q tests/python/test_windows.py
phase "pytest"
export PYTEST_ADDOPTS="--ignore=tests/python/test_windows.py ${PYTEST_ADDOPTS:-}"
echo "== pytest"
.venv/bin/python -m pytest -q tests/python
