# The detector process: CAMERA -> DETECTIONS. The node class is a library so tests drive it.
add_library(quadsag_detector_node STATIC detector_node.cpp)
target_include_directories(quadsag_detector_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_detector_node PUBLIC quadsag::perception quadsag::bus
                      quadsag::camera_codec PRIVATE quadsag_warnings)
set_target_properties(quadsag_detector_node PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_detector SOURCES main.cpp DEPS quadsag_detector_node)
set_target_properties(quadsag_detector PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(detector_node_test SOURCES test/detector_node_test.cpp
  DEPS quadsag_detector_node
  LABELS unit)
