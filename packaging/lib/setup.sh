# Shared set-up steps for the project's commands (sourced, not run).

# Debian packages the build needs: libclang for the `fmi` crate's bindings, mingw-w64 for the
# win64 FMU binaries; and the tests: wine to run a Windows importer on them (`wine`, the
# command, is its own package; wine64 only recommends it).
ensure_debian_packages() {
    local missing=()
    local pkg
    for pkg in libclang-dev mingw-w64 wine wine64 "$@"; do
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
    echo "== building the linux64 FMUs and the SSPs"
    bash packaging/build_fmus.sh --linux64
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

# mdBook, pinned, for the book in docs/: built from crates.io into the project-local, git-ignored
# .tools/ (no search index, no server: the test command only renders), skipped when that version
# is already there. A debug build: it renders this book in well under a second and costs less
# than half the CPU time of a release build to compile.
MDBOOK_VERSION=0.5.4
ensure_mdbook() {
    if [ "$(.tools/bin/mdbook --version 2>/dev/null)" != "mdbook v$MDBOOK_VERSION" ]; then
        echo "== installing mdbook $MDBOOK_VERSION into .tools/"
        cargo install mdbook --locked --no-default-features --debug --version "$MDBOOK_VERSION" --root .tools
    fi
}

# Renders the book (docs/ -> target/book; mdbook fails on a chapter file that SUMMARY.md names
# and that does not exist) and checks every relative link and #anchor in its sources.
build_book() {
    ensure_mdbook
    echo "== mdbook build docs"
    .tools/bin/mdbook build docs
    echo "== checking the book's links"
    .venv/bin/python docs/check_links.py docs/src
}
