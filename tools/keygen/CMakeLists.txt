# `quadsag_keygen` (tools/sag keygen FILE): a new key for an authenticated bus
# (libs/bus/include/quadsag/bus/auth.hpp, sim/DRIVER_CONTRACT.md "Authenticated bus").
quadsag_add_executable(quadsag_keygen SOURCES src/main.cpp DEPS quadsag::bus)
set_target_properties(quadsag_keygen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

if(BUILD_TESTING)
  add_test(NAME keygen_tool
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/run_keygen_test.sh $<TARGET_FILE:quadsag_keygen>
            ${CMAKE_CURRENT_BINARY_DIR}/keygen_work)
  set_tests_properties(keygen_tool PROPERTIES LABELS "unit" TIMEOUT 30)
endif()
