# Log replay as a regression test: the golden logs in tests/data/ (re-record with
# tests/replay/record_golden.sh) replayed through each node, by the CLI and by the engine's API.
set(golden ${PROJECT_SOURCE_DIR}/tests/data)
foreach(node trunk_controller arm_controller supervisor)
  set(extra)
  if(node STREQUAL supervisor)
    set(extra --target bottle)  # as configs/graphs/sim.yaml starts it
  endif()
  if(EXISTS ${golden}/bottle_ground_${node}.lcmlog)
    add_test(NAME replay_golden_${node}
      COMMAND $<TARGET_FILE:quadsag_replay> replay ${golden}/bottle_ground_${node}.lcmlog
              --node ${node} --quiet ${extra})
    set_tests_properties(replay_golden_${node} PROPERTIES LABELS "replay" TIMEOUT 60)
  endif()
endforeach()

quadsag_add_test(replay_test SOURCES replay_test.cpp
  DEPS quadsag_replay_engine quadsag_logtools_common LABELS replay TIMEOUT 60)
