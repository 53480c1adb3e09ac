quadsag_add_library(model
  SOURCES src/description.cpp src/types.cpp src/arm_model.cpp src/leg_model.cpp src/robot_model.cpp
  PUBLIC_DEPS quadsag::config Eigen3::Eigen)

quadsag_add_test(model_description_test SOURCES test/description_test.cpp DEPS quadsag::model)
quadsag_add_test(model_arm_test SOURCES test/arm_model_test.cpp DEPS quadsag::model)
quadsag_add_test(model_leg_test SOURCES test/leg_model_test.cpp DEPS quadsag::model)
quadsag_add_test(model_allocation_test SOURCES test/allocation_test.cpp DEPS quadsag::model)

quadsag_add_benchmark(model_benchmark SOURCES benchmark/model_benchmark.cpp DEPS quadsag::model)
