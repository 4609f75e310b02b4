#!/usr/bin/env bash
# The MAVLink half of the README's rate table: the paper's 93 s square in lockstep
# over MAVLink/UDP on loopback against mac-sim-vehicle, with the vehicle's state period = the
# controller's sample_period (100, 250, 500, 1000 Hz), design = "discrete". Prints a Markdown
# table of x-y RMS, z RMS, max tilt and saturation, read from each flight log's flying rows
# (the same definitions as mixing_adaptive::closed_loop::summarise). Then the delay-aware
# design: the vehicle applies every command (and answers TIMESYNC) a delay after it arrives;
# the adapter designed for that delay flies with the vehicle's delay at 0, at the design's and
# one sample more, and with command_delay = "auto" it measures the delay itself.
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
  python3 - "$@" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r["mode"]) == 2.0]
f = lambda r, k: float(r[k])
n = len(rows)
xy = math.sqrt(sum((f(r, "m_x") - f(r, "ref_x")) ** 2 + (f(r, "m_y") - f(r, "ref_y")) ** 2 for r in rows) / n)
z = math.sqrt(sum((f(r, "m_z") - f(r, "ref_z")) ** 2 for r in rows) / n)
tilt = max(math.acos(max(-1.0, min(1.0, math.cos(f(r, "m_theta")) * math.cos(f(r, "m_phi"))))) for r in rows)
sat = sum(f(r, "saturated") != 0.0 for r in rows) / n
last = rows[-1]
err = lambda hat: 100 * (hat / (1 / 0.03) - 1)
if len(sys.argv) > 2:
    print(f"{1e3 * xy:.2f} | {1e3 * z:.3f} | {err(f(last, 'alpha_hat_pitch')):+.2f} % / {err(f(last, 'alpha_hat_roll')):+.2f} %")
else:
    print(f"{1e3 * xy:.2f} | {1e3 * z:.3f} | {math.degrees(tilt):.2f} | {100 * sat:.1f} %")
PY
}

# One lockstep flight of the square: rate (Hz), the vehicle's command delay (s), the
# adapter's command_delay line (empty: "auto"). Leaves the log in $WORK/flight.csv.
fly() {
  local hz=$1 vehicle_delay=$2 delay_line=$3 ts
  ts=$(python3 -c "print(1 / $hz)")
  cat > "$WORK/sim.toml" <<TOML
bind = "127.0.0.1:0"
mode = "lockstep"
sample_period = $ts
idle_timeout_s = 1.0
max_run_s = 300
[physics.plant]
command_delay = $vehicle_delay
TOML
  start_sim_vehicle "$BIN/mac-sim-vehicle" "$WORK/sim.toml" "$WORK/sim.out"
  cat > "$WORK/adapter.toml" <<TOML
[controller]
reference = "paper_square"
sample_period = $ts
design = "discrete"
$delay_line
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
  local status=0
  "$BIN/mac-adapter" "$WORK/adapter.toml" > "$WORK/adapter.out" 2>&1 || status=$?
  wait "$SIM_PID" 2>/dev/null || true
  SIM_PID=
  return $status
}

echo "| state rate | design | x-y RMS (mm) | z RMS (mm) | max tilt (deg) | saturated |"
echo "|---:|---|---:|---:|---:|---:|"
for HZ in 100 250 500 1000; do
  fly "$HZ" 0 "command_delay = 0" || { cat "$WORK/adapter.out" >&2; exit 1; }
  echo "| $HZ Hz | discrete | $(summarise "$WORK/flight.csv") |"
done
echo
echo "| state rate | designed for | vehicle's delay | x-y RMS (mm) | z RMS (mm) | 1/J estimate error at the end, pitch / roll |"
echo "|---:|---:|---:|---:|---:|---:|"
for ROW in "100 3" "250 3" "500 5" "1000 10"; do
  set -- $ROW
  HZ=$1 D=$2
  for ACTUAL in 0 "$D" $((D + 1)) auto; do
    if [ "$ACTUAL" = auto ]; then
      VEHICLE=$(python3 -c "print($D / $HZ)")
      LINE=""
    else
      VEHICLE=$(python3 -c "print($ACTUAL / $HZ)")
      LINE="command_delay = $(python3 -c "print($D / $HZ)")"
    fi
    if fly "$HZ" "$VEHICLE" "$LINE"; then
      DESIGN=$(sed -n 's/.*designed for \([0-9]*\) samples.*/\1/p' "$WORK/adapter.out")
      [ "$ACTUAL" = auto ] && DESIGN="auto: $DESIGN"
      MS=$(python3 -c "print(f'{1e3 * $VEHICLE:.0f} ms')")
      echo "| $HZ Hz | $DESIGN | $MS | $(summarise "$WORK/flight.csv" estimate) |"
    else
      echo "| $HZ Hz | $D | $VEHICLE s | refused or failed: $(tail -n 1 "$WORK/adapter.out") | | |"
    fi
  done
done
