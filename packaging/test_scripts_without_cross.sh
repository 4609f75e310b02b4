#!/usr/bin/env bash
# Checks that the documented commands which need no cross toolchain work on a machine that has
# none: shims first on PATH hide the Rust targets besides the host's (rustup lists none and adds
# none; cargo refuses any --target but the host), the cross compilers, wine and qemu, and the
# Debian packages that bring them (dpkg reports them missing, apt-get installs nothing). Then it
# runs, shortened, the commands a newcomer runs after the README's main command:
#   packaging/run_paper_experiment.sh   (1 s of flight, no figures)
#   packaging/robustness_map.sh         (2 values of 1/J x 8 controllers x 1 seed, 1 s each)
#   packaging/build_adapter.sh --debug
# Cheap after the test command's builds, which it reuses (same commands, same features). dist/
# is set aside while they run (the paper's experiment repackages the linux64 FMUs only) and put
# back afterwards; their outputs go to a temporary directory.
set -euo pipefail
cd "$(dirname "$0")/.."

work=$(mktemp -d)
shims="$work/shims"
mkdir -p "$shims"
restore() {
    if [ -d "$work/dist" ]; then
        rm -rf dist
        mv "$work/dist" dist
    fi
    rm -rf "$work"
}
trap restore EXIT

host=$(rustc -vV | sed -n 's/^host: //p')
real_path=$PATH
real_cargo=$(command -v cargo)
real_rustup=$(command -v rustup)
real_dpkg=$(command -v dpkg)

cat > "$shims/rustup" <<SHIM
#!/usr/bin/env bash
# rustup on a machine with the host target only.
if [ "\$1 \$2" = "target list" ]; then
    "$real_rustup" "\$@" | grep -x '$host\( (installed)\)\?' || true
    exit 0
fi
if [ "\$1 \$2" = "target add" ]; then
    echo "rustup (test shim): no target can be added here" >&2
    exit 1
fi
exec "$real_rustup" "\$@"
SHIM

cat > "$shims/cargo" <<SHIM
#!/usr/bin/env bash
# cargo on a machine with the host target only: a cross build fails as it does there.
next_is_target=0
for arg in "\$@"; do
    target=""
    if [ "\$next_is_target" -eq 1 ]; then target=\$arg; next_is_target=0; fi
    case "\$arg" in
        --target) next_is_target=1 ;;
        --target=*) target=\${arg#--target=} ;;
    esac
    if [ -n "\$target" ] && [ "\$target" != "$host" ]; then
        echo "error[E0463]: can't find crate for 'std' (cargo test shim: the target \$target is not installed)" >&2
        exit 101
    fi
done
exec "$real_cargo" "\$@"
SHIM

hidden_packages="mingw-w64 wine wine64 gcc-aarch64-linux-gnu qemu-user"
cat > "$shims/dpkg" <<SHIM
#!/usr/bin/env bash
# dpkg on a machine without the cross toolchains' packages.
for arg in "\$@"; do
    for pkg in $hidden_packages; do
        [ "\$arg" = "\$pkg" ] && exit 1
    done
done
exec "$real_dpkg" "\$@"
SHIM

for tool in apt-get sudo; do
    printf '#!/usr/bin/env bash\necho "%s (test shim): nothing can be installed here: $*" >&2\nexit 100\n' \
        "$tool" > "$shims/$tool"
done
for tool in aarch64-linux-gnu-gcc x86_64-w64-mingw32-gcc x86_64-w64-mingw32-objdump wine wine64 \
    qemu-aarch64; do
    printf '#!/usr/bin/env bash\necho "%s: command not found (test shim)" >&2\nexit 127\n' \
        "$tool" > "$shims/$tool"
done
chmod +x "$shims"/*
export PATH="$shims:$real_path"

if [ -d dist ]; then mv dist "$work/dist"; fi

echo "-- without cross toolchains: packaging/run_paper_experiment.sh"
bash packaging/run_paper_experiment.sh --stop-time 1 --no-plots --out "$work/out"
[ -s "$work/out/paper_experiment.csv" ] || { echo "no paper_experiment.csv" >&2; exit 1; }

echo "-- without cross toolchains: packaging/robustness_map.sh"
bash packaging/robustness_map.sh --points 2 --seeds 1 --stop-time 1 --workers 1 --no-progress \
    --out "$work/map.parquet" --figure "$work/map.png"
[ -s "$work/map.png" ] || { echo "no robustness map figure" >&2; exit 1; }

echo "-- without cross toolchains: packaging/build_adapter.sh --debug"
bash packaging/build_adapter.sh --debug

echo "-- the documented commands work without cross toolchains"
