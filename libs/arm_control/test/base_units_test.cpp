// The base units: each adds its twist in B and reports its goal; the stance of BASE_ADJUST_PITCH.
#include "quadsag/arm_control/base_units.hpp"

#include <cmath>

#include "unit_sim.hpp"

namespace quadsag::arm_control {
namespace {

using Eigen::Vector3d;

class BaseUnitsTest : public testing::UnitSim {
 protected:
  BaseContext Ctx() const { return BaseContext{config_, *arm_, tick_, sag_, ee_object_}; }
  // One unit's step from zero: its twist and whether it is reached.
  bool StepOne(BaseUnit& unit) {
    twist_ = BaseTwist{};
    stance_ = GraspStance{};
    BaseUnitOutput out{twist_, stance_};
    return unit.Step(Ctx(), out);
  }
  EeObjectGeometry ee_object_;
  BaseTwist twist_;
  GraspStance stance_;
};

TEST_F(BaseUnitsTest, MaintainPoseReturnsToTheStartPose) {
  MaintainPoseUnit unit;
  unit.Start(Ctx());
  EXPECT_TRUE(StepOne(unit));
  EXPECT_NEAR(twist_.v_B.norm() + twist_.w_B.norm(), 0.0, 1e-12);
  tick_.X_WB.translation().x() += 0.1;  // pushed 10 cm forward
  EXPECT_FALSE(StepOne(unit));
  EXPECT_NEAR(twist_.v_B.x(), -config_.maintain_kp * 0.1, 1e-9);
}

TEST_F(BaseUnitsTest, RotateYawPiTurnsLeftAtTheMaximumRateUntilTurned) {
  RotateYawPiUnit unit;
  unit.Start(Ctx());
  EXPECT_FALSE(StepOne(unit));
  EXPECT_NEAR(twist_.w_B.z(), config_.max_yaw_rate, 1e-12);
  // Turn the base in small steps (the generator integrates the yaw it sees).
  for (int i = 1; i <= 100; ++i) {
    tick_.X_WB.linear() = Eigen::AngleAxisd(M_PI * i / 100.0, Vector3d::UnitZ()).toRotationMatrix();
    StepOne(unit);
  }
  EXPECT_TRUE(StepOne(unit));
  EXPECT_NEAR(unit.generator().turned(), M_PI, config_.yaw_tolerance);
}

TEST_F(BaseUnitsTest, ObjectUnitsNeedAnObjectAndUseTheDefaultDistance) {
  MoveForwardDistanceUnit forward;
  RotateYawAsEeUnit yaw;
  EXPECT_FALSE(forward.Ready(Ctx()));
  EXPECT_FALSE(yaw.Ready(Ctx()));
  tick_.p_W_object = Vector3d(2, 0, 0);
  ASSERT_TRUE(forward.Ready(Ctx()));
  // No distance in the command: the configured default; 0.2 m too far walks forward.
  sag_.ee_object_distance = 0;
  ee_object_.distance = config_.default_ee_object_distance + 0.2;
  EXPECT_FALSE(StepOne(forward));
  EXPECT_NEAR(twist_.v_B.x(), std::min(config_.forward_kp * 0.2, config_.max_forward_speed), 1e-9);
  ee_object_.distance = config_.default_ee_object_distance;
  EXPECT_TRUE(StepOne(forward));
  ee_object_.yaw_error = 0.1;
  EXPECT_FALSE(StepOne(yaw));
  EXPECT_NEAR(twist_.w_B.z(), config_.yaw_kp * 0.1, 1e-9);
}

TEST_F(BaseUnitsTest, MoveForwardGraspWalksUntilThePreGraspIsInReach) {
  MoveForwardGraspUnit unit;
  EXPECT_FALSE(unit.Ready(Ctx()));
  sag_.has_grasp = true;
  const Eigen::Isometry3d X_WA = X_WB_ * arm_->X_BA();
  const Vector3d far = X_WA * Vector3d(1.5, 0, -0.5);
  for (int i = 0; i < 3; ++i) sag_.grasp.p_W_pregrasp[i] = far[i];
  EXPECT_FALSE(StepOne(unit));
  EXPECT_GT(twist_.v_B.x(), 0);
  const double mid = 0.5 * (config_.min_reach + config_.workspace_reach);
  const Vector3d in_reach = X_WA * Vector3d(mid, 0, -0.5);
  for (int i = 0; i < 3; ++i) sag_.grasp.p_W_pregrasp[i] = in_reach[i];
  EXPECT_TRUE(StepOne(unit));
}

TEST_F(BaseUnitsTest, AdjustPitchCrouchesForALowGrasp) {
  AdjustPitchUnit unit;
  sag_.has_grasp = true;
  sag_.grasp.p_W_tcp[2] = config_.crouch_below + 0.1;  // high: nominal stance
  EXPECT_TRUE(StepOne(unit));
  EXPECT_EQ(stance_.body_height, 0.0);
  EXPECT_EQ(stance_.pitch, 0.0);
  sag_.grasp.p_W_tcp[2] = config_.crouch_below - 0.1;  // low: crouched, nose down
  EXPECT_FALSE(StepOne(unit));                         // the trunk is still at 0.596 m, level
  EXPECT_DOUBLE_EQ(stance_.body_height, config_.crouch_height);
  EXPECT_NEAR(stance_.pitch, std::min(config_.pitch_per_metre * 0.1, config_.max_pitch), 1e-9);
}

}  // namespace
}  // namespace quadsag::arm_control
