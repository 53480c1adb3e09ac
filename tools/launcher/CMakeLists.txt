# Process launcher: graph parsing and validation (unit-tested), the supervisor runtime, the
# quadsag_launch tool and a heartbeat stand-in process for tests and the pre-simulator demo.
quadsag_add_library(launcher
  SOURCES src/graph.cpp src/backoff.cpp src/launcher.cpp src/isolation.cpp
  PUBLIC_DEPS quadsag::config quadsag::bus
  PRIVATE_DEPS quadsag::lcmtypes)

quadsag_add_executable(quadsag_launch SOURCES main.cpp DEPS quadsag::launcher quadsag::bus)
quadsag_add_executable(quadsag_heartbeat_node SOURCES heartbeat_node.cpp DEPS quadsag::bus)
# Side by side in bin/: the launcher puts its own folder first on its children's PATH.
set_target_properties(quadsag_launch quadsag_heartbeat_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

quadsag_add_test(launcher_graph_test
  SOURCES test/graph_test.cpp test/backoff_test.cpp
  DEPS quadsag::launcher quadsag::bus
  LABELS unit)
