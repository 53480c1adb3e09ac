#include "quadsag/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quadsag::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

model::RobotDescription LoadRobot() {
  model::RobotDescription desc;
  std::string error;
  EXPECT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc,
                                          &error))
      << error;
  return desc;
}

SceneSpec EmptyScene(double height) {
  SceneSpec s;
  s.name = "test";
  s.X_WB = Isometry3d(Eigen::Translation3d(0, 0, height));
  return s;
}

// Joint PD at the home posture plus the static share of the weight on each foot.
leg_command_t HoldLegs(const World& world, const robot_state_t& state, double kp, double kd,
                       bool gravity_feed_forward) {
  leg_command_t cmd{};
  cmd.utime = state.utime;
  const model::LegJointVector home = world.model().home_leg_q();
  const double weight = world.model().total_mass() * 9.81 / 4.0;
  for (int leg = 0; leg < 4; ++leg) {
    const auto& lm = world.model().leg(static_cast<model::LegId>(leg));
    const Vector3d q(state.leg_q[3 * leg], state.leg_q[3 * leg + 1], state.leg_q[3 * leg + 2]);
    const Vector3d tau = -lm.FootJacobian(q).transpose() * Vector3d(0, 0, weight);
    for (int j = 0; j < 3; ++j) {
      const int i = 3 * leg + j;
      cmd.q_des[i] = home[i];
      cmd.kp[i] = kp;
      cmd.kd[i] = kd;
      cmd.tau_ff[i] = gravity_feed_forward ? tau[j] : 0.0;
    }
  }
  return cmd;
}

arm_command_t HoldArm(const World& world, const robot_state_t& state,
                      const model::ArmVector& q_des, double kp, double kd) {
  arm_command_t cmd{};
  cmd.utime = state.utime;
  model::ArmVector q;
  for (int i = 0; i < 7; ++i) q[i] = state.arm_q[i];
  // Gravity in the arm base frame through the trunk's current attitude.
  const Eigen::Quaterniond q_WB(state.quat_WB[0], state.quat_WB[1], state.quat_WB[2],
                                state.quat_WB[3]);
  const Eigen::Matrix3d R_WA = q_WB.toRotationMatrix() * world.model().arm().X_BA().linear();
  model::ArmModel arm = world.model().arm();
  arm.set_gravity_A(R_WA.transpose() * Vector3d(0, 0, -9.81));
  const model::ArmVector g = arm.GravityTorque(q);
  for (int i = 0; i < 7; ++i) {
    cmd.q_des[i] = q_des[i];
    cmd.kp[i] = kp;
    cmd.kd[i] = kd;
    cmd.tau_ff[i] = g[i];
  }
  cmd.gripper_mode = arm_command_t::GRIPPER_HOLD;
  return cmd;
}

TEST(World, StandsTenSecondsOnJointPdAtHome) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  ASSERT_TRUE(world.Load(EmptyScene(desc.trunk.nominal_height), nullptr));
  robot_state_t state;
  world.GetRobotState(&state);
  const double start_height = state.p_WB[2];
  double min_h = 1e9, max_h = -1e9;
  for (int k = 0; k < 10000; ++k) {
    world.GetRobotState(&state);
    if (k % 4 == 0) world.SetLegCommand(HoldLegs(world, state, 400, 26, false));
    world.SetArmCommand(HoldArm(world, state, world.model().arm().home_q(), 50, 5));
    world.Step();
    if (k > 500) {
      min_h = std::min(min_h, state.p_WB[2]);
      max_h = std::max(max_h, state.p_WB[2]);
    }
  }
  world.GetRobotState(&state);
  EXPECT_NEAR(state.p_WB[2], start_height, 0.03);
  EXPECT_GT(min_h, start_height - 0.03);
  EXPECT_LT(max_h, start_height + 0.03);
  for (int f = 0; f < 4; ++f) EXPECT_TRUE(state.foot_contact[f]) << f;
  double total = 0;
  for (int f = 0; f < 4; ++f) total += state.foot_force[f];
  EXPECT_NEAR(total, world.model().total_mass() * 9.81, 0.1 * world.model().total_mass() * 9.81);
  EXPECT_EQ(state.leg_mode, int8_t{robot_state_t::MODE_COMMANDED});
  sim_truth_t truth;
  world.GetTruth(&truth);
  EXPECT_FALSE(truth.robot_fallen);
}

}  // namespace
}  // namespace quadsag::sim
