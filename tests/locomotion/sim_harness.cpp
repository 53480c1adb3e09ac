#include "sim_harness.hpp"

namespace quadsag::locomotion::testing {
namespace {

// Joint PD at q_des with gravity compensation; gravity in the arm base frame from the trunk's
// current attitude (as in sim/world/test/world_test.cpp).
arm_command_t HoldArm(const sim::World& world, const robot_state_t& state,
                      const model::ArmVector& q_des, double kp, double kd) {
  arm_command_t cmd{};
  cmd.utime = state.utime;
  model::ArmVector q;
  for (int i = 0; i < 7; ++i) q[i] = state.arm_q[i];
  const Eigen::Quaterniond q_WB(state.quat_WB[0], state.quat_WB[1], state.quat_WB[2],
                                state.quat_WB[3]);
  const Eigen::Matrix3d R_WA = q_WB.toRotationMatrix() * world.model().arm().X_BA().linear();
  model::ArmModel arm = world.model().arm();
  arm.set_gravity_A(R_WA.transpose() * Eigen::Vector3d(0, 0, -9.81));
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

}  // namespace

SimHarness::SimHarness() {
  if (!model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_,
                                   &error_)) {
    return;
  }
  if (!LoadTrunkControllerConfig(QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml",
                                 &config_, &error_)) {
    return;
  }
  world_ = std::make_unique<sim::World>(desc_, sim::WorldOptions{});
  sim::SceneSpec scene;
  scene.name = "locomotion_test";
  scene.X_WB = Eigen::Isometry3d(Eigen::Translation3d(0, 0, desc_.trunk.nominal_height));
  if (!world_->Load(scene, &error_)) return;
  controller_ = std::make_unique<TrunkController>(desc_, config_);
  arm_q_des_ = world_->model().arm().home_q();
  command_.gait = base_command_t::GAIT_STAND;
  world_->GetRobotState(&state_);
  controller_state_ = state_;
  ok_ = true;
}

void SimHarness::Run(double seconds, const std::function<void(double)>& each_ms) {
  const int steps = static_cast<int>(std::lround(seconds / world_->options().step));
  for (int k = 0; k < steps; ++k) {
    world_->GetRobotState(&state_);
    if (each_ms) each_ms(time());
    if (!freeze_state) controller_state_ = state_;
    if (state_.utime % 4000 == 0) {
      if (!freeze_command) command_.utime = state_.utime;
      leg_command_ = controller_->Step(controller_state_, command_, state_.utime);
      leg_command_.utime = state_.utime;
      world_->SetLegCommand(leg_command_);
    }
    world_->SetArmCommand(HoldArm(*world_, state_, arm_q_des_, 80, 8));
    world_->Step();
  }
  world_->GetRobotState(&state_);
}

bool SimHarness::fallen() const {
  sim_truth_t truth;
  world_->GetTruth(&truth);
  return truth.robot_fallen;
}

Eigen::Vector3d SimHarness::p_WB() const {
  return Eigen::Vector3d(state_.p_WB[0], state_.p_WB[1], state_.p_WB[2]);
}

double SimHarness::Yaw(const robot_state_t& s) {
  const Eigen::Quaterniond q(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

double SimHarness::yaw() const {
  return Yaw(state_);
}

double SimHarness::roll() const {
  const Eigen::Quaterniond q(state_.quat_WB[0], state_.quat_WB[1], state_.quat_WB[2],
                             state_.quat_WB[3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}

double SimHarness::pitch() const {
  const Eigen::Quaterniond q(state_.quat_WB[0], state_.quat_WB[1], state_.quat_WB[2],
                             state_.quat_WB[3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
}

model::FootPositions SimHarness::FeetInWorld() const {
  const Eigen::Quaterniond q(state_.quat_WB[0], state_.quat_WB[1], state_.quat_WB[2],
                             state_.quat_WB[3]);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = q.normalized().toRotationMatrix();
  X_WB.translation() = p_WB();
  model::LegJointVector q_legs;
  for (int i = 0; i < 12; ++i) q_legs[i] = state_.leg_q[i];
  return world_->model().FootPositionsInWorld(X_WB, q_legs);
}

}  // namespace quadsag::locomotion::testing
