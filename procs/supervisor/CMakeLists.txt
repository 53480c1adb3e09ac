add_library(quadsag_supervisor_node STATIC supervisor_node.cpp grasp_reach_filter.cpp)
target_include_directories(quadsag_supervisor_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadsag_supervisor_node PUBLIC quadsag::behavior quadsag::bus
                      quadsag::arm_control quadsag::model
                      PRIVATE quadsag_warnings)
set_target_properties(quadsag_supervisor_node PROPERTIES POSITION_INDEPENDENT_CODE ON)

quadsag_add_executable(quadsag_supervisor SOURCES main.cpp DEPS quadsag_supervisor_node quadsag::config)
target_compile_definitions(quadsag_supervisor PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
quadsag_add_test(supervisor_test SOURCES test/supervisor_node_test.cpp
                 DEPS quadsag_supervisor_node)
