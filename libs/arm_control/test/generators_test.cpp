#include "quadsag/arm_control/generators.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadsag/arm_control/torque_laws.hpp"

namespace quadsag::arm_control {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Isometry3d PlanarPose(double x, double y, double yaw) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Vector3d(x, y, 0.6);
  return X;
}

WristCircle TestCircle() {
  WristCircle c;
  c.radius = 0.3;
  c.height = 0.4;
  c.left_limit = 1.75;
  c.right_limit = -1.75;
  return c;
}

TEST(Geometry, AnglesAndSteps) {
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(YawOf(PlanarPose(0, 0, 0.7).linear()), 0.7, 1e-12);
  const Matrix3d pitched = Eigen::AngleAxisd(0.2, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(PitchOf(pitched), 0.2, 1e-12);  // + = nose down
  EXPECT_TRUE(
      StepToward(Vector3d(0, 0, 0), Vector3d(3, 4, 0), 1.0).isApprox(Vector3d(0.6, 0.8, 0)));
  EXPECT_TRUE(
      StepToward(Vector3d(0, 0, 0), Vector3d(0.3, 0.4, 0), 1.0).isApprox(Vector3d(0.3, 0.4, 0)));
  EXPECT_DOUBLE_EQ(StepToward(1.0, -2.0, 0.5), 0.5);
}

TEST(Geometry, LevelCameraLooksAlongTheAzimuthWithALevelXAxis) {
  const Matrix3d R = LevelCameraRotation(0, 0);
  EXPECT_TRUE(R.col(2).isApprox(Vector3d(1, 0, 0)));   // optical axis forward
  EXPECT_TRUE(R.col(0).isApprox(Vector3d(0, -1, 0)));  // image x to the right
  EXPECT_TRUE(R.col(1).isApprox(Vector3d(0, 0, -1)));  // image y down
  const Matrix3d R2 = LevelCameraRotation(M_PI / 2, 0.5);
  EXPECT_NEAR(R2.col(0).z(), 0.0, 1e-12);  // level
  EXPECT_NEAR(R2.col(2).z(), -std::sin(0.5), 1e-12);
  EXPECT_NEAR(R2.col(2).y(), std::cos(0.5), 1e-12);
  EXPECT_NEAR(R2.determinant(), 1.0, 1e-12);
}

TEST(WristCircle, PointsAndLimits) {
  const WristCircle c = TestCircle();
  EXPECT_TRUE(c.Point(M_PI / 2).isApprox(Vector3d(0, 0.3, 0.4), 1e-12));
  EXPECT_DOUBLE_EQ(c.Clamp(2.0), 1.75);
  EXPECT_DOUBLE_EQ(c.Clamp(-2.0), -1.75);
  EXPECT_DOUBLE_EQ(c.Clamp(0.3), 0.3);
}

TEST(WristCircleGenerator, RunsToTheSideLimitAtTheRate) {
  const WristCircle c = TestCircle();
  WristCircleGenerator g;
  g.Start(c, c.Point(0));
  const Vector3d t1 = g.Step(c.Point(0), +1, 0.4, 0.1, 0.05);
  EXPECT_TRUE(t1.isApprox(c.Point(0.04), 1e-12));
  EXPECT_FALSE(g.reached());
  for (int k = 0; k < 100; ++k) g.Step(c.Point(0), +1, 0.4, 0.1, 0.05);
  EXPECT_DOUBLE_EQ(g.target_azimuth(), 1.75);
  EXPECT_FALSE(g.reached());  // the measured wrist has not moved
  g.Step(c.Point(1.74), +1, 0.4, 0.1, 0.05);
  EXPECT_TRUE(g.reached());
  // The other side.
  g.Start(c, c.Point(1.75));
  for (int k = 0; k < 200; ++k) g.Step(c.Point(-1.75), -1, 0.4, 0.1, 0.05);
  EXPECT_DOUBLE_EQ(g.target_azimuth(), -1.75);
  EXPECT_TRUE(g.reached());
}

TEST(WristPositionGenerator, GoesToTheBearingOfTheObjectClamped) {
  const WristCircle c = TestCircle();
  WristPositionGenerator g;
  g.Start(c, c.Point(0));
  Vector3d t;
  for (int k = 0; k < 100; ++k) t = g.Step(c.Point(0), Vector3d(1, 1, -0.5), 0.4, 0.1, 0.05, 0.02);
  EXPECT_NEAR(g.goal_azimuth(), M_PI / 4, 1e-12);
  EXPECT_TRUE(t.isApprox(c.Point(M_PI / 4), 1e-12));
  EXPECT_FALSE(g.reached());
  g.Step(c.Point(M_PI / 4), Vector3d(1, 1, -0.5), 0.4, 0.1, 0.05, 0.02);
  EXPECT_TRUE(g.reached());
  // Behind-left is outside the limit: clamped.
  g.Step(c.Point(M_PI / 4), Vector3d(-1, 0.1, 0), 0.4, 0.1, 0.05, 0.02);
  EXPECT_DOUBLE_EQ(g.goal_azimuth(), 1.75);
  // Without an object the goal holds.
  g.Step(c.Point(M_PI / 4), std::nullopt, 0.4, 0.1, 0.05, 0.02);
  EXPECT_DOUBLE_EQ(g.goal_azimuth(), 1.75);
}

TEST(WristHeightGenerator, AboveTheGraspCloseToTheTrunk) {
  WristHeightGenerator g;
  g.Start(Vector3d(0.3, 0, 0.4));
  for (int k = 0; k < 1000; ++k)
    g.Step(Vector3d(0.3, 0, 0.4), Vector3d(0.6, 0, -0.2), 0.25, 0.25, -0.1, 0.2, 0.01, 0.02);
  EXPECT_TRUE(g.goal().isApprox(Vector3d(0.25, 0, 0.05), 1e-12));
  g.Step(Vector3d(0.3, 0, 0.4), Vector3d(0, 0.6, -0.5), 0.25, 0.25, -0.1, 0.2, 0.01, 0.02);
  EXPECT_NEAR(g.goal().x(), 0.0, 1e-12);
  EXPECT_NEAR(g.goal().y(), 0.25, 1e-12);
  EXPECT_NEAR(g.goal().z(), -0.1, 1e-12);  // not below the minimum height
  EXPECT_FALSE(g.reached());
  const Vector3d t = g.Step(g.goal(), std::nullopt, 0.25, 0.25, -0.1, 0.2, 0.01, 0.02);
  EXPECT_TRUE(g.reached());
  // Rate-limited: two steps of speed * dt from the first goal.
  EXPECT_LE((t - Vector3d(0.25, 0, 0.05)).norm(), 2 * 0.2 * 0.01 + 1e-12);
}

TEST(EeGenerators, HeightRollAndLookBack) {
  const WristCircle c = TestCircle();
  EeHeightRollGenerator hr;
  const Matrix3d R = hr.Step(c.Point(0.5), 0.7, Matrix3d::Identity(), 0.05);
  EXPECT_TRUE(R.isApprox(LevelCameraRotation(0.5, 0.7)));
  EXPECT_FALSE(hr.reached());
  hr.Step(c.Point(0.5), 0.7, R, 0.05);
  EXPECT_TRUE(hr.reached());

  EeLookBackGenerator lb;
  lb.Start(c.Point(0.5), -1, 1.6);
  lb.Step(0.7, 0.5, 0.1, Matrix3d::Identity(), 0.05);
  EXPECT_NEAR(lb.yaw(), 0.45, 1e-12);
  Matrix3d R_end;
  for (int k = 0; k < 100; ++k) R_end = lb.Step(0.7, 0.5, 0.1, Matrix3d::Identity(), 0.05);
  EXPECT_NEAR(lb.yaw(), -1.1, 1e-12);
  EXPECT_FALSE(lb.reached());
  lb.Step(0.7, 0.5, 0.1, R_end, 0.05);
  EXPECT_TRUE(lb.reached());
}

TEST(PostureReached, ChecksMaskedJointsAndSpeed) {
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero(), qd = q, q_des = q;
  q[6] = 0.5;
  EXPECT_FALSE(PostureReached(q, qd, q_des, 0x7f, 0.03, 0.1));
  EXPECT_TRUE(PostureReached(q, qd, q_des, 0x0f, 0.03, 0.1));
  qd[0] = 0.2;
  EXPECT_FALSE(PostureReached(q, qd, q_des, 0x0f, 0.03, 0.1));
}

TEST(GraspPoseGenerator, StraightLineToThePreGraspThenTheGrasp) {
  GraspPoseGenerator g;
  Isometry3d grasp = Isometry3d::Identity();
  grasp.translation() = Vector3d(0.2, 0, 0);
  grasp.linear() = Eigen::AngleAxisd(0.4, Vector3d::UnitZ()).toRotationMatrix();
  g.Start(Isometry3d::Identity(), Vector3d(0.1, 0, 0), grasp);
  Vector3d v;
  Isometry3d X = g.Step(0.1, 0.1, &v);
  EXPECT_TRUE(X.translation().isApprox(Vector3d(0.01, 0, 0), 1e-9));
  EXPECT_TRUE(v.isApprox(Vector3d(0.1, 0, 0)));
  for (int k = 0; k < 9; ++k) X = g.Step(0.1, 0.1, &v);
  EXPECT_TRUE(g.at_pregrasp());
  EXPECT_NEAR(X.translation().x(), 0.1, 1e-9);
  EXPECT_NEAR(OrientationError(grasp.linear(), X.linear()).norm(), 0.0, 1e-9);
  X = g.Step(0.1, 0.1, &v);
  EXPECT_NEAR(X.translation().x(), 0.105, 1e-9);  // half speed on the last leg
  for (int k = 0; k < 30; ++k) X = g.Step(0.1, 0.1, &v);
  EXPECT_TRUE(X.translation().isApprox(grasp.translation()));
  EXPECT_TRUE(v.isZero());
  g.UpdateReached(X, 0.01, 0.05);
  EXPECT_TRUE(g.reached());
}

// The path's shape from the config: the hand turned halfway to the pre-grasp, the final
// approach at full speed.
TEST(GraspPoseGenerator, PathShapeSetsTheTurnAndTheFinalSpeed) {
  GraspPoseGenerator g;
  Isometry3d grasp = Isometry3d::Identity();
  grasp.translation() = Vector3d(0.2, 0, 0);
  grasp.linear() = Eigen::AngleAxisd(0.4, Vector3d::UnitZ()).toRotationMatrix();
  g.SetPathShape(0.5, 1.0);
  g.Start(Isometry3d::Identity(), Vector3d(0.1, 0, 0), grasp);
  Vector3d v;
  Isometry3d X;
  for (int k = 0; k < 5; ++k) X = g.Step(0.1, 0.1, &v);
  EXPECT_NEAR(X.translation().x(), 0.05, 1e-9);
  EXPECT_NEAR(OrientationError(grasp.linear(), X.linear()).norm(), 0.0, 1e-9);
  for (int k = 0; k < 5; ++k) X = g.Step(0.1, 0.1, &v);
  ASSERT_TRUE(g.at_pregrasp());
  X = g.Step(0.1, 0.1, &v);
  EXPECT_NEAR(X.translation().x(), 0.11, 1e-9);  // full speed on the last leg
}

// A hand that starts below a top-down pre-grasp (left low by the crouch, beside a tall box)
// first rises straight up to the pre-grasp's height, then goes across: the straight line
// would sweep it through the box's top edge. A start above the pre-grasp goes straight.
TEST(GraspPoseGenerator, AHandBelowThePreGraspRisesToItsHeightFirst) {
  GraspPoseGenerator g;
  g.SetPathShape(0.7, 0.5, /*rise_first=*/0.01);
  Isometry3d start = Isometry3d::Identity();
  start.translation() = Vector3d(0, 0, 0.18);
  Isometry3d grasp = Isometry3d::Identity();
  grasp.translation() = Vector3d(0.12, 0, 0.117);
  const Vector3d pregrasp(0.12, 0, 0.217);
  g.Start(start, pregrasp, grasp, /*settle_at_pregrasp=*/true);
  EXPECT_TRUE(g.rises_first());
  Vector3d v;
  Isometry3d X;
  // 0.037 m up, then 0.12 m across, at 0.1 m/s in 0.01 s steps.
  for (int k = 0; k < 3; ++k) X = g.Step(0.1, 0.01, &v);
  EXPECT_NEAR(X.translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(X.translation().z(), 0.183, 1e-9);
  EXPECT_TRUE(v.isApprox(Vector3d(0, 0, 0.1)));
  double min_z = 1.0;  // of the points off the vertical
  for (int k = 0; k < 300 && !g.at_pregrasp(); ++k) {
    X = g.Step(0.1, 0.01, &v);
    if (X.translation().x() > 1e-9) min_z = std::min(min_z, X.translation().z());
  }
  ASSERT_TRUE(g.at_pregrasp());
  EXPECT_NEAR(min_z, 0.217, 1e-9);  // across at the pre-grasp's height only
  EXPECT_TRUE(X.translation().isApprox(pregrasp, 1e-9));
  // Above the pre-grasp (a side grasp lower than the hand): the straight line.
  start.translation() = Vector3d(0, 0, 0.30);
  g.Start(start, pregrasp, grasp);
  EXPECT_FALSE(g.rises_first());
  X = g.Step(0.1, 0.01, &v);
  EXPECT_GT(X.translation().x(), 0.0);
  EXPECT_LT(X.translation().z(), 0.30);
}

TEST(GraspPoseGenerator, WithSettlingTheFinalApproachWaitsForTheToolAtThePreGrasp) {
  GraspPoseGenerator g;
  Isometry3d grasp = Isometry3d::Identity();
  grasp.translation() = Vector3d(0.2, 0, 0);
  g.Start(Isometry3d::Identity(), Vector3d(0.1, 0, 0), grasp, /*settle_at_pregrasp=*/true);
  Vector3d v;
  Isometry3d X;
  for (int k = 0; k < 12; ++k) X = g.Step(0.1, 0.1, &v);
  ASSERT_TRUE(g.waiting());
  EXPECT_NEAR(X.translation().x(), 0.1, 1e-9);
  EXPECT_TRUE(v.isZero());
  // The tool lags 3 cm behind: the reference stays at the pre-grasp ...
  Isometry3d tool = Isometry3d::Identity();
  tool.translation() = Vector3d(0.07, 0, 0);
  for (int k = 0; k < 10; ++k) {
    g.Settle(tool, 0.012, 0.1, 2.0, 0.1);
    X = g.Step(0.1, 0.1, &v);
  }
  EXPECT_TRUE(g.waiting());
  EXPECT_NEAR(X.translation().x(), 0.1, 1e-9);
  // ... until it arrives; then the approach goes on.
  tool.translation() = Vector3d(0.095, 0, 0);
  g.Settle(tool, 0.012, 0.1, 2.0, 0.1);
  EXPECT_FALSE(g.waiting());
  X = g.Step(0.1, 0.1, &v);
  EXPECT_GT(X.translation().x(), 0.1);
  // A tool that never arrives releases the approach after max_wait.
  g.Start(Isometry3d::Identity(), Vector3d(0.1, 0, 0), grasp, true);
  for (int k = 0; k < 12; ++k) X = g.Step(0.1, 0.1, &v);
  tool.translation() = Vector3d(0.0, 0, 0);
  int ticks = 0;
  while (g.waiting() && ticks < 100) {
    g.Settle(tool, 0.012, 0.1, 2.0, 0.1);
    ++ticks;
  }
  EXPECT_EQ(ticks, 20);
}

TEST(GraspPoseGenerator, ToolRotationFromTheGripperFrame) {
  const Matrix3d R = ToolRotationFromGrasp(Matrix3d::Identity());
  EXPECT_TRUE(R.col(2).isApprox(Vector3d(1, 0, 0)));  // flange z = approach
  EXPECT_TRUE(R.col(0).isApprox(Vector3d(0, 1, 0)));  // opening axis = closing direction
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(BaseGenerators, MaintainPoseDrivesBackToTheStart) {
  MaintainPoseGenerator g;
  g.Start(PlanarPose(0, 0, 0));
  const BaseTwist t = g.Step(PlanarPose(0.1, 0, 0.1), 1.0, 0.3, 0.5, 0.02, 0.03);
  EXPECT_NEAR(t.v_B.x(), -0.1 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(t.v_B.y(), 0.1 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(t.w_B.z(), -0.1, 1e-12);
  EXPECT_FALSE(g.reached());
  g.Step(PlanarPose(0.005, 0, 0.01), 1.0, 0.3, 0.5, 0.02, 0.03);
  EXPECT_TRUE(g.reached());
}

TEST(BaseGenerators, RotateYawPiTurnsExactlyHalfARevolution) {
  RotateYawPiGenerator g;
  double yaw = 2.5;  // crosses +-pi on the way
  g.Start(PlanarPose(0, 0, yaw));
  for (int k = 0; k < 20000 && !g.reached(); ++k) {
    const BaseTwist t = g.Step(PlanarPose(0, 0, yaw), 1.5, 0.5, 0.01);
    if (k == 0) {
      EXPECT_DOUBLE_EQ(t.w_B.z(), 0.5);  // saturated at the start
    }
    yaw = WrapAngle(yaw + t.w_B.z() * 0.001);
  }
  EXPECT_TRUE(g.reached());
  EXPECT_NEAR(g.turned(), M_PI, 0.011);
  EXPECT_NEAR(WrapAngle(yaw - (2.5 + M_PI)), 0.0, 0.011);
}

TEST(BaseGenerators, ForwardAndYawFromTheEndEffectorObjectGeometry) {
  const EeObjectGeometry g = ComputeEeObject(Vector3d(1, 0, 0.5), Vector3d(2, 1, -0.4));
  EXPECT_NEAR(g.distance, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g.yaw_error, M_PI / 4, 1e-12);
  bool reached = true;
  EXPECT_DOUBLE_EQ(MoveForwardDistance(1.0, 0.6, 1.0, 0.3, 0.1, 0.02, &reached).v_B.x(), 0.3);
  EXPECT_FALSE(reached);
  EXPECT_NEAR(MoveForwardDistance(0.61, 0.6, 1.0, 0.3, 0.1, 0.02, &reached).v_B.x(), 0.01, 1e-12);
  EXPECT_TRUE(reached);
  EXPECT_DOUBLE_EQ(MoveForwardDistance(0.3, 0.6, 1.0, 0.3, 0.1, 0.02, &reached).v_B.x(), -0.1);
  EXPECT_NEAR(RotateYawAsEe(0.2, 1.5, 0.5, 0.03, &reached).w_B.z(), 0.3, 1e-12);
  EXPECT_FALSE(reached);
  EXPECT_DOUBLE_EQ(RotateYawAsEe(-1.0, 1.5, 0.5, 0.03, &reached).w_B.z(), -0.5);
  EXPECT_NEAR(RotateYawAsEe(0.01, 1.5, 0.5, 0.03, &reached).w_B.z(), 0.015, 1e-12);
  EXPECT_TRUE(reached);
}

TEST(BaseGenerators, GraspWorkspaceAndPitch) {
  bool reached = true;
  // Too far: forward at the speed limit; inside [min_reach, reach]: still; too close: backward.
  EXPECT_DOUBLE_EQ(MoveForwardGrasp(Vector3d(1.0, 0, -0.4), 0.3, 0.5, 1.0, 0.3, 0.1, 0.02, 1.5, 0.5,
                                    0.35, &reached)
                       .v_B.x(),
                   0.3);
  EXPECT_FALSE(reached);
  EXPECT_DOUBLE_EQ(MoveForwardGrasp(Vector3d(0.4, 0.1, 0), 0.3, 0.5, 1.0, 0.3, 0.1, 0.02, 1.5, 0.5,
                                    0.35, &reached)
                       .v_B.x(),
                   0.0);
  EXPECT_TRUE(reached);
  EXPECT_NEAR(
      MoveForwardGrasp(Vector3d(0.2, 0, 0), 0.3, 0.5, 1.0, 0.3, 0.1, 0.02, 1.5, 0.5, 0.35, &reached)
          .v_B.x(),
      -0.1, 1e-12);
  EXPECT_FALSE(reached);
  // In reach but 0.6 rad to the left: turn left until within max_bearing.
  const BaseTwist turn = MoveForwardGrasp(Vector3d(0.33, 0.23, 0), 0.3, 0.5, 1.0, 0.3, 0.1, 0.02,
                                          1.5, 0.5, 0.35, &reached);
  EXPECT_DOUBLE_EQ(turn.v_B.x(), 0.0);
  EXPECT_DOUBLE_EQ(turn.w_B.z(), 0.5);
  EXPECT_FALSE(reached);
  // A grasp above crouch_below keeps the nominal stance; lower ones crouch and pitch.
  GraspStance s = AdjustPitch(0.56, 0.35, 0.46, 2.0, 0.3);
  EXPECT_DOUBLE_EQ(s.body_height, 0.0);
  EXPECT_DOUBLE_EQ(s.pitch, 0.0);
  s = AdjustPitch(0.30, 0.35, 0.46, 2.0, 0.3);
  EXPECT_DOUBLE_EQ(s.body_height, 0.46);
  EXPECT_NEAR(s.pitch, 0.1, 1e-12);
  s = AdjustPitch(0.05, 0.35, 0.46, 2.0, 0.3);
  EXPECT_DOUBLE_EQ(s.pitch, 0.3);
}

}  // namespace
}  // namespace quadsag::arm_control
