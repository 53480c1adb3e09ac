pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
quadsag_add_library(sim
  SOURCES src/world.cpp
  PUBLIC_DEPS quadsag::model quadsag::lcmtypes Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::ODE)
quadsag_add_test(sim_world_test SOURCES test/world_test.cpp DEPS quadsag::sim LABELS sim TIMEOUT 300)
quadsag_add_benchmark(sim_world_benchmark SOURCES benchmark/world_benchmark.cpp DEPS quadsag::sim)
