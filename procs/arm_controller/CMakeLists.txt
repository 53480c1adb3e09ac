# The arm controller process: ROBOT_STATE, DETECTIONS, SAG_COMMAND -> ARM_COMMAND, BASE_COMMAND,
# ARM_STATUS. The node class is a library so tests drive it on memq://.
add_library(quadsag_arm_controller_node STATIC arm_controller_node.cpp)
target_include_directories(quadsag_arm_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_arm_controller_node PUBLIC quadsag::arm_control quadsag::bus
                      PRIVATE quadsag_warnings)
set_target_properties(quadsag_arm_controller_node PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_arm_controller SOURCES main.cpp DEPS quadsag_arm_controller_node)
set_target_properties(quadsag_arm_controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(arm_controller_node_test SOURCES test/arm_controller_node_test.cpp
  DEPS quadsag_arm_controller_node LABELS unit)
