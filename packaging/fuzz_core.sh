#!/usr/bin/env bash
# Long run of the core property test (tests/invariants_core.rs, proptest): rounds of random
# accepted configurations and random finite inputs (±1e308, subnormals...) against the safety
# invariants, each round with a fresh seed that is printed, so any finding replays exactly.
#
#   packaging/fuzz_core.sh --minutes N [--cases C]   rounds of C cases (default 2000) for N minutes
#   packaging/fuzz_core.sh --seed S [--cases C]      replay one round
#
# Release build (about 10x the cases per second of the bounded debug run in `cargo test`).
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=""
seed=""
cases=2000
while [ $# -gt 0 ]; do
    case "$1" in
        --minutes) minutes="$2"; shift 2 ;;
        --seed) seed="$2"; shift 2 ;;
        --cases) cases="$2"; shift 2 ;;
        -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
        *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
    esac
done
if [ -z "$minutes" ] && [ -z "$seed" ]; then
    echo "give --minutes N or --seed S (see --help)" >&2
    exit 2
fi

run_round() {
    echo "== INVARIANT_SEED=$1 INVARIANT_CASES=$cases"
    INVARIANT_SEED="$1" INVARIANT_CASES="$cases" \
        cargo test -q --release -p mixing-adaptive --test invariants_core
}

cargo test -q --release -p mixing-adaptive --test invariants_core --no-run
if [ -n "$seed" ]; then
    run_round "$seed"
    exit
fi

deadline=$(( $(date +%s) + minutes * 60 ))
rounds=0
while [ "$(date +%s)" -lt "$deadline" ]; do
    s=$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')
    if ! run_round "$s"; then
        echo "FINDING: replay with packaging/fuzz_core.sh --seed $s --cases $cases" >&2
        exit 1
    fi
    rounds=$((rounds + 1))
done
echo "no findings: $rounds rounds of $cases cases in $minutes min"
