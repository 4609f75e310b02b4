#!/usr/bin/env bash
# The MAVLink half of the README's rate table (issue 13): the paper's 93 s square in lockstep
# over MAVLink/UDP on loopback against mac-sim-vehicle, with the vehicle's state period = the
# controller's sample_period (100, 250, 500, 1000 Hz), design = "discrete". Prints a Markdown
# table of x-y RMS, z RMS, max tilt and saturation, read from each flight log's flying rows
# (the same definitions as mixing_adaptive::closed_loop::summarise).
# Usage: crates/adapter/bench/rate_table.sh      (release build; a few seconds per rate)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
cd "$ROOT"
source crates/adapter/scripts/sim_vehicle.sh
cargo build --release -p mac-adapter -p mac-adapter-sim --bin mac-adapter --bin mac-sim-vehicle >&2
BIN="$ROOT/target/release"
WORK=$(mktemp -d)
SIM_PID=
cleanup() { [ -n "$SIM_PID" ] && kill "$SIM_PID" 2>/dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT

summarise() {
  python3 - "$1" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r["mode"]) == 2.0]
f = lambda r, k: float(r[k])
n = len(rows)
xy = math.sqrt(sum((f(r, "m_x") - f(r, "ref_x")) ** 2 + (f(r, "m_y") - f(r, "ref_y")) ** 2 for r in rows) / n)
z = math.sqrt(sum((f(r, "m_z") - f(r, "ref_z")) ** 2 for r in rows) / n)
tilt = max(math.acos(max(-1.0, min(1.0, math.cos(f(r, "m_theta")) * math.cos(f(r, "m_phi"))))) for r in rows)
sat = sum(f(r, "saturated") != 0.0 for r in rows) / n
print(f"{1e3 * xy:.2f} | {1e3 * z:.3f} | {math.degrees(tilt):.2f} | {100 * sat:.1f} %")
PY
}

echo "| state rate | design | x-y RMS (mm) | z RMS (mm) | max tilt (deg) | saturated |"
echo "|---:|---|---:|---:|---:|---:|"
for HZ in 100 250 500 1000; do
  TS=$(python3 -c "print(1 / $HZ)")
  cat > "$WORK/sim.toml" <<TOML
bind = "127.0.0.1:0"
mode = "lockstep"
sample_period = $TS
idle_timeout_s = 1.0
max_run_s = 300
TOML
  start_sim_vehicle "$BIN/mac-sim-vehicle" "$WORK/sim.toml" "$WORK/sim.out"
  cat > "$WORK/adapter.toml" <<TOML
[controller]
reference = "paper_square"
sample_period = $TS
design = "discrete"
[vehicle]
kind = "mavlink"
[vehicle.mavlink]
remote = "$SIM_ADDR"
[loop]
mode = "lockstep"
flight_s = 93.0
[realtime]
fifo_priority = 0
lock_memory = false
[safety]
arm_after_healthy_s = 0.2
[log]
path = "$WORK/flight.csv"
TOML
  "$BIN/mac-adapter" "$WORK/adapter.toml" > "$WORK/adapter.out" 2>&1 \
    || { cat "$WORK/adapter.out" >&2; exit 1; }
  wait "$SIM_PID" 2>/dev/null || true
  SIM_PID=
  echo "| $HZ Hz | discrete | $(summarise "$WORK/flight.csv") |"
done
