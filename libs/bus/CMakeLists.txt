quadsag_add_library(bus
  SOURCES src/bus.cpp src/validate.cpp src/loop.cpp src/heartbeat.cpp src/realtime.cpp
          src/process.cpp
  PUBLIC_DEPS quadsag::lcmtypes Threads::Threads)

quadsag_add_test(bus_test
  SOURCES test/bus_test.cpp test/validate_test.cpp test/loop_test.cpp test/heartbeat_test.cpp
          test/process_test.cpp
  DEPS quadsag::bus)

# Needs a multicast-capable loopback: run it inside a private network namespace, e.g.
#   tools/sag bench bus   (see README)
quadsag_add_benchmark(bus_benchmark SOURCES benchmark/bus_benchmark.cpp DEPS quadsag::bus)
