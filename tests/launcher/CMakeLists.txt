# quadsag_launch on real processes. Every launch uses --isolated=strict: its own network
# namespace, so the test never touches the host's network (and fails where none can be made).
quadsag_add_test(launcher_integration_test
  SOURCES launcher_integration_test.cpp
  DEPS quadsag::lcmtypes
  LABELS integration
  TIMEOUT 60)
if(TARGET launcher_integration_test)
  add_dependencies(launcher_integration_test quadsag_launch quadsag_heartbeat_node quadsag_log)
  target_compile_definitions(launcher_integration_test PRIVATE
    QUADSAG_LAUNCH="$<TARGET_FILE:quadsag_launch>"
    QUADSAG_HEARTBEAT_NODE="$<TARGET_FILE:quadsag_heartbeat_node>"
    QUADSAG_LOG="$<TARGET_FILE:quadsag_log>")
endif()
