# Shared set-up steps for the project's commands (sourced, not run).

# Debian packages, installed when missing: the ones named, or with no argument those of the whole
# test command (TEST_DEBIAN_PACKAGES). Prints what it installs.
#   libclang-dev  the `fmi` crate's bindings (cosim-native, mac-adapter-sim)
#   mingw-w64     the win64 FMU binaries and the Windows importer
#   wine, wine64  running that importer on them (`wine`, the command, is its own package; wine64
#                 only recommends it)
TEST_DEBIAN_PACKAGES=(libclang-dev mingw-w64 wine wine64)
ensure_debian_packages() {
    local wanted=("$@")
    [ ${#wanted[@]} -gt 0 ] || wanted=("${TEST_DEBIAN_PACKAGES[@]}")
    local missing=()
    local pkg
    for pkg in "${wanted[@]}"; do
        dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
    done
    if [ ${#missing[@]} -gt 0 ]; then
        echo "== installing Debian packages: ${missing[*]}"
        if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
    fi
}

# The project's Python venv (.venv): the pinned packages of packaging/requirements-test.txt and
# the cosim package itself, installed editable (pyproject.toml). Reinstalled when any of those
# files changes: the stamp is their concatenation.
ensure_venv() {
    local stamp=.venv/.requirements
    if [ ! -x .venv/bin/python ]; then
        echo "== creating the Python venv .venv"
        python3 -m venv .venv
    fi
    if ! cat pyproject.toml packaging/requirements*.txt | cmp -s - "$stamp"; then
        echo "== installing Python packages and the cosim package (editable) into .venv"
        .venv/bin/pip install --quiet --disable-pip-version-check -r packaging/requirements-test.txt -e . ||
            return 1  # no stamp: the next call installs again
        cat pyproject.toml packaging/requirements*.txt >"$stamp"
    fi
}

# What the paper's experiment flies, and nothing more: the linux64 FMUs and the SSPs, built
# into dist/ by the host toolchain (no Debian package, no extra Rust target).
build_experiment_fmus() {
    echo "== building the linux64 FMUs and the SSPs (dist/)"
    bash packaging/build_fmus.sh --linux64
}

# What a linux sweep flies (the robustness map, the benchmarks): the linux64 FMUs, the SSPs and
# the native master (target/release/cosim-native; its importer's bindings need libclang-dev).
# No cross target, no cross compiler.
build_sweep_tools() {
    ensure_debian_packages libclang-dev
    build_experiment_fmus
    echo "== building the native master (target/release/cosim-native)"
    cargo build --release -p cosim-native
}

# Every FMU (linux64 and win64; the FMI 3.0 ones also aarch64-linux), every SSP, the in-process
# baseline and the native master, freshly built into dist/ and target/release/
# (packaging/build_fmus.sh without options). Needs ensure_aarch64_toolchain first.
build_fmus() {
    echo "== building the FMUs"
    ensure_rust_targets
    bash packaging/build_fmus.sh
}

# The Rust targets the FMUs are built for besides the host (win64 through mingw-w64).
ensure_rust_targets() {
    if ! rustup target list --installed | grep -qx x86_64-pc-windows-gnu; then
        echo "== adding the Rust target x86_64-pc-windows-gnu"
        rustup target add x86_64-pc-windows-gnu
    fi
}

# The native Rust master built for Windows: the importer the tests run under wine on the win64
# binaries. bindgen (for the fmi crate) needs clang's own headers next to mingw's.
build_windows_importer() {
    echo "== building the native master for Windows (test importer under wine)"
    local clang_include
    clang_include=$(ls -d /usr/lib/llvm-*/lib/clang/*/include | sort -V | tail -n1)
    BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-I$clang_include" \
        cargo build --release --target x86_64-pc-windows-gnu -p cosim-native
}

# The aarch64 cross builds (the FMI 3.0 FMUs' aarch64-linux binaries in packaging/build_fmus.sh,
# the companion computer's mac-adapter in crates/adapter/cross/aarch64-square.sh): the aarch64
# Rust target, its linker and sysroot (gcc-aarch64-linux-gnu), and qemu-user to run the binary.
ensure_aarch64_toolchain() {
    ensure_debian_packages gcc-aarch64-linux-gnu qemu-user
    if ! rustup target list --installed | grep -qx aarch64-unknown-linux-gnu; then
        echo "== adding the Rust target aarch64-unknown-linux-gnu"
        rustup target add aarch64-unknown-linux-gnu
    fi
}

# mdBook, pinned, for the book in docs/: built from crates.io once per machine into
# $MAC_TOOLS_DIR (default ~/.cache/mac/tools, outside the clone, so every clone reuses it; no
# search index, no server: the test command only renders), skipped when that version is already
# there. A debug build: it renders this book in well under a second and costs less than half the
# CPU time of a release build to compile.
MDBOOK_VERSION=0.5.4
MAC_TOOLS_DIR="${MAC_TOOLS_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/mac/tools}"
MDBOOK="$MAC_TOOLS_DIR/bin/mdbook"
ensure_mdbook() {
    if [ "$("$MDBOOK" --version 2>/dev/null)" != "mdbook v$MDBOOK_VERSION" ]; then
        echo "== installing mdbook $MDBOOK_VERSION into $MAC_TOOLS_DIR"
        cargo install mdbook --locked --no-default-features --debug --version "$MDBOOK_VERSION" \
            --root "$MAC_TOOLS_DIR"
    fi
}

# Renders the book (docs/ -> target/book; mdbook fails on a chapter file that SUMMARY.md names
# and that does not exist) and checks every relative link and #anchor in its sources.
build_book() {
    ensure_mdbook
    echo "== mdbook build docs"
    "$MDBOOK" build docs
    echo "== checking the book's links"
    .venv/bin/python docs/check_links.py docs/src
}

# The phase table of a long command: `phase NAME` ends the phase running and starts NAME;
# `start_phase_table` (once, first) prints on exit, also when a phase fails, each phase's wall
# time, the failed one marked, and the total.
PHASE_NAMES=()
PHASE_SECONDS=()
PHASE_RUNNING=""
PHASE_STARTED=0
phase() {
    end_phase
    PHASE_RUNNING=$1
    PHASE_STARTED=$SECONDS
    echo "==== phase: $1"
}
end_phase() {
    if [ -n "$PHASE_RUNNING" ]; then
        PHASE_NAMES+=("$PHASE_RUNNING")
        PHASE_SECONDS+=($((SECONDS - PHASE_STARTED)))
        PHASE_RUNNING=""
    fi
}
start_phase_table() {
    PHASE_TABLE_START=$SECONDS
    trap print_phase_table EXIT
}
print_phase_table() {
    local status=$?
    local failed="$PHASE_RUNNING"
    end_phase
    local i mark
    echo
    printf '%-34s %8s\n' "phase" "seconds"
    for i in "${!PHASE_NAMES[@]}"; do
        mark=""
        if [ "$status" -ne 0 ] && [ "${PHASE_NAMES[$i]}" = "$failed" ]; then mark="  FAILED"; fi
        printf '%-34s %8d%s\n' "${PHASE_NAMES[$i]}" "${PHASE_SECONDS[$i]}" "$mark"
    done
    printf '%-34s %8d  (%d min %02d s)%s\n' "total" "$((SECONDS - PHASE_TABLE_START))" \
        "$(((SECONDS - PHASE_TABLE_START) / 60))" "$(((SECONDS - PHASE_TABLE_START) % 60))" \
        "$([ "$status" -ne 0 ] && echo ", exit status $status")"
    exit "$status"
}
