#!/usr/bin/env bash
# The robustness map: the paper's square over 50 values of 1/J in [1, 50] x {adaptive, fixed
# candidates 1..7} x 3 noise seeds (1200 flights through the native master on a dask
# LocalCluster, one worker per core). Writes out/robustness_map[_WIND].parquet and .png and prints
# the wins/ties/losses table. Extra arguments go to `python -m cosim robustness-map`, e.g.
#   packaging/robustness_map.sh --wind moderate
#   packaging/robustness_map.sh --scheduler tcp://host:8786 --resume
# Builds what it flies and nothing more: the linux64 FMUs, the SSPs and the native master
# (installing libclang-dev if missing, for the master's importer), and the venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

build_sweep_tools
ensure_venv
echo "== running the robustness map"
exec .venv/bin/python -m cosim robustness-map "$@"
