# Log replay as a regression test: the golden logs in tests/data/ (re-record with
# tests/replay/record_golden.sh) replayed through each node, by the CLI and by the engine's API.
set(golden ${PROJECT_SOURCE_DIR}/tests/data)
# The supervisor's --target bottle comes from tests/data/graph.yaml, the graph of the run.
foreach(node trunk_controller arm_controller supervisor)
  if(EXISTS ${golden}/bottle_ground_${node}.lcmlog)
    add_test(NAME replay_golden_${node}
      COMMAND $<TARGET_FILE:quadsag_replay> replay ${golden}/bottle_ground_${node}.lcmlog
              --node ${node} --quiet)
    set_tests_properties(replay_golden_${node} PROPERTIES LABELS "replay" TIMEOUT 60)
  endif()
endforeach()

quadsag_add_test(replay_test SOURCES replay_test.cpp
  DEPS quadsag_replay_engine quadsag_logtools_common LABELS replay TIMEOUT 60)
