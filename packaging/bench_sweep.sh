#!/usr/bin/env bash
# Sweep throughput on 1 and 2 dask workers, both paths (batches and a process per flight), and the
# robustness map from its one command; writes the table into docs/src/performance.md. Arguments
# go to bench_sweep.py. Builds the linux64 FMUs, the SSPs and the native master (installing
# libclang-dev if missing), and the venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
build_sweep_tools
ensure_venv
exec .venv/bin/python packaging/bench_sweep.py "$@"
