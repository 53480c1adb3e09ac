# Scenario files for the simulator: schema, loader, validation, randomisation; scenario
# distributions and benchmarks (drawn batches of scenarios).
quadsag_add_library(scenario
  SOURCES src/scenario.cpp src/benchmark.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS quadsag::config)
quadsag_add_test(scenario_test SOURCES test/scenario_test.cpp DEPS quadsag::scenario)
