#!/usr/bin/env bash
# The main job: builds what the paper's experiment needs and nothing more (the linux64 FMUs and
# the SSPs, the Python venv), then runs the experiment (93 s, nominal inertia) through fmpy,
# writing out/paper_experiment.csv, the figures and a summary. The win64 FMUs, the native master
# and the baseline come from packaging/build_fmus.sh (without options) or the test command.
# Extra arguments go to the co-simulation tool, e.g.
#   packaging/run_paper_experiment.sh --inverse-inertia 15 --mode both
# (`.venv/bin/mixing-adaptive run --help` lists every option).
set -euo pipefail
cd "$(dirname "$0")/.."
source packaging/lib/setup.sh

build_experiment_fmus
ensure_venv
echo "== running the paper's experiment"
exec .venv/bin/python -m cosim run "$@"
