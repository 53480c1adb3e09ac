# The .lcm texts compiled in: every datagram is checked against them before it is decoded.
file(GLOB bus_lcm_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm)
set(bus_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/lcm_schema.cpp)
add_custom_command(
  OUTPUT ${bus_schema_cpp}
  COMMAND ${CMAKE_COMMAND} -DLCM_DIR=${PROJECT_SOURCE_DIR}/lcmtypes -DOUT=${bus_schema_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_lcm.cmake
  DEPENDS ${bus_lcm_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_lcm.cmake
  COMMENT "bus: embedding lcmtypes/*.lcm")

# HMAC-SHA256 of the authenticated bus (src/auth.cpp) from OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

quadsag_add_library(bus
  SOURCES src/bus.cpp src/validate.cpp src/loop.cpp src/heartbeat.cpp src/realtime.cpp
          src/process.cpp src/wire.cpp src/clock.cpp src/estop.cpp src/auth.cpp
          src/image_headers.cpp ${bus_schema_cpp}
  PUBLIC_DEPS quadsag::lcmtypes Threads::Threads
  PRIVATE_DEPS quadsag::lcmreflect OpenSSL::Crypto)

quadsag_add_test(bus_test
  SOURCES test/bus_test.cpp test/validate_test.cpp test/loop_test.cpp test/heartbeat_test.cpp
          test/process_test.cpp test/wire_test.cpp test/clock_test.cpp test/estop_test.cpp
          test/auth_test.cpp test/image_headers_test.cpp
  DEPS quadsag::bus)

# Needs a multicast-capable loopback: run it inside a private network namespace, e.g.
#   tools/sag bench bus   (see README)
quadsag_add_benchmark(bus_benchmark SOURCES benchmark/bus_benchmark.cpp DEPS quadsag::bus)
# The trailer and the authenticated bus per message (no network needed).
quadsag_add_benchmark(auth_benchmark SOURCES benchmark/auth_benchmark.cpp DEPS quadsag::bus)
