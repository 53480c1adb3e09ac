# Scenario files for the simulator: schema, loader, validation, randomisation.
quadsag_add_library(scenario
  SOURCES src/scenario.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS quadsag::config)
quadsag_add_test(scenario_test SOURCES test/scenario_test.cpp DEPS quadsag::scenario)
