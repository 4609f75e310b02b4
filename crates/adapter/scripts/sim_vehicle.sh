# Shared by the adapter's shell scripts (sourced, not run).

# start_sim_vehicle BINARY CONFIG OUT: starts mac-sim-vehicle in the background with CONFIG,
# its stdout in OUT, and waits (up to 10 s) for the address it listens on. Sets SIM_PID and
# SIM_ADDR; exits the script when the vehicle does not come up.
start_sim_vehicle() {
  "$1" "$2" > "$3" &
  SIM_PID=$!
  SIM_ADDR=
  for _ in $(seq 200); do
    SIM_ADDR=$(sed -n 's/^listening on //p' "$3")
    [ -n "$SIM_ADDR" ] && return 0
    sleep 0.05
  done
  echo "the simulated vehicle did not start (see $3)" >&2
  exit 1
}
