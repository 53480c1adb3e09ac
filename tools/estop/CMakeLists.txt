# `quadsag_estop` (tools/sag estop): engages or resets the E-stop (sim/DRIVER_CONTRACT.md).
quadsag_add_executable(quadsag_estop SOURCES src/main.cpp DEPS quadsag::bus quadsag::lcmtypes)
set_target_properties(quadsag_estop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Against the real simulator process, in a private network namespace.
if(BUILD_TESTING)
  add_test(NAME estop_simulator
    COMMAND ${PROJECT_SOURCE_DIR}/tools/isolated bash ${CMAKE_CURRENT_SOURCE_DIR}/test/run_estop_test.sh
            $<TARGET_FILE:quadsag_simulator> $<TARGET_FILE:quadsag_estop>
            ${CMAKE_CURRENT_BINARY_DIR}/estop_work)
  set_tests_properties(estop_simulator PROPERTIES LABELS "sim;lcm" TIMEOUT 60)
endif()
