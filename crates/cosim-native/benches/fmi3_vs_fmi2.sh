#!/usr/bin/env bash
# Instructions per call of the FMI 2.0 and the FMI 3.0 step of each packaged FMU (set the Real
# inputs, doStep, get the Real outputs; benches/fmu_step.rs), counted by callgrind: a count is
# the same whatever else the machine runs, where wall-clock times move by 10-30 %. Prints one
# markdown table row per FMU and call, with the 3.0/2.0 ratio.
#
#   crates/cosim-native/benches/fmi3_vs_fmi2.sh [STEPS]   (default 2000; needs dist/ from
#                                                          packaging/build_fmus.sh --linux64)
set -euo pipefail
cd "$(dirname "$0")/../../.."
steps="${1:-2000}"
bench=$(cargo bench -p cosim-native --bench fmu_step --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*fmu_step[^"]*\)".*/\1/p' | tail -n1)
[ -x "$bench" ] || { echo "fmi3_vs_fmi2.sh: the fmu_step bench did not build" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The exported calls of one step, FMI 2.0 then FMI 3.0.
calls2=(fmi2SetReal fmi2DoStep fmi2GetReal)
calls3=(fmi3SetFloat64 fmi3DoStep fmi3GetFloat64)
count() { # model standard -> "<ir per call> ..." in the order of the standard's calls
    local model=$1 standard=$2 file="$out/$1-$2.cg" toggles=() calls
    if [ "$standard" = 2.0 ]; then calls=("${calls2[@]}"); else calls=("${calls3[@]}"); fi
    for c in "${calls[@]}"; do toggles+=("--toggle-collect=$c"); done
    FMU_STEP_CALLS="$steps" FMU_STEP_CASE="$model $standard" valgrind --tool=callgrind \
        --callgrind-out-file="$file" "${toggles[@]}" "$bench" >/dev/null 2>&1
    for c in "${calls[@]}"; do
        callgrind_annotate --inclusive=yes --threshold=100 "$file" 2>/dev/null |
            awk -v c="$c" -v n="$steps" '$0 ~ (" " c " ") || $0 ~ (" " c "$") || $0 ~ (":" c " ") {
                gsub(",", "", $1); printf "%d ", $1 / n; exit }'
    done
}
echo "| FMU | call | FMI 2.0 (Ir/call) | FMI 3.0 (Ir/call) | 3.0 / 2.0 |"
echo "|---|---|---|---|---|"
for model in controller plant; do
    read -r -a two <<<"$(count "$model" 2.0)"
    read -r -a three <<<"$(count "$model" 3.0)"
    names=("set inputs" "doStep" "get outputs")
    for i in 0 1 2; do
        awk -v m="$model" -v c="${names[$i]}" -v a="${two[$i]:-0}" -v b="${three[$i]:-0}" \
            'BEGIN { printf "| %s | %s | %d | %d | %.3f |\n", m, c, a, b, (a > 0 ? b / a : 0) }'
    done
done
