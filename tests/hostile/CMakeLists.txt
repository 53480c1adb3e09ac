# Hostile input (issue 17): malformed datagrams against every subscriber type and the launcher.
quadsag_add_executable(quadsag_hostile_sender SOURCES hostile_sender.cpp DEPS quadsag::bus)

quadsag_add_test(hostile_subscriber_test
  SOURCES hostile_subscriber_test.cpp
  DEPS quadsag::bus
  LABELS unit)

# The real launcher in its own network namespace (--isolated=strict), like tests/launcher.
quadsag_add_test(hostile_launcher_test
  SOURCES hostile_launcher_test.cpp
  LABELS integration
  TIMEOUT 60)
if(TARGET hostile_launcher_test)
  add_dependencies(hostile_launcher_test quadsag_launch quadsag_heartbeat_node
                   quadsag_hostile_sender)
  target_compile_definitions(hostile_launcher_test PRIVATE
    QUADSAG_LAUNCH="$<TARGET_FILE:quadsag_launch>"
    QUADSAG_HEARTBEAT_NODE="$<TARGET_FILE:quadsag_heartbeat_node>"
    QUADSAG_HOSTILE_SENDER="$<TARGET_FILE:quadsag_hostile_sender>")
endif()

# The simulated world against absurd inputs and ODE errors.
pkg_check_modules(HOSTILE_ODE REQUIRED IMPORTED_TARGET ode)
quadsag_add_test(hostile_world_test
  SOURCES hostile_world_test.cpp
  DEPS quadsag::sim PkgConfig::HOSTILE_ODE
  LABELS unit)

# Clock jumps against the real trunk controller node and the real simulator in lockstep.
quadsag_add_test(hostile_clock_test
  SOURCES hostile_clock_test.cpp
  DEPS quadsag_trunk_controller_node quadsag::simnode
  LABELS unit)

# A log with hostile events through the viz log reader (video, plot).
if(TARGET quadsag_viz_lib)
  quadsag_add_test(hostile_log_test
    SOURCES hostile_log_test.cpp
    DEPS quadsag_viz_lib quadsag::bus
    LABELS unit)
endif()
