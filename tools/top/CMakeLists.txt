# `quadsag_top` (as `sag top`): live per-channel rates and per-process heartbeats.
add_library(quadsag_top_stats STATIC src/bus_stats.cpp)
target_include_directories(quadsag_top_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_top_stats PRIVATE quadsag_warnings)

quadsag_add_executable(quadsag_top SOURCES src/main.cpp
  DEPS quadsag_top_stats quadsag_logtools_common quadsag::lcmtypes quadsag::bus)

quadsag_add_test(top_stats_test SOURCES test/bus_stats_test.cpp DEPS quadsag_top_stats)
