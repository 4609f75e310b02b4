#!/usr/bin/env bash
# Writes the FMI cross-check bundle for importer tests into dist/cross-check/ (layout
# fmus/2.0/cs/<platform>/mixing-adaptive/<version>/<Model>/): each FMU with its inputs, the native
# master's reference result, the options file and a ReadMe. Needs dist/ (packaging/build_fmus.sh),
# the native master (target/release/cosim-native) and the venv (packaging/lib/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf dist/cross-check
.venv/bin/python -m cosim crosscheck-bundle --dist dist --out dist/cross-check "$@"
