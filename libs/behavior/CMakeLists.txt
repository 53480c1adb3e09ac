quadsag_add_library(behavior
  SOURCES
    src/basic_types.cpp
    src/blackboard.cpp
    src/builtin_nodes.cpp
    src/factory.cpp
    src/tree.cpp
    src/tree_node.cpp
    src/xml.cpp
    src/sag/sag_nodes.cpp
    src/sag/sag_supervisor.cpp
  PUBLIC_DEPS quadsag::lcmtypes quadsag::config)

# One test executable per topic: test/<topic>_test.cpp -> behavior_<topic>_test.
file(GLOB behavior_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
foreach(src ${behavior_tests})
  get_filename_component(stem ${src} NAME_WE)
  quadsag_add_test(behavior_${stem} SOURCES ${src} DEPS quadsag::behavior)
endforeach()

quadsag_add_benchmark(behavior_tick_benchmark SOURCES benchmark/tick_benchmark.cpp
  DEPS quadsag::behavior)
