#include "quadsag/locomotion/swing.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace quadsag::locomotion {
namespace {

using Eigen::Vector3d;

TEST(SwingTrajectory, StartsAndEndsAtTheFootholdsAtRest) {
  const Vector3d p0(0.3, 0.3, 0.02), p1(0.45, 0.28, 0.02);
  const SwingPoint a = SwingTrajectory(p0, p1, 0.1, 0.2, 0.0);
  const SwingPoint b = SwingTrajectory(p0, p1, 0.1, 0.2, 1.0);
  EXPECT_TRUE(a.p_W.isApprox(p0, 1e-12));
  EXPECT_TRUE(b.p_W.isApprox(p1, 1e-12));
  EXPECT_LT(a.v_W.norm(), 1e-12);
  EXPECT_LT(b.v_W.norm(), 1e-12);
}

TEST(SwingTrajectory, PeaksAtTheHeightMidSwing) {
  const Vector3d p0(0, 0, 0.02), p1(0.2, 0, 0.02);
  const SwingPoint mid = SwingTrajectory(p0, p1, 0.1, 0.2, 0.5);
  EXPECT_NEAR(mid.p_W.z(), 0.12, 1e-12);
  EXPECT_NEAR(mid.p_W.x(), 0.1, 1e-12);
  EXPECT_NEAR(mid.v_W.z(), 0.0, 1e-12);
  double highest = 0;
  for (int i = 0; i <= 100; ++i)
    highest = std::max(highest, SwingTrajectory(p0, p1, 0.1, 0.2, i / 100.0).p_W.z());
  EXPECT_NEAR(highest, 0.12, 1e-9);
}

TEST(SwingTrajectory, VelocityIsTheDerivativeOfPosition) {
  const Vector3d p0(0.1, -0.2, 0.0), p1(0.3, -0.1, 0.05);
  const double duration = 0.2, h = 1e-6;
  for (double s : {0.1, 0.3, 0.5, 0.77, 0.9}) {
    const Vector3d numeric = (SwingTrajectory(p0, p1, 0.08, duration, s + h).p_W -
                              SwingTrajectory(p0, p1, 0.08, duration, s - h).p_W) /
                             (2 * h * duration);
    EXPECT_TRUE(SwingTrajectory(p0, p1, 0.08, duration, s).v_W.isApprox(numeric, 1e-5)) << s;
  }
}

TEST(SwingTrajectory, ClampsProgress) {
  const Vector3d p0(0, 0, 0), p1(1, 0, 0);
  EXPECT_TRUE(SwingTrajectory(p0, p1, 0.1, 0.2, -0.5).p_W.isApprox(p0));
  EXPECT_TRUE(SwingTrajectory(p0, p1, 0.1, 0.2, 1.5).p_W.isApprox(p1));
}

FootholdInput Standing() {
  FootholdInput in;
  in.p_W_nominal = Vector3d(0.37, 0.32, 0.5);
  in.r_W_nominal = Vector3d(0.37, 0.32, 0);
  in.stance_duration = 0.3;
  in.capture_gain = 0.1;
  in.max_step = 0.25;
  in.ground_z = 0.02;
  return in;
}

TEST(RaibertFoothold, AtRestIsTheNominalPlaceOnTheGround) {
  const Vector3d p = RaibertFoothold(Standing());
  EXPECT_TRUE(p.isApprox(Vector3d(0.37, 0.32, 0.02), 1e-12));
}

TEST(RaibertFoothold, LeadsByHalfAStanceOfTheCommandedVelocity) {
  FootholdInput in = Standing();
  in.v_W = in.v_W_des = Vector3d(0.3, 0, 0);
  in.time_to_touchdown = 0.1;
  const Vector3d p = RaibertFoothold(in);
  EXPECT_NEAR(p.x(), 0.37 + 0.3 * 0.1 + 0.3 * 0.15, 1e-12);
  EXPECT_NEAR(p.y(), 0.32, 1e-12);
}

TEST(RaibertFoothold, CaptureTermStepsTowardsTheVelocityError) {
  FootholdInput in = Standing();
  in.v_W = Vector3d(0, 0.4, 0);  // pushed sideways, asked to stand
  const Vector3d p = RaibertFoothold(in);
  EXPECT_NEAR(p.y(), 0.32 + 0.1 * 0.4, 1e-12);
}

TEST(RaibertFoothold, YawRateMovesTheFootAlongTheTurn) {
  FootholdInput in = Standing();
  in.yaw_rate_des = 0.5;
  const Vector3d p = RaibertFoothold(in);
  // The left-front hip moves towards -x, +y when the base turns left: w x r = (-0.16, 0.185).
  EXPECT_NEAR(p.x(), 0.37 - 0.5 * 0.32 * 0.15, 1e-12);
  EXPECT_NEAR(p.y(), 0.32 + 0.5 * 0.37 * 0.15, 1e-12);
}

TEST(RaibertFoothold, OffsetIsClamped) {
  FootholdInput in = Standing();
  in.v_W = Vector3d(5, 0, 0);
  const Vector3d p = RaibertFoothold(in);
  EXPECT_NEAR((p - Vector3d(0.37, 0.32, 0.02)).norm(), 0.25, 1e-12);
}

}  // namespace
}  // namespace quadsag::locomotion
