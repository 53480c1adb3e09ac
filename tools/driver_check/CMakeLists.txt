# The driver contract's conformance check: `quadsag_driver_check` (tools/sag driver-check).
add_library(quadsag_driver_checks STATIC src/checks.cpp)
target_include_directories(quadsag_driver_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadsag_driver_checks PUBLIC quadsag::bus quadsag::model quadsag::lcmtypes
                      quadsag::camera_codec PRIVATE quadsag_warnings)

quadsag_add_executable(quadsag_driver_check SOURCES src/main.cpp DEPS quadsag_driver_checks)
target_compile_definitions(quadsag_driver_check PRIVATE QUADSAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(quadsag_driver_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(driver_checks_test SOURCES test/checks_test.cpp
  DEPS quadsag_driver_checks quadsag::launcher LABELS unit)

# Against the real simulator process, in a private network namespace.
if(BUILD_TESTING)
  add_test(NAME driver_check_simulator
    COMMAND ${PROJECT_SOURCE_DIR}/tools/isolated bash
            ${CMAKE_CURRENT_SOURCE_DIR}/test/run_driver_check_test.sh
            $<TARGET_FILE:quadsag_simulator> $<TARGET_FILE:quadsag_driver_check>
            ${CMAKE_CURRENT_BINARY_DIR}/driver_check_work)
  set_tests_properties(driver_check_simulator PROPERTIES LABELS "sim;lcm" TIMEOUT 90)
endif()
