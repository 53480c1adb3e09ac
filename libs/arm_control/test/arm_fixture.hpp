#pragma once
// The robot description, its arm model and the arm controller's config, loaded for each test of
// libs/arm_control; the trunk stands level at its nominal 0.596 m.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "quadsag/arm_control/config.hpp"
#include "quadsag/model/arm_model.hpp"
#include "quadsag/model/description.hpp"

namespace quadsag::arm_control::testing {

class ArmFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(
        model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_, &error))
        << error;
    arm_ = std::make_unique<model::ArmModel>(desc_);
    ASSERT_TRUE(LoadArmControlConfig(QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml",
                                     &config_, &error))
        << error;
    X_WB_.translation() = Eigen::Vector3d(0, 0, 0.596);
  }

  model::RobotDescription desc_;
  std::unique_ptr<model::ArmModel> arm_;
  ArmControlConfig config_;
  Eigen::Isometry3d X_WB_ = Eigen::Isometry3d::Identity();
};

}  // namespace quadsag::arm_control::testing
