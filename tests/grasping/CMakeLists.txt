# The grasp generator's top grasp executed in the real simulator through the arm controller's
# grasping units (issue 8): bottles and boxes on the ground and on a table, randomised
# placements, success judged from SIM_TRUTH. The whole graph but the supervisor runs in-process
# on memq (tests/harness). QUADSAG_GRASP_PLACEMENTS overrides the number of placements (20).
quadsag_add_test(grasp_sim_test SOURCES grasp_sim_test.cpp
  DEPS quadsag_graph_harness quadsag::render LABELS sim TIMEOUT 1500)
target_compile_definitions(grasp_sim_test PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
