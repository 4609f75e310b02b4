#!/usr/bin/env bash
# Builds the FMUs (release) and packages them, with the SSP of every system declared in
# packaging/systems/, into dist/. An FMU is any workspace crate that builds a cdylib: adding one
# needs no change here.
#
#   packaging/build_fmus.sh             every platform (linux64 and win64), plus the in-process
#                                       baseline (closed-loop) and the native master (cosim-native)
#   packaging/build_fmus.sh --linux64   only the linux64 FMUs and the SSPs: what the paper's
#                                       experiment (packaging/run_paper_experiment.sh) flies
#
# win64 needs the Rust target x86_64-pc-windows-gnu and mingw-w64 (packaging/lib/setup.sh installs
# both).
set -euo pipefail
cd "$(dirname "$0")/.."
all=1
for arg in "$@"; do
    case "$arg" in
        --linux64) all=0 ;;
        *) echo "build_fmus.sh: unknown option '$arg' (--linux64)" >&2; exit 2 ;;
    esac
done
fmu_packages=()
for manifest in crates/*/Cargo.toml; do
    if grep -q 'crate-type *= *\[.*"cdylib"' "$manifest"; then
        fmu_packages+=(-p "$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$manifest" | head -n1)")
    fi
done
cargo build --release "${fmu_packages[@]}" -p packager
if [ "$all" -eq 0 ]; then
    target/release/package-fmus --target-dir target/release --platforms linux64 --out dist
    exit 0
fi
cargo build --release --target x86_64-pc-windows-gnu "${fmu_packages[@]}"
# The in-process baseline, which the co-simulation tests compare against.
cargo build --release -p mixing-adaptive --bin closed-loop
# The native Rust master (the fmi crate as importer).
cargo build --release -p cosim-native
target/release/package-fmus --target-dir target/release \
    --win64-dir target/x86_64-pc-windows-gnu/release --out dist
