// The grasp pose unit on the arm model: the tool centre goes to the pre-grasp, then along the
// approach to the grasp, and the unit reports reached within the grasp tolerances.
#include "quadsag/arm_control/grasp_pose_unit.hpp"

#include "unit_sim.hpp"

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using Eigen::Vector3d;
using model::ArmFrame;
class GraspPoseUnitTest : public testing::UnitSim {
 protected:
  // Commands a grasp `grasp_ahead` m ahead of the tool along its approach axis (tool z), the
  // pre-grasp `pre_ahead` m ahead, the hand turned as it is now.
  void CommandGraspAhead(double grasp_ahead, double pre_ahead) {
    const Eigen::Isometry3d X_W_tool = X_WA() * tick_.kin.pose(ArmFrame::kToolCentre);
    R_tool_ = X_W_tool.linear();
    Eigen::Matrix3d R_WG;
    R_WG.col(0) = R_tool_.col(2);  // approach
    R_WG.col(1) = R_tool_.col(0);  // closing
    R_WG.col(2) = R_tool_.col(1);
    ASSERT_TRUE(ToolRotationFromGrasp(R_WG).isApprox(R_tool_, 1e-12));
    p_grasp_ = X_W_tool.translation() + grasp_ahead * R_tool_.col(2);
    const Vector3d p_pre = X_W_tool.translation() + pre_ahead * R_tool_.col(2);
    const Eigen::Quaterniond quat(R_WG);
    sag_.has_grasp = true;
    sag_.grasp.quat_WG[0] = quat.w();
    sag_.grasp.quat_WG[1] = quat.x();
    sag_.grasp.quat_WG[2] = quat.y();
    sag_.grasp.quat_WG[3] = quat.z();
    for (int i = 0; i < 3; ++i) {
      sag_.grasp.p_W_tcp[i] = p_grasp_[i];
      sag_.grasp.p_W_pregrasp[i] = p_pre[i];
    }
  }
  Eigen::Isometry3d X_WA() const { return X_WB_ * arm_->X_BA(); }

  Eigen::Matrix3d R_tool_ = Eigen::Matrix3d::Identity();
  Vector3d p_grasp_ = Vector3d::Zero();
};

TEST_F(GraspPoseUnitTest, ToolReachesTheGraspAlongTheApproach) {
  const Eigen::Isometry3d X_WA = this->X_WA();
  CommandGraspAhead(0.08, 0.03);
  const Vector3d p_grasp = p_grasp_;
  const Eigen::Matrix3d R_tool = R_tool_;
  GraspPoseUnit unit(config_);
  Begin(unit, true, true);
  Tick(unit, true, true);
  EXPECT_EQ(unit.Reached(), 0);
  EXPECT_TRUE(unit.generator().p_W_grasp().isApprox(p_grasp, 1e-12));
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(command_.kp[i], 0.0) << i;  // all by impedance
  const double t = RunUntilReached(unit, true, true, Cmd::ARM_GRASP_POSE, 10.0);
  ASSERT_GT(t, 0);
  // Not before the path could take it there at the grasp speed.
  EXPECT_GT(t, 0.05 / config_.grasp_speed);
  const Eigen::Isometry3d X_W_end = X_WA * tick_.kin.pose(ArmFrame::kToolCentre);
  EXPECT_LE((X_W_end.translation() - p_grasp).norm(), config_.grasp_position_tolerance);
  EXPECT_LE(Eigen::AngleAxisd(X_W_end.linear().transpose() * R_tool).angle(),
            config_.grasp_orientation_tolerance);
}

// The supervisor's closed-loop reach shifts the same grasp (tool centre and pre-grasp alike)
// by up to 2 cm: the path shifts with it and keeps its progress (no restart back through the
// pre-grasp), and the tool ends at the shifted grasp.
TEST_F(GraspPoseUnitTest, AShiftedGraspShiftsThePathWithoutARestart) {
  const Eigen::Isometry3d X_WA = this->X_WA();
  CommandGraspAhead(0.08, 0.03);
  const Vector3d p_grasp = p_grasp_;
  GraspPoseUnit unit(config_);
  Begin(unit, true, true);
  for (int i = 0; i < 2000 && !unit.generator().at_pregrasp(); ++i) Tick(unit, true, true);
  ASSERT_TRUE(unit.generator().at_pregrasp());
  const Vector3d shift(0.015, -0.01, 0.0);
  for (int i = 0; i < 3; ++i) {
    sag_.grasp.p_W_tcp[i] += shift[i];
    sag_.grasp.p_W_pregrasp[i] += shift[i];
  }
  Tick(unit, true, true);
  EXPECT_TRUE(unit.generator().at_pregrasp()) << "restarted instead of shifted";
  EXPECT_TRUE(unit.generator().p_W_grasp().isApprox(p_grasp + shift, 1e-12));
  ASSERT_GT(RunUntilReached(unit, true, true, Cmd::ARM_GRASP_POSE, 10.0), 0);
  const Vector3d p_end = (X_WA * tick_.kin.pose(ArmFrame::kToolCentre)).translation();
  EXPECT_LE((p_end - (p_grasp + shift)).norm(), config_.grasp_position_tolerance);
  // A larger move (5 cm) is a new grasp: the path restarts from the tool.
  sag_.grasp.p_W_tcp[0] += 0.05;
  sag_.grasp.p_W_pregrasp[0] += 0.05;
  Tick(unit, true, true);
  EXPECT_FALSE(unit.generator().at_pregrasp());
}

// A grasp that moves restarts the path from where the tool is; Start() forgets the old one.
TEST_F(GraspPoseUnitTest, AMovedGraspRestartsThePath) {
  sag_.has_grasp = true;
  sag_.grasp.quat_WG[0] = 1;
  const Eigen::Isometry3d X_WA = X_WB_ * arm_->X_BA();
  const Vector3d p_tool = X_WA * tick_.kin.pose(ArmFrame::kToolCentre).translation();
  for (int i = 0; i < 3; ++i) sag_.grasp.p_W_tcp[i] = sag_.grasp.p_W_pregrasp[i] = p_tool[i];
  GraspPoseUnit unit(config_);
  Begin(unit, true, true);
  Tick(unit, true, true);
  EXPECT_TRUE(unit.generator().p_W_grasp().isApprox(p_tool, 1e-12));
  sag_.grasp.p_W_tcp[0] += 0.02;
  Tick(unit, true, true);
  EXPECT_NEAR(unit.generator().p_W_grasp().x(), p_tool.x() + 0.02, 1e-12);
}

}  // namespace
}  // namespace quadsag::arm_control
