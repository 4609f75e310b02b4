#!/usr/bin/env bash
# Builds the FMUs (release) and packages them, with the SSP of every system declared in
# packaging/systems/, into dist/. An FMU is any workspace crate that builds a cdylib: adding one
# needs no change here. Each model ships twice from the same cdylib: <Model>.fmu (FMI 2.0,
# binaries/linux64, win64) and <Model>-fmi3.fmu (FMI 3.0, binaries/x86_64-linux,
# x86_64-windows, aarch64-linux); each system likewise as <System>.ssp and <System>-fmi3.ssp.
#
#   packaging/build_fmus.sh             every platform (linux64, win64 and, for FMI 3.0,
#                                       aarch64-linux), plus the in-process baseline
#                                       (closed-loop) and the native master (cosim-native)
#   packaging/build_fmus.sh --linux64   only the linux64 FMUs (both standards) and the SSPs: what
#                                       the paper's experiment (packaging/run_paper_experiment.sh)
#                                       flies
#
# win64 needs the Rust target x86_64-pc-windows-gnu and mingw-w64, aarch64-linux the Rust target
# aarch64-unknown-linux-gnu and gcc-aarch64-linux-gnu (packaging/lib/setup.sh installs them:
# ensure_rust_targets, ensure_aarch64_toolchain). Builds go to $CARGO_TARGET_DIR (default
# target/).
set -euo pipefail
cd "$(dirname "$0")/.."
all=1
for arg in "$@"; do
    case "$arg" in
        --linux64) all=0 ;;
        *) echo "build_fmus.sh: unknown option '$arg' (--linux64)" >&2; exit 2 ;;
    esac
done
target_dir="${CARGO_TARGET_DIR:-target}"
fmu_packages=()
for manifest in crates/*/Cargo.toml; do
    if grep -q 'crate-type *= *\[.*"cdylib"' "$manifest"; then
        fmu_packages+=(-p "$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$manifest" | head -n1)")
    fi
done
cargo build --release "${fmu_packages[@]}" -p packager
if [ "$all" -eq 0 ]; then
    "$target_dir/release/package-fmus" --target-dir "$target_dir/release" --platforms linux64 --out dist
    exit 0
fi
cargo build --release --target x86_64-pc-windows-gnu "${fmu_packages[@]}"
# The FMI 3.0 FMUs' aarch64-linux binaries. Release optimisation without LTO and with 16 codegen
# units (as crates/adapter/cross/aarch64-square.sh builds): the cross build uses both cores and
# stays short; build scripts and proc macros are the host's, shared with the builds above.
CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
    CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo build --release --target aarch64-unknown-linux-gnu "${fmu_packages[@]}"
# The in-process baseline, which the co-simulation tests compare against.
cargo build --release -p mixing-adaptive --bin closed-loop
# The native Rust master (the fmi crate as importer).
cargo build --release -p cosim-native
"$target_dir/release/package-fmus" --target-dir "$target_dir/release" \
    --win64-dir "$target_dir/x86_64-pc-windows-gnu/release" \
    --aarch64-dir "$target_dir/aarch64-unknown-linux-gnu/release" --out dist
