# Reference generators and torque controllers of the decoupled arm, and the base references.
quadsag_add_library(arm_control
  SOURCES src/arm_controller.cpp src/arm_tick.cpp src/base_units.cpp src/config.cpp src/ee_units.cpp
          src/generators.cpp src/grasp_pose_unit.cpp src/grasp_reach.cpp src/gripper_unit.cpp
          src/joint_units.cpp src/torque_laws.cpp src/wrist_units.cpp
  PUBLIC_DEPS quadsag::servoing quadsag::model quadsag::config quadsag::lcmtypes Eigen3::Eigen)
quadsag_add_test(arm_control_test
  SOURCES test/generators_test.cpp test/torque_laws_test.cpp test/arm_controller_test.cpp
          test/grasp_reach_test.cpp test/held_object_test.cpp test/arbiter_test.cpp
          test/joint_units_test.cpp test/wrist_units_test.cpp test/ee_units_test.cpp
          test/grasp_pose_unit_test.cpp test/base_units_test.cpp test/gripper_unit_test.cpp
  DEPS quadsag::arm_control LABELS unit)
quadsag_add_benchmark(arm_control_benchmark SOURCES benchmark/arm_controller_benchmark.cpp
  DEPS quadsag::arm_control)
