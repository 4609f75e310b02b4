#!/usr/bin/env bash
# Times the paper's experiment under fmpy, libcosim and the native Rust master (README numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
ensure_debian_packages
# perf measures the share of the fmpy run inside our FMUs (optional: skipped if it cannot be had).
if ! command -v perf >/dev/null 2>&1; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq linux-perf >/dev/null) || true
fi
build_fmus
ensure_venv
exec .venv/bin/python packaging/bench_cosim.py "$@"
