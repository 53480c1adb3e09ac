#!/usr/bin/env bash
# The conformance check against the real simulator process: passes as configured, fails with
# the right message when the simulator publishes every other state (--state-decimation 2), runs
# without its watchdog (--no-watchdog) or ignores the E-stop (--no-estop). Runs inside
# tools/isolated (CTest starts it so);
# its own LCM port keeps it apart from other tests in the same namespace.
#   run_driver_check_test.sh SIMULATOR DRIVER_CHECK WORK_DIR
set -uo pipefail
sim="$1" check="$2" work="$3"
mkdir -p "$work"
url="udpm://239.255.76.67:$((30000 + $$ % 20000))?ttl=0&recv_buf_size=4194304"
failures=0
sim_pid=""
trap '[[ -n "$sim_pid" ]] && kill -9 "$sim_pid" 2>/dev/null' EXIT

# run_case NAME EXPECTED_STATUS EXPECTED_TEXT [SIMULATOR FLAGS...]
run_case() {
  local name="$1" want_status="$2" want_text="$3"; shift 3
  "$sim" --scenario bottle_ground --realtime --lcm-url "$url" "$@" > "$work/$name.sim.log" 2>&1 &
  sim_pid=$!
  sleep 2  # loads the scene and starts publishing
  # A generous rate tolerance: the 2-core CI machine is noisy; a halved rate is still far out.
  "$check" --lcm-url "$url" --duration 2 --rate-tolerance 0.25 > "$work/$name.out" 2>&1
  local status=$?
  kill -INT "$sim_pid"; wait "$sim_pid" 2>/dev/null; sim_pid=""
  echo "---- $name (exit $status)"; cat "$work/$name.out"
  if [[ "$status" != "$want_status" ]]; then
    echo "FAILED: $name: exit status $status, expected $want_status"; failures=$((failures + 1))
  fi
  if ! grep -qE -- "$want_text" "$work/$name.out"; then
    echo "FAILED: $name: no line matching '$want_text'"; failures=$((failures + 1))
  fi
}

run_case conforming 0 "^driver-check: ([0-9]+) of \1 checks passed"
run_case broken_rate 1 "^FAIL  ROBOT_STATE rate .*median period 2\.000 ms" --state-decimation 2
run_case no_watchdog 1 "^FAIL  legs watchdog .*does not go to damping" --no-watchdog
run_case no_estop 1 "^FAIL  E-stop engage .*does not obey ESTOP" --no-estop
exit $((failures > 0))
