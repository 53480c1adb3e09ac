# Scenario files for the simulator: schema, loader, validation, randomisation; scenario
# distributions and benchmarks (drawn batches of scenarios). The distributions are checked
# against the gripper's stroke (quadsag::model) and the detector's colour profiles
# (quadsag::perception, OpenCV's RGB->HSV as the detector converts).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

quadsag_add_library(scenario
  SOURCES src/scenario.cpp src/distribution.cpp src/benchmark.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS quadsag::config quadsag::model quadsag::perception opencv_core opencv_imgproc)
quadsag_add_test(scenario_test SOURCES test/scenario_test.cpp DEPS quadsag::scenario)
quadsag_add_test(scenario_distribution_test SOURCES test/distribution_test.cpp
  DEPS quadsag::scenario quadsag::config quadsag::perception opencv_core opencv_imgproc)
