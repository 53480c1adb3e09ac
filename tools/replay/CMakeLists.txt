# Log replay as a regression test: `quadsag_replay replay LOG --node NODE` (tools/sag replay).
# The library is the replay engine; the nodes are the processes' own node classes.
# quadsag_log_io: the guarded reader and writer of lcm-logger files, alone (tools/bench uses it).
add_library(quadsag_log_io STATIC src/log_io.cpp)
target_include_directories(quadsag_log_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_log_io PUBLIC PkgConfig::LCM PRIVATE quadsag_warnings)

add_library(quadsag_replay_engine STATIC src/compare.cpp src/nodes.cpp src/replay.cpp
            src/run_settings.cpp)
target_include_directories(quadsag_replay_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_replay_engine
  PUBLIC quadsag_log_io quadsag::lcmreflect quadsag::bus quadsag::config PkgConfig::LCM
  PRIVATE quadsag_trunk_controller_node quadsag_arm_controller_node quadsag_supervisor_node
          quadsag::launcher quadsag_warnings)
target_compile_definitions(quadsag_replay_engine PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

quadsag_add_executable(quadsag_replay SOURCES src/main.cpp
  DEPS quadsag_replay_engine quadsag_logtools_common)
set_target_properties(quadsag_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The log reader alone (its hostile-file cases), without the engine's controller nodes.
quadsag_add_test(replay_log_io_test SOURCES test/log_io_test.cpp DEPS quadsag_log_io LABELS unit)
