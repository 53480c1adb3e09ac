# The grasp-pose generator process: GRASP_REQUEST (+ CAMERA, DETECTIONS) -> GRASP_CANDIDATES.
# The node class is a library so tests drive it on memq://.
add_library(quadsag_grasp_generator_node STATIC grasp_generator_node.cpp)
target_include_directories(quadsag_grasp_generator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_grasp_generator_node PUBLIC quadsag::grasping quadsag::bus
                      quadsag::camera_codec PRIVATE quadsag_warnings)
set_target_properties(quadsag_grasp_generator_node PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_grasp_generator SOURCES main.cpp DEPS quadsag_grasp_generator_node)
set_target_properties(quadsag_grasp_generator PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(grasp_generator_node_test SOURCES test/grasp_generator_node_test.cpp
  DEPS quadsag_grasp_generator_node
  LABELS unit)
