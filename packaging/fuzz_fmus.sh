#!/usr/bin/env bash
# Long run of the call-sequence fuzzers of the packaged FMUs (crates/fmu-conformance/tests/
# fmu_fuzz_calls.rs for FMI 2.0, fmu3_fuzz_calls.rs for FMI 3.0): batch after batch of random call
# sequences of both standards, each batch with a fresh seed, for N minutes. The first finding
# stops the run and prints the command that replays it (same seed, same cases).
#
#   packaging/fuzz_fmus.sh --minutes N [--cases K] [--max-len L] [--debug] [--no-build]
#
#   --cases K     sequences per batch (default 20000)
#   --max-len L   calls per sequence (default 64)
#   --debug       run the test binary in the debug profile (no release build of the test)
#   --no-build    use dist/ as it is (default: rebuild its linux64 FMUs, which the fuzzers load,
#                 with packaging/build_fmus.sh --linux64)
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=""
cases=20000
max_len=64
profile=(--release)
build=1
while [ $# -gt 0 ]; do
    case "$1" in
        --minutes) minutes="$2"; shift 2 ;;
        --cases) cases="$2"; shift 2 ;;
        --max-len) max_len="$2"; shift 2 ;;
        --debug) profile=(); shift ;;
        --no-build) build=0; shift ;;
        -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
        *) echo "unknown option $1 (see --help)" >&2; exit 2 ;;
    esac
done
if ! [[ "$minutes" =~ ^[0-9]+$ ]] || [ "$minutes" -eq 0 ]; then
    echo "usage: $0 --minutes N [--cases K] [--max-len L] [--debug] [--no-build]" >&2
    exit 2
fi

if [ "$build" -eq 1 ]; then
    bash packaging/build_fmus.sh --linux64
fi
cargo test "${profile[@]}" --no-run -p fmu-conformance --test fmu_fuzz_calls --test fmu3_fuzz_calls

end=$(( $(date +%s) + 60 * minutes ))
batch=0
while [ "$(date +%s)" -lt "$end" ]; do
    seed=$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')
    batch=$((batch + 1))
    echo "== batch $batch: FUZZ_SEED=$seed, $cases sequences of up to $max_len calls"
    if ! FUZZ_SEED="$seed" FUZZ_CASES="$cases" FUZZ_MAX_LEN="$max_len" \
        cargo test "${profile[@]}" -q -p fmu-conformance --test fmu_fuzz_calls; then
        echo
        echo "FINDING in batch $batch. Replay it (prints the minimal sequence) with:"
        echo "  FUZZ_SEED=$seed FUZZ_CASES=$cases FUZZ_MAX_LEN=$max_len cargo test ${profile[*]} -p fmu-conformance --test fmu_fuzz_calls"
        exit 1
    fi
    echo "== batch $batch (FMI 3.0): FUZZ3_SEED=$seed, $cases sequences"
    if ! FUZZ3_SEED="$seed" FUZZ3_CASES="$cases" \
        cargo test "${profile[@]}" -q -p fmu-conformance --test fmu3_fuzz_calls; then
        echo
        echo "FINDING in batch $batch (FMI 3.0). Replay it with:"
        echo "  FUZZ3_SEED=$seed FUZZ3_CASES=$cases cargo test ${profile[*]} -p fmu-conformance --test fmu3_fuzz_calls"
        exit 1
    fi
done
echo "no finding: $batch batches of $cases sequences in $minutes minutes"
