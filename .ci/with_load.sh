#!/usr/bin/env bash
# Runs a command beside the load the test gate is proven under: two CPU hogs and one disk writer,
# each at `nice -n 19`. Starts the load, runs the command, always stops the load (also when the
# command fails or the script is interrupted), prints the command's wall time and exits with the
# command's status.
#
#   .ci/with_load.sh packaging/run_all_tests.sh
#   .ci/with_load.sh cargo test -p mac-adapter --test faults
#
# The disk writer rewrites a 256 MiB file in $LOAD_DIR (default: the system's temporary directory)
# with fsync, so it loads the disk, not the page cache.
set -uo pipefail
if [ $# -eq 0 ]; then
    echo "usage: $0 COMMAND [ARGS...]" >&2
    exit 2
fi

load_dir=$(mktemp -d "${LOAD_DIR:-${TMPDIR:-/tmp}}/with_load.XXXXXX")
load_pids=()
stop_load() {
    local pid
    for pid in "${load_pids[@]}"; do
        kill "$pid" 2>/dev/null
    done
    for pid in "${load_pids[@]}"; do
        wait "$pid" 2>/dev/null
    done
    load_pids=()
    rm -rf "$load_dir"
}
trap stop_load EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

for _ in 1 2; do
    nice -n 19 bash -c 'while :; do :; done' &
    load_pids+=($!)
done
# The writer's loop stops its dd too when it is stopped, so no write outlives the load.
nice -n 19 bash -c 'trap "kill \$writer 2>/dev/null; exit 0" TERM
    while :; do
        dd if=/dev/zero of="$1/disk-load" bs=1M count=256 conv=fsync status=none &
        writer=$!
        wait "$writer"
    done' _ "$load_dir" &
load_pids+=($!)
echo "with_load: 2 CPU hogs and 1 disk writer at nice 19 (pids ${load_pids[*]})" >&2

started=$SECONDS
"$@"
status=$?
elapsed=$((SECONDS - started))
stop_load
echo "with_load: '$*' exited with status $status after $elapsed s ($((elapsed / 60)) min $((elapsed % 60)) s)" >&2
exit "$status"
