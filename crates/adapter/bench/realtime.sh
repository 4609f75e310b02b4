#!/usr/bin/env bash
# Benchmark of the adapter on loopback: real time at 2 kHz for DURATION s (default 30) with and
# without a busy loop on the other core, and the lockstep speed over the paper's 93 s square
# (the report's "× real time"; speeds are measured here, never asserted by a test).
# Usage: crates/adapter/bench/realtime.sh [DURATION_S]      (release build, ~2 min in all)
set -euo pipefail
DURATION=${1:-30}
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
cd "$ROOT"
cargo build --release -p mac-adapter -p mac-adapter-sim >&2
BIN="$ROOT/target/release"
WORK=$(mktemp -d)
PIDS=()
cleanup() { for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done; rm -rf "$WORK"; }
trap cleanup EXIT

# start_sim MODE CPU -> sets SIM_PID and SIM_ADDR
start_sim() {
  cat > "$WORK/sim.toml" <<TOML
bind = "127.0.0.1:0"
mode = "$1"
idle_timeout_s = 1.0
max_run_s = $((DURATION + 150))
TOML
  # The simulated vehicle gets SCHED_FIFO too where allowed, so it is not what goes late.
  local launch=(taskset -c "$2" "$BIN/mac-sim-vehicle" "$WORK/sim.toml")
  chrt -f 70 true 2>/dev/null && launch=(chrt -f 70 "${launch[@]}")
  "${launch[@]}" > "$WORK/sim.out" &
  SIM_PID=$!
  PIDS+=("$SIM_PID")
  for _ in $(seq 100); do
    SIM_ADDR=$(sed -n 's/^listening on //p' "$WORK/sim.out")
    [ -n "$SIM_ADDR" ] && return 0
    sleep 0.05
  done
  echo "sim vehicle did not start" >&2; exit 1
}

# run_adapter NAME MODE FIFO_PRIORITY EXTRA_LOOP_KEYS
run_adapter() {
  cat > "$WORK/adapter.toml" <<TOML
[controller]
reference = "paper_square"
[vehicle]
kind = "mavlink"
[vehicle.mavlink]
remote = "$SIM_ADDR"
[loop]
mode = "$2"
$4
[realtime]
fifo_priority = $3
lock_memory = true
cpu = 1
[safety]
arm_after_healthy_s = 0.05
[log]
path = "$WORK/flight.csv"
TOML
  echo "== $1"
  "$BIN/mac-adapter" "$WORK/adapter.toml" 2>&1 | sed 's/^/   /'
  wait "$SIM_PID" 2>/dev/null || true
}

echo "machine: $(nproc) cores, $(uname -r), load $(cut -d' ' -f1-3 /proc/loadavg)"

start_sim realtime 0
run_adapter "real time 2 kHz, ${DURATION} s, SCHED_FIFO 80, other core idle" realtime 80 "max_run_s = $DURATION"

taskset -c 0 sh -c 'while :; do :; done' &
LOAD=$!
PIDS+=("$LOAD")
start_sim realtime 0
run_adapter "real time 2 kHz, ${DURATION} s, SCHED_FIFO 80, busy loop on the other core" realtime 80 "max_run_s = $DURATION"
start_sim realtime 0
run_adapter "real time 2 kHz, ${DURATION} s, SCHED_OTHER, busy loop on the other core" realtime 0 "max_run_s = $DURATION"
kill "$LOAD"

start_sim lockstep 0
run_adapter "lockstep, paper square (93 s simulated), with flight log" lockstep 0 "flight_s = 93.0"
