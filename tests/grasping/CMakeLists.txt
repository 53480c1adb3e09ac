# The grasp generator's top grasp executed in the real simulator through the arm controller's
# grasping units: bottles, boxes and balls of the benchmark's sizes on the ground and on a table,
# success judged from SIM_TRUTH. The whole graph but the supervisor runs in-process on memq
# (tests/harness). One CTest test per placement (grasp_sim_<i>) so they spread over the cores;
# grasp_sim_summary then asserts the success per class over all of them.
if(NOT BUILD_TESTING)
  return()
endif()
set(QUADSAG_GRASP_PLACEMENTS 45)
add_executable(grasp_sim_test grasp_sim_test.cpp)
target_link_libraries(grasp_sim_test PRIVATE quadsag_graph_harness quadsag::render quadsag::testing
                      GTest::gtest GTest::gtest_main quadsag_warnings)
target_compile_definitions(grasp_sim_test PRIVATE
  QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QUADSAG_BINARY_DIR="${PROJECT_BINARY_DIR}")
math(EXPR last "${QUADSAG_GRASP_PLACEMENTS} - 1")
set(results "${PROJECT_BINARY_DIR}/grasp_sim")
foreach(i RANGE ${last})
  add_test(NAME grasp_sim_${i} COMMAND grasp_sim_test --gtest_filter=GraspSim.Placement)
  set_tests_properties(grasp_sim_${i} PROPERTIES LABELS sim TIMEOUT 600
    ENVIRONMENT "QUADSAG_GRASP_ONLY=${i};QUADSAG_GRASP_RESULTS=${results}"
    FIXTURES_SETUP grasp_sim_results)
endforeach()
add_test(NAME grasp_sim_summary COMMAND grasp_sim_test --gtest_filter=GraspSim.SuccessPerClass)
set_tests_properties(grasp_sim_summary PROPERTIES LABELS sim TIMEOUT 60
  ENVIRONMENT "QUADSAG_GRASP_PLACEMENTS=${QUADSAG_GRASP_PLACEMENTS};QUADSAG_GRASP_RESULTS=${results}"
  FIXTURES_REQUIRED grasp_sim_results)
