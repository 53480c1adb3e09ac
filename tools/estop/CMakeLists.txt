# `quadsag_estop` (tools/sag estop): engages or resets the E-stop (sim/DRIVER_CONTRACT.md).
quadsag_add_executable(quadsag_estop SOURCES src/main.cpp DEPS quadsag::bus quadsag::lcmtypes)
set_target_properties(quadsag_estop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
