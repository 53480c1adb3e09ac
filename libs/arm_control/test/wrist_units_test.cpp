// The wrist units on the arm model: each drives the wrist (joints 1, 2, 4 under Cartesian
// impedance, joint 3 held) to its generator's target and reports reached within tolerance.
#include "quadsag/arm_control/wrist_units.hpp"

#include "unit_sim.hpp"

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using Eigen::Vector3d;
using WristUnitsTest = testing::UnitSim;

TEST_F(WristUnitsTest, WristCircleRunsAlongTheCircleToTheSideLimit) {
  sag_.side = 1;
  WristCircleUnit unit;
  Begin(unit, true, false);
  // 1 s at the circle rate: the wrist follows its target around A's z axis.
  for (int i = 0; i < 1000; ++i) Tick(unit, true, false);
  const double azimuth = WristCircle::Azimuth(tick_.p_A_wrist);
  EXPECT_NEAR(azimuth, config_.wrist_circle_rate * 1.0, 0.05);
  EXPECT_NEAR(tick_.p_A_wrist.head<2>().norm(), circle_.radius, 0.01);
  EXPECT_NEAR(tick_.p_A_wrist.z(), circle_.height, 0.01);
  EXPECT_EQ(unit.Reached(), 0);
  EXPECT_DOUBLE_EQ(command_.q_des[2], config_.home_q[2]);  // joint 3 by the driver's PD
  EXPECT_DOUBLE_EQ(command_.kp[0], 0.0);                   // joints 1, 2, 4 by impedance
  // The limit is reached, and reported, within the time the circle needs.
  const double t = RunUntilReached(unit, true, false, Cmd::ARM_WRIST_CIRCLE, 6.0);
  ASSERT_GT(t, 0);
  EXPECT_NEAR(WristCircle::Azimuth(tick_.p_A_wrist), config_.wrist_left_limit,
              config_.azimuth_tolerance + 0.02);
}

TEST_F(WristUnitsTest, WristPositionTurnsTowardsTheObject) {
  // An object 40 degrees to the right of A, on the ground ahead of the robot.
  const Eigen::Isometry3d X_WA = X_WB_ * arm_->X_BA();
  const Vector3d p_W_object = X_WA * Vector3d(1.0 * std::cos(-0.7), 1.0 * std::sin(-0.7), -0.5);
  tick_.p_W_object = p_W_object;
  WristPositionUnit unit;
  Begin(unit, true, false);
  int reached_at = -1;
  for (int i = 0; i < 5000 && reached_at < 0; ++i) {
    Tick(unit, true, false);
    tick_.p_W_object = p_W_object;
    if (unit.Reached() == Cmd::ARM_WRIST_POSITION) reached_at = i;
  }
  ASSERT_GT(reached_at, 0);
  EXPECT_NEAR(WristCircle::Azimuth(tick_.p_A_wrist), -0.7, 0.05 + config_.azimuth_tolerance);
}

TEST_F(WristUnitsTest, WristAdjustHeightPutsTheWristAboveTheGrasp) {
  const Eigen::Isometry3d X_WA = X_WB_ * arm_->X_BA();
  const Vector3d p_A_grasp(0.55, 0.05, -0.30);
  const Vector3d p_W_grasp = X_WA * p_A_grasp;
  sag_.has_grasp = true;
  for (int i = 0; i < 3; ++i) sag_.grasp.p_W_tcp[i] = p_W_grasp[i];
  WristAdjustHeightUnit unit;
  Begin(unit, true, false);
  const double t = RunUntilReached(unit, true, false, Cmd::ARM_WRIST_ADJUST_HEIGHT, 8.0);
  ASSERT_GT(t, 0);
  const Vector3d& goal = unit.generator().goal();
  EXPECT_LE((tick_.p_A_wrist - goal).norm(), config_.wrist_tolerance + 0.01);
  // Above the grasp by the configured offset, unless the minimum height is higher.
  EXPECT_NEAR(goal.z(),
              std::max(p_A_grasp.z() + config_.wrist_above_grasp, config_.min_wrist_height), 1e-9);
}

TEST_F(WristUnitsTest, WristHoldKeepsTheWristWhereItWas) {
  WristHoldUnit unit;
  Begin(unit, true, false);
  const Vector3d p0 = tick_.p_A_wrist;
  for (int i = 0; i < 1000; ++i) Tick(unit, true, false);
  EXPECT_TRUE(unit.hold_A().isApprox(p0, 1e-12));
  EXPECT_LT((tick_.p_A_wrist - p0).norm(), 0.01);
  EXPECT_TRUE(wrist_target_A_.isApprox(p0, 1e-12));
  EXPECT_EQ(unit.Reached(), 0);
}

}  // namespace
}  // namespace quadsag::arm_control
