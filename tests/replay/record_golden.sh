#!/usr/bin/env bash
# Re-records the golden logs in tests/data/ (after an intended change of a controller or the
# simulator; for a change of one node only, `tools/sag replay LOG --node NODE --update` is
# enough). Runs the full SAG graph in lockstep (with --realtime also once in realtime) inside a private network
# namespace, then keeps each node's inputs and outputs for a short window with only the states
# the node answered (quadsag_replay trim), so the logs stay small.
#   tests/replay/record_golden.sh [BUILD_DIR] [--realtime]   (default: $QUADSAG_BUILD_DIR or
#   build/; --realtime also re-records the realtime log, see below)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-${QUADSAG_BUILD_DIR:-$repo/build}}"
bin="$build/bin"
data="$repo/tests/data"
for tool in quadsag_launch quadsag_replay quadsag_simulator quadsag_trunk_controller \
            quadsag_arm_controller quadsag_supervisor quadsag_detector quadsag_grasp_generator; do
  [[ -x "$bin/$tool" ]] || { echo "record_golden: no $bin/$tool (build it first)" >&2; exit 2; }
done
export PATH="$bin:$PATH"
work="$(mktemp -d /tmp/quadsag-golden-XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$repo"

# record NAME MODE WALL_SECONDS: the sim graph with the bottle-on-the-ground scenario.
record() {
  local name="$1" mode="$2" seconds="$3"
  sed -e "s/--lockstep\]/--$mode]/" configs/graphs/sim.yaml > "$work/$name.yaml"
  "$bin/quadsag_launch" "$work/$name.yaml" --isolated --record --duration "$seconds" \
    --run-dir "$work/$name" --no-color > "$work/$name.out" 2>&1 ||
    { tail -n 30 "$work/$name.out" >&2; echo "record_golden: the $name run failed" >&2; exit 1; }
  echo "$work/$name/bus.lcmlog"
}

# Check the result with `ctest -L replay` before committing: the trim keeps only the last copies
# of the simulator's repeated first state, and once (2026-12-13) a trunk controller recording
# then did not replay from its start; keep the previous log of a node whose code did not change.
lockstep="$(record lockstep lockstep 40)"
# The graph beside the logs: a replay takes each node's options (the supervisor's --target) from it.
cp configs/graphs/sim.yaml "$data/graph.yaml"
# Windows from the start (a node's state depends on all it saw before): the trunk and arm
# controllers for the first seconds (standing, search), the supervisor for longer (50 Hz).
"$bin/quadsag_replay" trim "$lockstep" "$data/bottle_ground_trunk_controller.lcmlog" \
  --node trunk_controller --to 3
"$bin/quadsag_replay" trim "$lockstep" "$data/bottle_ground_arm_controller.lcmlog" \
  --node arm_controller --to 1.5
"$bin/quadsag_replay" trim "$lockstep" "$data/bottle_ground_supervisor.lcmlog" \
  --node supervisor --to 18
# The realtime log only with --realtime: in a realtime run the logger and the controller receive
# the datagrams separately, so a recording can hold a BASE_COMMAND on the other side of a
# ROBOT_STATE than the process saw, and a replay of it differs (seen: 1.5e-9 to 0.8 N m). Keep a
# recording that replays within ReplayTest.RealtimeLogReplays' tolerance.
if [[ "${2:-}" == --realtime ]]; then
  realtime="$(record realtime realtime 12)"
  "$bin/quadsag_replay" trim "$realtime" "$data/bottle_ground_realtime_trunk_controller.lcmlog" \
    --node trunk_controller --to 2
fi
ls -l "$data"
