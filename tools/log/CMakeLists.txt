# Log tools: `quadsag_log export` (CSV / JSON Lines from any channel of an lcm-logger log), and
# the pieces quadsag_top shares (finding and loading the .lcm definitions).
add_library(quadsag_logtools_common STATIC src/types_dir.cpp src/export_format.cpp)
target_include_directories(quadsag_logtools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_logtools_common PUBLIC quadsag::lcmreflect PRIVATE quadsag_warnings)
target_compile_definitions(quadsag_logtools_common PRIVATE
  QUADSAG_LCMTYPES_SOURCE_DIR="${PROJECT_SOURCE_DIR}/lcmtypes")

quadsag_add_executable(quadsag_log SOURCES src/main.cpp DEPS quadsag_logtools_common PkgConfig::LCM)

quadsag_add_test(logtools_export_format_test SOURCES test/export_format_test.cpp
  DEPS quadsag_logtools_common)
