#!/usr/bin/env bash
# The main job: builds the FMUs, creates the Python venv, and runs the paper's experiment (93 s,
# nominal inertia) through fmpy, writing out/paper_experiment.csv, the figures and a summary.
# Extra arguments go to the co-simulation tool, e.g.
#   packaging/run_paper_experiment.sh --inverse-inertia 15 --mode both
# (`.venv/bin/python -m cosim run --help` with PYTHONPATH=packaging lists every option).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

ensure_debian_packages
build_fmus
ensure_venv
echo "== running the paper's experiment"
PYTHONPATH=packaging exec .venv/bin/python -m cosim run "$@"
