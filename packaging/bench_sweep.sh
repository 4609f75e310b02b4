#!/usr/bin/env bash
# Sweep throughput on 1 and 2 dask workers, both paths (batches and a process per flight), and the
# robustness map from its one command; writes the table into docs/src/performance.md. Arguments
# go to bench_sweep.py.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh
ensure_debian_packages
build_fmus
ensure_venv
exec .venv/bin/python packaging/bench_sweep.py "$@"
