#!/usr/bin/env bash
# Writes the FMI cross-check bundle for importer tests into dist/cross-check/ (layout
# fmus/2.0/cs/<platform>/mixing-adaptive/<version>/<Model>/): each FMU with its inputs, the native
# master's reference result, the options file and a ReadMe. Its platforms are linux64 and win64,
# so it first builds every FMU, the native master and the venv (packaging/build_fmus.sh; installs
# mingw-w64, gcc-aarch64-linux-gnu, qemu-user, libclang-dev and the Rust targets
# x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu when missing).
#
#   packaging/build_cross_check.sh              build, then write the bundle
#   packaging/build_cross_check.sh --no-build   write it from dist/ and target/release/ as they are
#                                               (the test command, which has just built them)
#
# Other arguments go to `python -m cosim crosscheck-bundle`.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

build=1
args=()
for arg in "$@"; do
    case "$arg" in
        --no-build) build=0 ;;
        *) args+=("$arg") ;;
    esac
done
if [ "$build" -eq 1 ]; then
    ensure_debian_packages libclang-dev mingw-w64
    ensure_aarch64_toolchain
    build_fmus
    ensure_venv
fi
rm -rf dist/cross-check
.venv/bin/python -m cosim crosscheck-bundle --dist dist --out dist/cross-check "${args[@]}"
