#!/usr/bin/env bash
# The companion-computer build: cross-compiles mac-adapter for aarch64-unknown-linux-gnu
# (release), flies the paper's lockstep square with it under qemu-aarch64 against the x86_64
# simulated vehicle over loopback, flies the same square with the x86_64 mac-adapter, and
# compares the two flight logs column by column (all but the timing columns).
# Usage: crates/adapter/cross/aarch64-square.sh [FLIGHT_S]   (default: the whole 93 s square)
# Needs: rustup target aarch64-unknown-linux-gnu, Debian gcc-aarch64-linux-gnu and qemu-user
# (packaging/lib/setup.sh: ensure_aarch64_toolchain).
set -euo pipefail
FLIGHT=${1:-93}
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
cd "$ROOT"
source crates/adapter/scripts/sim_vehicle.sh
TARGET=aarch64-unknown-linux-gnu
SYSROOT=/usr/aarch64-linux-gnu
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
# The shared target directory: the host's build scripts and proc macros (serde_derive, …) are
# reused from the release build of the FMUs; aarch64 artifacts go to target/aarch64-unknown-linux-gnu.
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"

echo "-- building mac-adapter for $TARGET (release) and the x86_64 binaries (debug)"
# Release optimisation, but no LTO and 16 codegen units: the cross build then uses both cores and
# stays within the test command's time budget (these apply to the aarch64 crates only; build
# scripts and proc macros keep their build-override profile).
CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo build -q --release --target "$TARGET" -p mac-adapter --bin mac-adapter
cargo build -q -p mac-adapter --bin mac-adapter -p mac-adapter-sim --bin mac-sim-vehicle
ARM_BIN="$TARGET_DIR/$TARGET/release/mac-adapter"
HOST_DIR="$TARGET_DIR/debug"
readelf -h "$ARM_BIN" | grep -q 'Machine:.*AArch64' || { echo "$ARM_BIN is not an AArch64 binary" >&2; exit 1; }

WORK=$(mktemp -d)
SIM_PID=""
cleanup() { [ -n "$SIM_PID" ] && kill "$SIM_PID" 2>/dev/null || true; rm -rf "$WORK"; }
trap cleanup EXIT

# fly NAME ADAPTER_COMMAND...: one lockstep square against a fresh simulated vehicle.
fly() {
  local name=$1; shift
  printf 'bind = "127.0.0.1:0"\nmode = "lockstep"\nidle_timeout_s = 2.0\nmax_run_s = 600.0\n' > "$WORK/sim.toml"
  start_sim_vehicle "$HOST_DIR/mac-sim-vehicle" "$WORK/sim.toml" "$WORK/sim-$name.out"
  cat > "$WORK/adapter.toml" <<TOML
[controller]
reference = "paper_square"
[vehicle]
kind = "mavlink"
[vehicle.mavlink]
remote = "$SIM_ADDR"
[loop]
mode = "lockstep"
flight_s = $FLIGHT
max_run_s = $((FLIGHT + 10))
[realtime]
fifo_priority = 0
lock_memory = false
[safety]
arm_after_healthy_s = 0.05
[log]
path = "$WORK/$name.csv"
TOML
  local t0=$SECONDS
  "$@" "$WORK/adapter.toml" > "$WORK/$name.report" 2> "$WORK/$name.err" || {
    cat "$WORK/$name.err" >&2; exit 1; }
  wait "$SIM_PID" || true
  SIM_PID=""
  echo "-- $name: $(head -n1 "$WORK/$name.report") [$((SECONDS - t0)) s]"
}

fly x86_64 "$HOST_DIR/mac-adapter"
fly aarch64 qemu-aarch64 -L "$SYSROOT" "$ARM_BIN"

# What must agree, and why. The vehicle is the same x86_64 process; the controller is IEEE-754
# double arithmetic without fused multiply-add (Rust never contracts a·b + c by itself). The
# log holds f32 values, as the wire does. Measured: every column is identical (states, estimates,
# mixing weights, modes, and pwm_sent, i.e. the vehicle received bit-identical commands all
# flight long) except the controller's virtual inputs u_theta, u_phi, u_z, u_psi, which differ
# by round-off (|Δ| ≤ 2e-14 on values of 1e-2; first after ~5 s): last-bit differences of the
# two targets' libm (glibc picks other exp/atan2 code paths on x86_64). They stay below the f32
# resolution of a PWM command (3e-8 at hover), so no command differs. Tolerance: those four
# columns within 1e-12 absolute, everything else exact.
python3 - "$WORK/x86_64.csv" "$WORK/aarch64.csv" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
head = a[0]
assert head == b[0], "different columns"
timing = {"lateness_us", "compute_us"}
round_off = {"u_theta", "u_phi", "u_z", "u_psi"}
assert round_off <= set(head), f"missing columns: {round_off - set(head)}"
assert len(a) == len(b), f"{len(a) - 1} rows on x86_64, {len(b) - 1} on aarch64"
worst = 0.0
for r, (x, y) in enumerate(zip(a[1:], b[1:])):
    for i, c in enumerate(head):
        if c in timing or x[i] == y[i]:
            continue
        d = abs(float(x[i]) - float(y[i]))
        if c not in round_off or d > 1e-12:
            sys.exit(f"aarch64 differs from x86_64 at row {r}, column {c}: {x[i]} vs {y[i]}")
        worst = max(worst, d)
flying = sum(1 for r in a[1:] if r[head.index("mode")] == "2")
print(f"-- aarch64 = x86_64: {len(a) - 1} rows ({flying} flying), every command and state "
      f"identical; virtual inputs within {worst:.1e} (tolerance 1e-12)")
PY
