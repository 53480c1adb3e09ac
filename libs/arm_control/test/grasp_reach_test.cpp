// Reachability of grasp candidates from the stance the grasp units will take (grasp_reach.hpp).
#include "quadsag/arm_control/grasp_reach.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "arm_fixture.hpp"
#include "quadsag/arm_control/generators.hpp"
#include "quadsag/model/description.hpp"

namespace quadsag::arm_control {
namespace {

using Eigen::Vector3d;

class GraspReachTest : public testing::ArmFixture {
 protected:
  // A grasp at p (W) approaching along `approach`, closing along `closing`.
  static grasp_t Grasp(const Vector3d& p, const Vector3d& approach, const Vector3d& closing) {
    grasp_t g{};
    Eigen::Matrix3d R;
    R.col(0) = approach.normalized();
    R.col(1) = (closing - closing.dot(R.col(0)) * R.col(0)).normalized();
    R.col(2) = R.col(0).cross(R.col(1));
    const Eigen::Quaterniond q(R);
    g.quat_WG[0] = q.w(), g.quat_WG[1] = q.x(), g.quat_WG[2] = q.y(), g.quat_WG[3] = q.z();
    const Vector3d pre = p - 0.10 * R.col(0);
    for (int i = 0; i < 3; ++i) g.p_W_tcp[i] = p[i], g.p_W_pregrasp[i] = pre[i];
    g.width = 0.06;
    return g;
  }

  GraspReachOptions options_;
};

TEST_F(GraspReachTest, GraspsOnTheGroundAndOnATableAheadAreReachable) {
  for (const Vector3d& p :
       {Vector3d(1.6, 0.3, 0.03), Vector3d(1.2, -0.5, 0.09), Vector3d(1.0, 0.0, 0.45)}) {
    const GraspReachResult top =
        CheckGraspReach(Grasp(p, {0.3, 0, -1}, {0, 1, 0}), X_WB_, *arm_, config_, options_);
    EXPECT_TRUE(top.reachable) << p.transpose() << ": " << top.why;
    const GraspReachResult side = CheckGraspReach(
        Grasp(p + Vector3d(0, 0, 0.05), {1, 0, -0.3}, {0, 1, 0}), X_WB_, *arm_, config_, options_);
    EXPECT_TRUE(side.reachable) << p.transpose() << ": " << side.why;
  }
}

TEST_F(GraspReachTest, TheStanceFacesThePreGraspWithinTheWorkspaceAndCrouchesForLowGrasps) {
  const grasp_t g = Grasp({2.0, 1.0, 0.03}, {0, 0, -1}, {0, 1, 0});
  const Eigen::Isometry3d X = PredictGraspStance(g, X_WB_, *arm_, config_);
  const Eigen::Vector3d p_WA = X * arm_->X_BA().translation();
  const double r = (Vector3d(g.p_W_pregrasp[0], g.p_W_pregrasp[1], 0) - p_WA).head<2>().norm();
  EXPECT_NEAR(r, config_.workspace_reach, 1e-9);
  EXPECT_NEAR(YawOf(X.linear()), std::atan2(1.0, 2.0), 0.1);
  EXPECT_NEAR(X.translation().z(), config_.crouch_height, 1e-9);
  EXPECT_NEAR(PitchOf(X.linear()), config_.max_pitch, 1e-6);
}

TEST_F(GraspReachTest, UnreachableCandidatesAreDroppedWithTheReason) {
  // Below the ground.
  GraspReachResult r = CheckGraspReach(Grasp({1.2, 0, -0.35}, {0, 0, -1}, {0, 1, 0}), X_WB_, *arm_,
                                       config_, options_);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.why.find("out of reach"), std::string::npos) << r.why;
  // Approaching from below, towards the sky.
  r = CheckGraspReach(Grasp({1.2, 0, 0.05}, {0, 0, 1}, {0, 1, 0}), X_WB_, *arm_, config_, options_);
  EXPECT_FALSE(r.reachable) << "approach from below";
  EXPECT_FALSE(r.why.empty());
  // A lift far above the arm's reach.
  options_.lift_height = 1.5;
  r = CheckGraspReach(Grasp({1.2, 0, 0.05}, {0.3, 0, -1}, {0, 1, 0}), X_WB_, *arm_, config_,
                      options_);
  EXPECT_FALSE(r.reachable);
  EXPECT_EQ(r.why.rfind("lift", 0), 0u) << r.why;
  // Not a pose at all.
  grasp_t bad = Grasp({1.2, 0, 0.05}, {0, 0, -1}, {0, 1, 0});
  bad.quat_WG[0] = 0.3;
  options_.lift_height = 0.2;
  r = CheckGraspReach(bad, X_WB_, *arm_, config_, options_);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.why.find("quaternion"), std::string::npos) << r.why;
}

}  // namespace
}  // namespace quadsag::arm_control
