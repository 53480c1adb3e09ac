# `quadsag_bench_report` (tools/sag bench): one table of every benchmark figure beside its aim,
# from the folder tools/bench/bench.sh fills (tools/bench/README.md).
find_package(nlohmann_json 3 REQUIRED)

add_library(quadsag_bench_report_lib STATIC src/bench_report.cpp)
target_include_directories(quadsag_bench_report_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_bench_report_lib PRIVATE nlohmann_json::nlohmann_json
                      quadsag_warnings)

quadsag_add_executable(quadsag_bench_report SOURCES src/main.cpp
  DEPS quadsag_bench_report_lib quadsag_log_io quadsag::bus quadsag::lcmtypes
       nlohmann_json::nlohmann_json)
set_target_properties(quadsag_bench_report PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(bench_report_test SOURCES test/bench_report_test.cpp
  DEPS quadsag_bench_report_lib LABELS unit)
