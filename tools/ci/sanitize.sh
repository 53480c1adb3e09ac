#!/usr/bin/env bash
# CI step (after tools/sag test): unit tests under sanitizers.
#   tools/ci/sanitize.sh [asan] [asan-mission] [asan-units] [asan-gcc] [tsan]
#   (asan, asan-mission and tsan when none is named, as CI runs them)
# asan:     ASan+UBSan with clang in the fuzz build folder (<build>-fuzz, QUADSAG_FUZZ=ON): the
#           libraries are compiled once for the fuzz targets and these tests: the bus, lcmreflect,
#           config, behavior, scenario, graph and supervisor unit tests and the hostile-datagram
#           test (asan_targets below).
# asan-mission: in the same clang folder, the six processes, the simulator and the runner, and
#           the lockstep bottle mission through them (CTest e2e_grasp_bottle_ground).
# asan-units: in the same clang folder, the unit tests asan leaves out (arm control, locomotion,
#           model, servoing, grasping, perception, render, codec, the node and world tests): not
#           in CI by default (its time), see README "Sanitizers and fuzzing".
# asan-gcc: the same tests with gcc, QUADSAG_SANITIZE=ON, in <build>-asan (slower to build).
# tsan:     gcc, QUADSAG_SANITIZE=thread, in <build>-tsan: the bus and launcher tests.
# <build> is $QUADSAG_BUILD_DIR or <repo>/build. Tests run in a private network namespace
# (tools/isolated), as in tools/sag test. Prints each step's time.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
base="${QUADSAG_BUILD_DIR:-$repo/build}"
jobs="${QUADSAG_JOBS:-$(nproc)}"
steps=("$@")
[[ ${#steps[@]} -gt 0 ]] || steps=(asan asan-mission tsan)

# Measured clean under ASan+UBSan (README). The six processes and the simulator run under it in
# asan-mission (the lockstep bottle mission). Not yet run under ASan as unit tests:
# arm_control_test, locomotion_unit_test, model_*_test, servoing_test, grasping_test,
# perception_test, render_test, the arm, trunk and detector node tests.
asan_targets=(behavior_allocation_test behavior_blackboard_test behavior_control_nodes_test
  behavior_decorator_nodes_test behavior_loader_errors_test behavior_sag_tree_test
  behavior_xml_test bus_test config_test lcmreflect_test supervisor_test scenario_test
  launcher_graph_test hostile_subscriber_test replay_log_io_test quadsag_keygen)
# The clang build also holds the fuzz targets: CTest replays their committed corpora under ASan.
fuzz_targets=()
for t in $("$repo/tools/fuzz/run.sh" --list); do fuzz_targets+=("fuzz_$t"); done
asan_unit_targets=(arm_control_test locomotion_unit_test locomotion_allocation_test
  model_arm_test model_leg_test model_description_test model_allocation_test servoing_test
  grasping_test perception_test render_test render_allocation_test camera_codec_test
  arm_controller_node_test trunk_controller_node_test detector_node_test grasp_generator_node_test
  sim_world_test sim_node_test scenario_distribution_test driver_checks_test)
tsan_targets=(bus_test launcher_graph_test launcher_integration_test quadsag_launch quadsag_keygen
  quadsag_heartbeat_node)
# Script tests (missions, golden replays, packaging) need programs not built here; tests of
# executables not built are listed by CTest as *_NOT_BUILT.
# LauncherTest.DemoGraphRuns starts the whole demo graph (the simulator and every process).
skip='_NOT_BUILT|^(driver_check_simulator|estop_simulator|e2e_|faults_|grasp_sim_|logtools_integration|package_consumer|replay_golden_)|^LauncherTest[.]DemoGraphRuns$'

# run_step NAME DIR CMAKE_ARGS -- TARGETS...: configure once, build the targets, run their tests
# (the tests CTest selects with the arguments in `select`: by default all but `skip`).
run_step() {
  local name="$1" dir="$2" start=$SECONDS status=0 args=()
  shift 2
  while [[ "$1" != -- ]]; do args+=("$1"); shift; done
  shift
  echo "ci sanitize $name: $# targets in $dir"
  if [[ ! -f "$dir/build.ninja" ]]; then
    # Files and lines are what a sanitizer report needs: -g1 (arm_model.cpp: 19 s against 29 s).
    cmake -S "$repo" -B "$dir" -G Ninja -DQUADSAG_DEBUG_INFO="${QUADSAG_DEBUG_INFO:-lines}" \
      "${args[@]}" >/dev/null || return 2
  fi
  nice -n 10 cmake --build "$dir" -j "$jobs" --target "$@" || return 2
  echo "ci sanitize $name: built in $((SECONDS - start)) s"
  (cd "$dir" && "$repo/tools/isolated" ctest --output-on-failure -j "$jobs" --timeout 600 \
     "${select[@]}" ${QUADSAG_SANITIZE_CTEST_ARGS:-}) || status=$?
  echo "ci sanitize $name: $((SECONDS - start)) s in all; exit $status"
  return "$status"
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
clang_dir="${QUADSAG_FUZZ_BUILD_DIR:-$base-fuzz}"
cxx="$(command -v clang++-14 || command -v clang++ || echo clang++)"
cc="$(command -v clang-14 || command -v clang || echo clang)"
result=0
for step in "${steps[@]}"; do
  select=(-E "$skip")
  case "$step" in
    asan) run_step asan "$clang_dir" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
            -DQUADSAG_FUZZ=ON -- "${asan_targets[@]}" "${fuzz_targets[@]}" || result=1 ;;
    asan-mission) select=(-R '^e2e_grasp_bottle_ground$')
            run_step asan-mission "$clang_dir" -DCMAKE_CXX_COMPILER="$cxx" \
            -DCMAKE_C_COMPILER="$cc" -DQUADSAG_FUZZ=ON -- quadsag_run || result=1 ;;
    asan-units) run_step asan-units "$clang_dir" -DCMAKE_CXX_COMPILER="$cxx" \
            -DCMAKE_C_COMPILER="$cc" -DQUADSAG_FUZZ=ON -- "${asan_unit_targets[@]}" || result=1 ;;
    asan-gcc) run_step asan-gcc "$base-asan" -DQUADSAG_SANITIZE=ON \
                -DQUADSAG_WERROR="${QUADSAG_WERROR:-OFF}" -- "${asan_targets[@]}" || result=1 ;;
    tsan) run_step tsan "$base-tsan" -DQUADSAG_SANITIZE=thread \
            -DQUADSAG_WERROR="${QUADSAG_WERROR:-OFF}" -- "${tsan_targets[@]}" || result=1 ;;
    *) echo "sanitize: unknown step '$step' (asan, asan-mission, asan-units, asan-gcc, tsan)" >&2; exit 2 ;;
  esac
done
exit "$result"
