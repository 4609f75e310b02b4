#!/usr/bin/env bash
# Builds both FMUs (release) and packages them, with the SSP of the paper's experiment, into dist/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p fmu-controller -p fmu-plant -p packager
# The in-process baseline, which the co-simulation tests compare against.
cargo build --release -p mixing-adaptive --bin closed-loop
# The native Rust master (the fmi crate as importer).
cargo build --release -p cosim-native
target/release/package-fmus --target-dir target/release --out dist
