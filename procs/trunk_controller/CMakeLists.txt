# The trunk controller process. The node class is a library so tests drive it on memq.
add_library(quadsag_trunk_controller_node STATIC trunk_controller_node.cpp)
target_include_directories(quadsag_trunk_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_trunk_controller_node PUBLIC quadsag::locomotion quadsag::bus
                      PRIVATE quadsag_warnings)
set_target_properties(quadsag_trunk_controller_node PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_trunk_controller SOURCES main.cpp
  DEPS quadsag_trunk_controller_node)
set_target_properties(quadsag_trunk_controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(trunk_controller_node_test SOURCES test/trunk_controller_node_test.cpp
  DEPS quadsag_trunk_controller_node LABELS unit)
