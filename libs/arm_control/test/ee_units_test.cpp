// The end-effector units on the arm model: the orientation impedance turns the camera to the
// generators' targets and reports reached; the servoing holds without a detection and counts a
// centred target as reached.
#include "quadsag/arm_control/ee_units.hpp"

#include "unit_sim.hpp"

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using Eigen::Vector3d;
using model::ArmFrame;
using EeUnitsTest = testing::UnitSim;

// Angle of the camera's optical axis below A's horizontal plane.
double LookDown(const model::ArmKinematics& kin) {
  const Vector3d z = kin.pose(ArmFrame::kCamera).linear().col(2);
  return std::asin(-z.z());
}

TEST_F(EeUnitsTest, HeightRollLevelsTheCameraAtTheLookDownAngle) {
  ArmVector q = config_.home_q;  // home looks about the look-down angle: turn away from it
  q[5] += 0.4;
  q[6] += 0.5;
  Measure(q, ArmVector::Zero());
  EXPECT_GT(std::abs(LookDown(tick_.kin) - config_.look_down_angle), 2 * config_.ee_tolerance);
  EeHeightRollUnit unit;
  Begin(unit, false, true);
  const double t = RunUntilReached(unit, false, true, Cmd::ARM_EE_HEIGHT_ROLL, 5.0);
  ASSERT_GT(t, 0.05);
  EXPECT_NEAR(LookDown(tick_.kin), config_.look_down_angle, config_.ee_tolerance);
  // Level: the camera's x axis stays horizontal.
  EXPECT_NEAR(tick_.kin.pose(ArmFrame::kCamera).linear().col(0).z(), 0.0, config_.ee_tolerance);
  for (int i = 4; i < 7; ++i) EXPECT_DOUBLE_EQ(command_.kp[i], 0.0) << i;
}

TEST_F(EeUnitsTest, LookBackSweepsTheViewToTheSide) {
  sag_.side = 1;
  EeLookBackUnit unit;
  Begin(unit, false, true);
  const Vector3d z0 = tick_.kin.pose(ArmFrame::kCamera).linear().col(2);
  const double t = RunUntilReached(unit, false, true, Cmd::ARM_EE_LOOK_BACK, 10.0);
  ASSERT_GT(t, 0);
  // The sweep takes about angle / rate.
  EXPECT_GT(t, 0.8 * config_.look_back_angle / config_.look_back_rate);
  const Vector3d z = tick_.kin.pose(ArmFrame::kCamera).linear().col(2);
  const double turned = std::atan2(z.y(), z.x()) - std::atan2(z0.y(), z0.x());
  EXPECT_GT(turned, 0.5);  // to the left (side +1)
  EXPECT_NEAR(LookDown(tick_.kin), config_.look_down_angle, 2 * config_.ee_tolerance);
}

TEST_F(EeUnitsTest, ServoingHoldsWithoutADetectionAndReportsACentredTarget) {
  VisualServoingUnit unit(config_.servo);
  Begin(unit, false, true);
  tick_.target_visible = false;
  Tick(unit, false, true);
  EXPECT_EQ(unit.Reached(), 0);
  for (int j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(unit.servo().qd_target()[j], 0.0);
    EXPECT_DOUBLE_EQ(command_.kp[4 + j], config_.servo.kp[j]);
  }
  // A target in the image centre: (almost) no error, reached.
  tick_.target_visible = true;
  tick_.feature_x = tick_.feature_y = 0;
  tick_.feature_depth = 1.0;
  const ArmContext ctx = Context();
  ArmUnitOutput out{command_, tau_, wrist_target_A_, image_error_norm_};
  unit.Step(ctx, false, true, out);
  EXPECT_EQ(unit.Reached(), Cmd::ARM_VISUAL_SERVOING);
  EXPECT_LT(image_error_norm_, config_.servo.reached_error);
  // Off centre: the joint targets move to bring it in, not reached.
  tick_.feature_x = 0.2;
  unit.Step(ctx, false, true, out);
  EXPECT_EQ(unit.Reached(), 0);
  EXPECT_NEAR(image_error_norm_, 0.2, 0.01);
  EXPECT_GT(unit.servo().qd_target().norm(), 0.0);
}

}  // namespace
}  // namespace quadsag::arm_control
