# Reactive locomotion: gait schedule, swing trajectories, base PD, GRF QP, trunk controller.
find_package(Ceres REQUIRED)

quadsag_add_library(locomotion
  SOURCES src/config.cpp src/gait.cpp src/swing.cpp src/grf_qp.cpp src/trunk_controller.cpp
  PUBLIC_DEPS quadsag::model quadsag::config quadsag::lcmtypes Eigen3::Eigen)

quadsag_add_test(locomotion_unit_test
  SOURCES test/gait_test.cpp test/swing_test.cpp test/grf_qp_test.cpp test/trunk_controller_test.cpp
  DEPS quadsag::locomotion quadsag::bus Ceres::ceres
  LABELS unit)
# Own binary: it replaces the global operator new to count allocations.
quadsag_add_test(locomotion_allocation_test SOURCES test/allocation_test.cpp
  DEPS quadsag::locomotion quadsag::bus LABELS unit)

quadsag_add_benchmark(locomotion_benchmark SOURCES benchmark/locomotion_benchmark.cpp
  DEPS quadsag::locomotion quadsag::bus)
