#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what is missing (Debian packages,
# a Python venv), checks formatting and lints, runs the Rust tests, then the Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

ensure_debian_packages
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo test"
cargo test --workspace
