# `quadsag_run` (as `sag run` and `sag batch`): scenarios through the real process graph.
add_library(quadsag_run_support STATIC src/run_monitor.cpp src/run_support.cpp)
target_include_directories(quadsag_run_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_run_support PUBLIC quadsag::lcmtypes PRIVATE yaml-cpp
                      quadsag_warnings)

quadsag_add_executable(quadsag_run SOURCES src/main.cpp
  DEPS quadsag_run_support quadsag::launcher quadsag::scenario quadsag::lcmtypes PkgConfig::LCM)
target_compile_definitions(quadsag_run PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Beside quadsag_launch: a run starts the launcher from its own folder.
set_target_properties(quadsag_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(run_support_test SOURCES test/run_monitor_test.cpp test/run_support_test.cpp
  DEPS quadsag_run_support LABELS unit)

# Fault injection (`run --inject`): its own source and test, beside the rest of the support.
target_sources(quadsag_run_support PRIVATE src/inject.cpp)
quadsag_add_test(run_inject_test SOURCES test/inject_test.cpp DEPS quadsag_run_support LABELS unit)
