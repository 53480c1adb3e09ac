# Test support: the whole process graph in one process on memq:// (graph_harness.hpp).
add_library(quadsag_graph_harness STATIC graph_harness.cpp)
target_include_directories(quadsag_graph_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_graph_harness
  PUBLIC quadsag::simnode quadsag::scenario quadsag::bus
  PRIVATE quadsag_trunk_controller_node quadsag_arm_controller_node quadsag_detector_node
          quadsag_grasp_generator_node quadsag_supervisor_node quadsag_warnings)
target_compile_definitions(quadsag_graph_harness PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
