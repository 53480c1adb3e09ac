# Log tools on a real lcm-logger log, recorded inside a private network namespace.
if(NOT BUILD_TESTING)
  return()
endif()
find_program(LCM_LOGGER lcm-logger)
add_executable(logtools_fixture logtools_fixture.cpp)
target_link_libraries(logtools_fixture PRIVATE quadsag::lcmtypes quadsag_warnings)

if(LCM_LOGGER)
  add_test(NAME logtools_integration
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_logtools_test.sh
            $<TARGET_FILE:quadsag_log> $<TARGET_FILE:quadsag_top> $<TARGET_FILE:logtools_fixture>
            ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(logtools_integration PROPERTIES
    TIMEOUT 90 SKIP_RETURN_CODE 77 LABELS "integration;lcm"
    # One bus per namespace, but other tests' loggers in the same namespace would see our traffic.
    RESOURCE_LOCK lcm_bus)
else()
  message(STATUS "quadsag: lcm-logger not found, skipping logtools_integration")
endif()
