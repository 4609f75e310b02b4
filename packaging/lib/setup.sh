# Shared set-up steps for the project's commands (sourced, not run).

# Debian packages the build needs: libclang for the `fmi` crate's bindings.
ensure_debian_packages() {
    local missing=()
    dpkg -s libclang-dev >/dev/null 2>&1 || missing+=(libclang-dev)
    if [ ${#missing[@]} -gt 0 ]; then
        echo "== installing Debian packages: ${missing[*]}"
        if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
    fi
}

# The project's Python venv (.venv) with packaging/requirements.txt; reinstalled when the
# requirements change.
ensure_venv() {
    local stamp=.venv/.requirements
    if [ ! -x .venv/bin/python ]; then
        echo "== creating the Python venv .venv"
        python3 -m venv .venv
    fi
    if ! cmp -s packaging/requirements.txt "$stamp"; then
        echo "== installing Python packages into .venv"
        .venv/bin/pip install --quiet --disable-pip-version-check -r packaging/requirements.txt
        cp packaging/requirements.txt "$stamp"
    fi
}

# Both FMUs and the SSP, freshly built into dist/.
build_fmus() {
    echo "== building the FMUs"
    bash packaging/build_fmus.sh
}
