#!/usr/bin/env bash
# `sag estop` against the real simulator process: ENGAGE is confirmed by the driver's repeat
# (exit 0), --reset by its RELEASED (exit 0); with no such driver both say so (exit 3). Runs
# inside tools/isolated (CTest starts it so), on its own LCM port.
#   run_estop_test.sh SIMULATOR ESTOP WORK_DIR
set -uo pipefail
sim="$1" estop="$2" work="$3"
mkdir -p "$work"
url="udpm://239.255.76.67:$((30000 + $$ % 20000))?ttl=0&recv_buf_size=4194304"
failures=0
"$sim" --scenario bottle_ground --realtime --no-camera --lcm-url "$url" > "$work/sim.log" 2>&1 &
sim_pid=$!
trap 'kill -9 "$sim_pid" 2>/dev/null' EXIT
sleep 2

# expect NAME STATUS TEXT ARGS...: runs the tool, checks its exit status and output.
expect() {
  local name="$1" want_status="$2" want_text="$3"; shift 3
  "$estop" --lcm-url "$url" "$@" > "$work/$name.out" 2>&1
  local status=$?
  echo "---- $name (exit $status)"; cat "$work/$name.out"
  if [[ "$status" != "$want_status" ]]; then
    echo "FAILED: $name: exit status $status, expected $want_status"; failures=$((failures + 1))
  fi
  if ! grep -qE -- "$want_text" "$work/$name.out"; then
    echo "FAILED: $name: no line matching '$want_text'"; failures=$((failures + 1))
  fi
}

expect engage 0 "^E-stop engaged: 'sim' latched it" --reason "estop test"
expect other_driver 3 "'robot' did not confirm" --driver-name robot --timeout 0.3
expect reset 0 "^E-stop released by 'sim'" --reset
expect bad_usage 2 "--timeout needs" --timeout -1
kill -INT "$sim_pid"; wait "$sim_pid" 2>/dev/null
grep -q "E-stop engaged by 'sag estop@" "$work/sim.log" ||
  { echo "FAILED: the simulator did not log the E-stop"; failures=$((failures + 1)); }
grep -q "E-stop released" "$work/sim.log" ||
  { echo "FAILED: the simulator did not log the release"; failures=$((failures + 1)); }
exit $((failures > 0))
