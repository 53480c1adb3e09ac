# Faults: crashed and stalled processes are survived (tools/launcher restarts, the simulator's
# lockstep drops and takes back a participant, the trunk controller stands up from a sag), and
# the runner's fault injection (quadsag_run run --inject). Label `faults`; the full-mission cases
# take 15-40 s of wall time each.

# A controller (re)started with the trunk sagged in damping stands the robot up again.
quadsag_add_test(faults_stand_up_sim_test SOURCES stand_up_sim_test.cpp
  DEPS quadsag_locomotion_sim_harness LABELS faults TIMEOUT 300)

# The launcher's heartbeat watchdog and its single, ordered stop (real processes).
quadsag_add_test(faults_launcher_test SOURCES launcher_faults_test.cpp
  DEPS quadsag::lcmtypes LABELS faults TIMEOUT 120)
if(TARGET faults_launcher_test)
  add_dependencies(faults_launcher_test quadsag_launch quadsag_heartbeat_node)
  target_compile_definitions(faults_launcher_test PRIVATE
    QUADSAG_LAUNCH="$<TARGET_FILE:quadsag_launch>"
    QUADSAG_HEARTBEAT_NODE="$<TARGET_FILE:quadsag_heartbeat_node>")
endif()

if(BUILD_TESTING AND TARGET quadsag_run)
  # The simulator killed: a clear error, and a log that ends cleanly.
  quadsag_add_test(faults_sim_death_test SOURCES sim_death_test.cpp
    DEPS quadsag_run_support PkgConfig::LCM LABELS faults TIMEOUT 300)
  if(TARGET faults_sim_death_test)
    add_dependencies(faults_sim_death_test quadsag_run)
    target_compile_definitions(faults_sim_death_test PRIVATE
      QUADSAG_RUN="$<TARGET_FILE:quadsag_run>"
      QUADSAG_FAULTS_DIR="${PROJECT_BINARY_DIR}/faults")
  endif()

  # The matrix: full lockstep missions of the bottle on the ground with one fault each; each
  # passes only when the bottle is grasped (exit 0). Run folders in <build>/faults/<case>.
  # Three cases are in every test run (tools/sag test, CI); the others (40-60 s of wall time)
  # only with `ctest -C faults -L faults`. No stall case yet: a stall of the arm controller
  # grasped in 2 of 3 runs at 2 s and 1 of 2 at 0.2 s (see the README, "Fault injection").
  set(scenario ${PROJECT_SOURCE_DIR}/configs/scenarios/thesis/grasp_bottle_ground.yaml)
  # Sim times inside the phases of an undisturbed run of this scenario: approach 0.56-5.64 s,
  # grasp 5.64-15.74 s (held from 15.74 s).
  set(APPROACH_T 3)
  set(GRASP_T 9)
  # Bus faults: malformed ROBOT_STATE at 100 Hz (in every test run: it once made the robot fall),
  # malformed CAMERA (it reset the detector's clock) and a ROBOT_STATE stamped 1000 s ahead.
  # The E-stop (in every test run): engaged in the approach, reset 2 s later; the robot sits
  # down in the damping, stands up and the mission starts over and grasps.
  foreach(case
      "kill_trunk_in_approach|kill:trunk_controller@@APPROACH_T@"
      "garbage_robot_state|garbage:ROBOT_STATE@100"
      "kill_supervisor_in_grasp|kill:supervisor@@GRASP_T@"
      "garbage_camera|garbage:CAMERA@100"
      "clock_robot_state|clock:ROBOT_STATE@@APPROACH_T@"
      "estop_in_approach|estop:@APPROACH_T@+2")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 spec)
    string(CONFIGURE "${spec}" spec @ONLY)
    if(name STREQUAL "kill_trunk_in_approach" OR name STREQUAL "garbage_robot_state" OR
       name STREQUAL "estop_in_approach")
      set(configurations "")
    else()
      set(configurations CONFIGURATIONS faults)
    endif()
    add_test(NAME faults_${name} ${configurations}
      COMMAND $<TARGET_FILE:quadsag_run> run ${scenario} --inject ${spec}
        --log ${PROJECT_BINARY_DIR}/faults/${name})
    set_tests_properties(faults_${name} PROPERTIES LABELS faults TIMEOUT 600 PROCESSORS 2)
  endforeach()

  # An authenticated bus (in every test run): forged-but-valid messages on five channels at
  # 100 Hz, none accepted, the bottle grasped.
  if(TARGET quadsag_keygen)
    add_test(NAME faults_keyed_forgeries
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_keyed_forgeries_test.sh
        $<TARGET_FILE:quadsag_run> $<TARGET_FILE:quadsag_keygen> ${scenario}
        ${PROJECT_BINARY_DIR}/faults/keyed_forgeries)
    set_tests_properties(faults_keyed_forgeries PROPERTIES LABELS faults TIMEOUT 600 PROCESSORS 2)
  endif()
endif()
