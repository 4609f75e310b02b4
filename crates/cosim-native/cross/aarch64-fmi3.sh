#!/usr/bin/env bash
# The native master on aarch64 with the FMI 3.0 FMUs' aarch64-linux binaries: cross-compiles
# cosim-native for aarch64-unknown-linux-gnu (release), flies dist/PaperExperiment-fmi3.ssp with
# it under qemu-aarch64 (the FMUs load their binaries/aarch64-linux libraries), flies the same SSP
# with the x86_64 cosim-native (binaries/x86_64-linux), and compares every recorded output.
# Usage: crates/cosim-native/cross/aarch64-fmi3.sh [FLIGHT_S]   (default 93: the whole flight)
# Needs: dist/ from packaging/build_fmus.sh (all platforms), target/release/cosim-native (or
# $CARGO_TARGET_DIR/release/cosim-native), rustup target aarch64-unknown-linux-gnu, Debian
# gcc-aarch64-linux-gnu and qemu-user (packaging/lib/setup.sh: ensure_aarch64_toolchain).
set -euo pipefail
FLIGHT=${1:-93}
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
cd "$ROOT"
TARGET=aarch64-unknown-linux-gnu
SYSROOT=/usr/aarch64-linux-gnu
SSP=dist/PaperExperiment-fmi3.ssp
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
[ -f "$SSP" ] || { echo "$SSP is missing: packaging/build_fmus.sh writes it" >&2; exit 1; }
for fmu in MixingAdaptiveController QuadrotorPlant; do
    unzip -l "dist/$fmu-fmi3.fmu" "binaries/aarch64-linux/$fmu.so" > /dev/null ||
        { echo "dist/$fmu-fmi3.fmu has no aarch64-linux binary" >&2; exit 1; }
done

echo "-- building cosim-native for $TARGET (release, no LTO, 16 codegen units) and x86_64 (release)"
t0=$SECONDS
# As crates/adapter/cross/aarch64-square.sh and build_fmus.sh build for aarch64: release
# optimisation without LTO and with 16 codegen units, so the cross build uses both cores.
CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo build -q --release --target "$TARGET" -p cosim-native --bin cosim-native
cargo build -q --release -p cosim-native --bin cosim-native
ARM_BIN="$TARGET_DIR/$TARGET/release/cosim-native"
HOST_BIN="$TARGET_DIR/release/cosim-native"
readelf -h "$ARM_BIN" | grep -q 'Machine:.*AArch64' || { echo "$ARM_BIN is not an AArch64 binary" >&2; exit 1; }
echo "-- built [$((SECONDS - t0)) s]"

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# fly NAME COMMAND...: the SSP's flight, every Real and the Boolean output, as binary rows.
fly() {
    local name=$1; shift
    local t0=$SECONDS
    "$@" --ssp "$SSP" --stop-time "$FLIGHT" --format binary --out "$WORK/$name.bin" \
        > "$WORK/$name.out" 2> "$WORK/$name.err" || { cat "$WORK/$name.err" >&2; exit 1; }
    echo "-- $name: $(cat "$WORK/$name.out") [$((SECONDS - t0)) s]"
}

fly x86_64 "$HOST_BIN"
fly aarch64 qemu-aarch64 -L "$SYSROOT" "$ARM_BIN"

# What must agree, and why. Both flights run the same Rust code: IEEE-754 doubles, never a fused
# multiply-add (Rust does not contract a·b + c by itself), the same inputs, the same order of
# calls. What differs is libm: the FMUs call glibc's sin, cos, exp, atan2, ..., whose aarch64
# and x86_64 builds take different code paths and can round the last bit differently
# (docs/src/adapter/serial-aarch64-qball.md). In a co-simulation both the controller and the
# plant run on the one target, so such a last-bit difference feeds back through the closed
# loop and grows a little. The tolerance is the one the project documents for a closed-loop
# flight across libms (docs/src/fmi/index.md, tests/python/test_windows.py: win64 vs linux64):
# every output within 1e-6 of its own scale (max |a - b| / max |b|, a signal at round-off level
# taken at a 1e-6 scale). The script also reports how many columns are bit for bit identical.
# Measured (93 s): 14 of the 46 outputs bit for bit identical, the others within 2.2e-8 of their
# scale (the yaw rate psi_dot, at its 1e-6 floor), the first difference in u1 at t = 5.068 s;
# the aarch64 flight takes 6 s under qemu (17x real time), the cold cross build about 2 min.
python3 - "$WORK/x86_64.bin" "$WORK/aarch64.bin" "$FLIGHT" <<'PY'
import struct, sys

def read(path):
    data = open(path, "rb").read()
    end = data.index(b"\n")
    head = data[:end].decode().split(",")
    body = data[end + 1:]
    n = len(body) // 8
    values = struct.unpack(f"<{n}d", body)
    rows = n // len(head)
    cols = [values[i::len(head)] for i in range(len(head))]
    return head, rows, cols

ha, ra, a = read(sys.argv[1])
hb, rb, b = read(sys.argv[2])
assert ha == hb, "different columns"
assert ra == rb == round(float(sys.argv[3]) / 0.001), f"{ra} rows on x86_64, {rb} on aarch64"
assert a[0] == b[0], "different time grids"
identical, worst, worst_name, first = 0, 0.0, "", None
for name, x, y in zip(ha[1:], a[1:], b[1:]):
    if x == y:
        identical += 1
        continue
    scale = max(max(abs(v) for v in y), 1e-6)
    d = max(abs(p - q) for p, q in zip(x, y)) / scale
    k = next(k for k, (p, q) in enumerate(zip(x, y)) if p != q)
    if first is None or k < first[1]:
        first = (name, k)
    if d > worst:
        worst, worst_name = d, name
    if d > 1e-6:
        sys.exit(f"aarch64 differs from x86_64 in {name}: {d:.1e} of its scale (tolerance 1e-6)")
x = ha.index("x")
assert max(a[x]) - min(a[x]) > 0.9 or float(sys.argv[3]) < 20, "the square was not flown"
where = f"; first difference in {first[0]} at t = {first[1] * 0.001:.3f} s" if first else ""
print(f"-- aarch64 = x86_64: {ra} rows, {identical} of {len(ha) - 1} outputs bit for bit identical, "
      f"the others within {worst:.1e} of their scale ({worst_name or '-'}; tolerance 1e-6){where}")
PY
