#!/usr/bin/env bash
# Times the paper's experiment under fmpy, libcosim and the native Rust master (README numbers).
# Builds the linux64 FMUs, the SSPs and the native master (installing libclang-dev if missing),
# and the venv; installs linux-perf if it can.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
# perf measures the share of the fmpy run inside our FMUs (optional: skipped if it cannot be had).
if ! command -v perf >/dev/null 2>&1; then
    echo "== installing linux-perf (optional: the FMU share of the fmpy run)"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq linux-perf >/dev/null) || true
fi
build_sweep_tools
ensure_venv
exec .venv/bin/python packaging/bench_cosim.py "$@"
