#!/usr/bin/env bash
# Times the paper's experiment under fmpy, libcosim and the native Rust master (README numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
ensure_debian_packages
build_fmus
ensure_venv
exec .venv/bin/python packaging/bench_cosim.py "$@"
