# `quadsag_run` (as `sag run` and `sag batch`): scenarios through the real process graph.
add_library(quadsag_run_support STATIC src/run_monitor.cpp src/run_support.cpp)
target_include_directories(quadsag_run_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_run_support PUBLIC quadsag::lcmtypes PRIVATE quadsag::bus yaml-cpp
                      quadsag_warnings)

# Benchmark batches: the runner pool, rows and report, figures (tools/viz's plot module), merge.
add_library(quadsag_batch STATIC src/batch_runner.cpp src/batch_report.cpp src/batch_figures.cpp
            src/benchmark_batch.cpp)
target_include_directories(quadsag_batch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_batch PUBLIC quadsag_run_support quadsag::scenario
                      PRIVATE quadsag_viz_lib quadsag_warnings)

# The soak (`run soak`, tools/sag soak): missions back to back in real time, memory and counters.
add_library(quadsag_soak STATIC src/soak.cpp)
target_include_directories(quadsag_soak PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_soak PUBLIC quadsag_run_support PRIVATE quadsag::launcher
                      quadsag::scenario quadsag::bus PkgConfig::LCM quadsag_warnings)
quadsag_add_test(run_soak_test SOURCES test/soak_test.cpp DEPS quadsag_soak LABELS unit)

quadsag_add_executable(quadsag_run SOURCES src/main.cpp
  DEPS quadsag_batch quadsag_soak quadsag_run_support quadsag::launcher quadsag::scenario quadsag::lcmtypes
       quadsag::bus PkgConfig::LCM)
target_compile_definitions(quadsag_run PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Beside quadsag_launch: a run starts the launcher from its own folder.
set_target_properties(quadsag_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(run_support_test SOURCES test/run_monitor_test.cpp test/run_support_test.cpp
  DEPS quadsag_run_support LABELS unit)

# Fault injection (`run --inject`): its own source and test, beside the rest of the support.
target_sources(quadsag_run_support PRIVATE src/inject.cpp)
quadsag_add_test(run_inject_test SOURCES test/inject_test.cpp DEPS quadsag_run_support quadsag::bus
  LABELS unit)

quadsag_add_test(batch_report_test SOURCES test/batch_report_test.cpp
  DEPS quadsag_batch quadsag_viz_lib LABELS unit)

# A real benchmark batch of 4 short runs, whole and as 2 shards merged (label e2e).
if(BUILD_TESTING)
  quadsag_add_test(batch_shards_test SOURCES test/batch_shards_test.cpp DEPS quadsag_batch
    LABELS e2e TIMEOUT 900)
  if(TARGET batch_shards_test)
    target_compile_definitions(batch_shards_test PRIVATE
      QUADSAG_RUN_EXE="$<TARGET_FILE:quadsag_run>")
    add_dependencies(batch_shards_test quadsag_run quadsag_viz)
  endif()
endif()

# tools/run/cluster: the Kubernetes YAML parses and is wired up, the flags are the runner's, the
# Slurm script's dry run.
quadsag_add_test(cluster_files_test SOURCES test/cluster_files_test.cpp
  DEPS quadsag_batch yaml-cpp LABELS unit)
