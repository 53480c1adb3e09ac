#include "quadsag/arm_control/arm_controller.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include "arm_fixture.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/testing/allocation_counter.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using Eigen::Vector3d;
using model::ArmFrame;

class ArmControllerTest : public testing::ArmFixture {
 protected:
  void SetUp() override {
    ArmFixture::SetUp();
    if (HasFatalFailure()) return;
    controller_ = std::make_unique<ArmController>(*arm_, config_);
    SetArm(config_.home_q);
    state_.quat_WB[0] = 1;
    state_.p_WB[2] = 0.596;
    state_.utime = 1'000'000;
    state_.gripper_opening = 0.085;
  }

  void SetArm(const ArmVector& q) {
    for (int i = 0; i < 7; ++i) {
      state_.arm_q[i] = q[i];
      state_.arm_qd[i] = 0;
    }
  }

  sag_command_t Command(int32_t arm_units, int32_t base_units = 0) const {
    sag_command_t c{};
    c.utime = state_.utime;
    c.sequence = 1;
    c.arm_units = arm_units;
    c.base_units = base_units;
    c.side = 1;
    c.ee_object_distance = 0.6;
    return c;
  }

  // A detection of an object at p_W, seen through the current camera pose.
  detections_t Detection(const Vector3d& p_W) const {
    model::ArmVector q;
    for (int i = 0; i < 7; ++i) q[i] = state_.arm_q[i];
    model::ArmKinematics kin;
    arm_->ForwardKinematics(q, &kin);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Vector3d(state_.p_WB[0], state_.p_WB[1], state_.p_WB[2]);
    const Eigen::Isometry3d X_WC = arm_->X_WF(kin, ArmFrame::kCamera, X_WB);
    const Vector3d p_C = X_WC.inverse() * p_W;
    detections_t d{};
    d.utime = state_.utime;
    d.image_width = 424;
    d.image_height = 240;
    d.num_detections = 1;
    d.detections.resize(1);
    d.detections[0].center_px[0] = 212.26 + 314.625 * p_C.x() / p_C.z();
    d.detections[0].center_px[1] = 120.86 + 314.625 * p_C.y() / p_C.z();
    d.has_target = true;
    d.target_index = 0;
    d.target_center_norm[0] = p_C.x() / p_C.z();
    d.target_center_norm[1] = p_C.y() / p_C.z();
    d.target_3d_valid = true;
    d.target_depth = p_C.z();
    for (int i = 0; i < 3; ++i) {
      d.p_C_target[i] = p_C[i];
      d.p_W_target[i] = p_W[i];
    }
    return d;
  }

  std::unique_ptr<ArmController> controller_;
  robot_state_t state_{};
};

TEST_F(ArmControllerTest, WithoutACommandItHoldsTheArmAgainstGravity) {
  const ArmControllerOutput& out =
      controller_->Step(state_, nullptr, sag_command_t{}, state_.utime);
  EXPECT_EQ(out.status.mode, int8_t{arm_status_t::MODE_NO_COMMAND});
  EXPECT_EQ(out.arm.utime, state_.utime);
  const ArmVector g = arm_->GravityTorque(config_.home_q);  // trunk level: gravity -z in A
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(out.arm.tau_ff[i], g[i], 1e-9) << i;
    EXPECT_DOUBLE_EQ(out.arm.q_des[i], state_.arm_q[i]);
    EXPECT_DOUBLE_EQ(out.arm.kp[i], config_.joint_kp[i]);
  }
  EXPECT_EQ(out.base.gait, int8_t{base_command_t::GAIT_STAND});
  EXPECT_EQ(controller_->counters().no_command_ticks, 1);
}

TEST_F(ArmControllerTest, HomePostureUsesTheDriverJointPdAndReportsReached) {
  ArmVector q = config_.home_q;
  q[0] += 0.3;
  SetArm(q);
  const ArmControllerOutput* out =
      &controller_->Step(state_, nullptr, Command(Cmd::ARM_HOME_POSTURE), state_.utime);
  EXPECT_EQ(controller_->upper_mode(), UpperMode::kHome);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(out->arm.q_des[i], config_.home_q[i]);
  EXPECT_EQ(out->status.reached & Cmd::ARM_HOME_POSTURE, 0);
  SetArm(config_.home_q);
  out = &controller_->Step(state_, nullptr, Command(Cmd::ARM_HOME_POSTURE), state_.utime);
  EXPECT_NE(out->status.reached & Cmd::ARM_HOME_POSTURE, 0);
}

// The near search posture: a joint posture of its own (the camera almost straight down), reached
// like home and reported with its own bit; it wins over home when both are asked for.
TEST_F(ArmControllerTest, LookNearPostureUsesItsOwnJointTargetsAndReportsReached) {
  const ArmControllerOutput* out =
      &controller_->Step(state_, nullptr, Command(Cmd::ARM_LOOK_NEAR), state_.utime);
  EXPECT_EQ(controller_->upper_mode(), UpperMode::kHome);
  EXPECT_EQ(controller_->lower_mode(), LowerMode::kHome);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(out->arm.q_des[i], config_.near_q[i]) << i;
  EXPECT_EQ(out->status.reached & Cmd::ARM_LOOK_NEAR, 0);  // still at home
  SetArm(config_.near_q);
  out = &controller_->Step(
      state_, nullptr, Command(int32_t{Cmd::ARM_LOOK_NEAR} | Cmd::ARM_HOME_POSTURE), state_.utime);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(out->arm.q_des[i], config_.near_q[i]) << i;
  EXPECT_NE(out->status.reached & Cmd::ARM_LOOK_NEAR, 0);
  EXPECT_EQ(out->status.reached & Cmd::ARM_HOME_POSTURE, 0);
  // The camera looks within 15 degrees of straight down, 0.35-0.45 m ahead of the arm base.
  model::ArmKinematics kin;
  arm_->ForwardKinematics(config_.near_q, &kin);
  const Eigen::Isometry3d X_BC = arm_->X_BF(kin, ArmFrame::kCamera);
  EXPECT_LT(X_BC.linear().col(2).z(), std::cos(15 * M_PI / 180) * -1);
  EXPECT_NEAR(X_BC.translation().x() - arm_->X_BA().translation().x(), 0.4, 0.05);
}

// Walk (BASE_MOVE_FORWARD_DISTANCE with the yaw unit): an object nearer to the end-effector than
// the set distance makes the base step back, at most max_backward_speed, until it is there.
TEST_F(ArmControllerTest, WalkStepsBackWhenTheObjectIsCloserThanTheSetDistance) {
  const int32_t walk = int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} | Cmd::BASE_ROTATE_YAW_AS_EE;
  // 0.85 m ahead of B, about 0.05 m from the end-effector at home: 0.55 m too close.
  detections_t d = Detection(Vector3d(0.85, 0.0, 0.05));
  const ArmControllerOutput* out =
      &controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING, walk), state_.utime);
  EXPECT_LT(out->status.ee_object_distance, 0.1);
  EXPECT_DOUBLE_EQ(out->base.v_B[0], -config_.max_backward_speed);
  EXPECT_EQ(out->status.reached & (Cmd::BASE_MOVE_FORWARD_DISTANCE << 16), 0);
  // 5 cm too close: backs up in proportion.
  model::ArmKinematics kin;
  arm_->ForwardKinematics(config_.home_q, &kin);
  const Vector3d p_B_ee = arm_->X_BF(kin, ArmFrame::kEndEffector).translation();
  d = Detection(Vector3d(p_B_ee.x() + 0.55, p_B_ee.y(), 0.05));
  out = &controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING, walk), state_.utime);
  EXPECT_NEAR(out->status.ee_object_distance, 0.55, 1e-9);
  EXPECT_NEAR(out->base.v_B[0], -0.05 * config_.forward_kp, 1e-9);
  // At the set distance: reached, no motion.
  d = Detection(Vector3d(p_B_ee.x() + 0.6, p_B_ee.y(), 0.05));
  out = &controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING, walk), state_.utime);
  EXPECT_NEAR(out->base.v_B[0], 0.0, 1e-9);
  EXPECT_NE(out->status.reached & (Cmd::BASE_MOVE_FORWARD_DISTANCE << 16), 0);
}

TEST_F(ArmControllerTest, JointPdCanBeComputedHereInstead) {
  config_.joint_pd_in_driver = false;
  ArmController c(*arm_, config_);
  ArmVector q = config_.home_q;
  q[1] += 0.01;
  SetArm(q);
  const ArmControllerOutput& out =
      c.Step(state_, nullptr, Command(Cmd::ARM_HOME_POSTURE), state_.utime);
  const ArmVector g = arm_->GravityTorque(q);
  EXPECT_NEAR(out.arm.tau_ff[1], g[1] - config_.joint_kp[1] * 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(out.arm.kp[1], 0.0);
}

TEST_F(ArmControllerTest, WristCircleIsACartesianImpedanceOnJoints124) {
  const ArmControllerOutput& out =
      controller_->Step(state_, nullptr, Command(Cmd::ARM_WRIST_CIRCLE), state_.utime);
  EXPECT_EQ(controller_->upper_mode(), UpperMode::kWristImpedance);
  // Hand computation: the target moved rate * dt along the circle from the home azimuth.
  model::ArmKinematics kin;
  arm_->ForwardKinematics(config_.home_q, &kin);
  const Vector3d p = kin.pose(ArmFrame::kWrist).translation();
  const double az = std::atan2(p.y(), p.x()) + config_.wrist_circle_rate * config_.dt;
  const Vector3d target(p.head<2>().norm() * std::cos(az), p.head<2>().norm() * std::sin(az),
                        p.z());
  EXPECT_TRUE(controller_->wrist_target_A().isApprox(target, 1e-9));
  const Vector3d F = config_.wrist_kp * (target - p);
  const Vector3d tau124 = arm_->WristPositionJacobian(kin).transpose() * F;
  const ArmVector g = arm_->GravityTorque(config_.home_q);
  EXPECT_NEAR(out.arm.tau_ff[0], g[0] + tau124[0], 1e-9);
  EXPECT_NEAR(out.arm.tau_ff[1], g[1] + tau124[1], 1e-9);
  EXPECT_NEAR(out.arm.tau_ff[3], g[3] + tau124[2], 1e-9);
  EXPECT_DOUBLE_EQ(out.arm.kp[0], 0.0);                   // no joint PD on the impedance joints
  EXPECT_DOUBLE_EQ(out.arm.q_des[2], config_.home_q[2]);  // joint 3 held
  EXPECT_DOUBLE_EQ(out.arm.kp[2], config_.joint_kp[2]);
  EXPECT_FALSE(out.status.at_left_limit);
  EXPECT_EQ(out.status.reached & Cmd::ARM_WRIST_CIRCLE, 0);
}

TEST_F(ArmControllerTest, VisualServoingMovesTheWristTargetsAndHoldsWhenStale) {
  const Vector3d p_W(2.0, 0.4, 0.1);
  detections_t d = Detection(p_W);
  const ArmControllerOutput* out =
      &controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING), state_.utime);
  EXPECT_EQ(controller_->lower_mode(), LowerMode::kServo);
  EXPECT_EQ(controller_->upper_mode(), UpperMode::kWristHold);
  EXPECT_TRUE(out->status.target_visible);
  EXPECT_GT(out->status.image_error_norm, 0.05);
  EXPECT_NEAR(out->status.image_error_px[0], d.detections[0].center_px[0] - 212, 1e-9);
  double rate = 0;
  for (int j = 4; j < 7; ++j) rate += std::abs(out->arm.qd_des[j]);
  EXPECT_GT(rate, 0.0);
  EXPECT_DOUBLE_EQ(out->arm.kp[4], config_.servo.kp[0]);
  // The joint rates reduce the feature error to first order.
  model::ArmKinematics kin;
  ArmVector q = config_.home_q;
  arm_->ForwardKinematics(q, &kin);
  const auto J_C = servoing::CameraWristJacobian(*arm_, kin);
  const auto L =
      servoing::ComputeInteractionMatrix(d.target_center_norm[0], d.target_center_norm[1],
                                         d.target_depth, kin.pose(ArmFrame::kCamera).linear());
  const Vector3d qd(out->arm.qd_des[4], out->arm.qd_des[5], out->arm.qd_des[6]);
  const Vector3d e = servoing::Features(d.target_center_norm[0], d.target_center_norm[1],
                                        kin.pose(ArmFrame::kCamera).linear());
  EXPECT_LT(e.dot(L * J_C * qd), 0.0);
  // Stale: 1 s later, no new detection.
  const double q5 = out->arm.q_des[4];
  state_.utime += 1'000'000;
  out = &controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING), state_.utime);
  EXPECT_FALSE(out->status.target_visible);
  EXPECT_DOUBLE_EQ(out->arm.q_des[4], q5);
  EXPECT_DOUBLE_EQ(out->arm.qd_des[4], 0.0);
  EXPECT_GE(controller_->counters().stale_detections, 1);
}

TEST_F(ArmControllerTest, BaseUnitsFollowTheObject) {
  const Vector3d p_W(2.0, 1.0, 0.1);  // front-left, far
  detections_t d = Detection(p_W);
  const int32_t base = int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} | Cmd::BASE_ROTATE_YAW_AS_EE;
  const ArmControllerOutput& out =
      controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING, base), state_.utime);
  EXPECT_GT(out.base.v_B[0], 0.0);
  EXPECT_GT(out.base.w_B[2], 0.0);  // turn left
  EXPECT_GT(out.status.ee_object_distance, 0.6);
  EXPECT_GT(out.status.yaw_error, 0.0);
  // Hand check of the geometry.
  model::ArmKinematics kin;
  arm_->ForwardKinematics(config_.home_q, &kin);
  const Vector3d p_B_ee = arm_->X_BF(kin, ArmFrame::kEndEffector).translation();
  const Vector3d p_B_obj = p_W - Vector3d(0, 0, 0.596);
  EXPECT_NEAR(out.status.ee_object_distance, (p_B_obj - p_B_ee).head<2>().norm(), 1e-9);
  EXPECT_NEAR(out.base.w_B[2],
              std::min(config_.max_yaw_rate, config_.yaw_kp * out.status.yaw_error), 1e-9);
}

TEST_F(ArmControllerTest, RotateYawPiCommandsTheMaximumRateAtTheStart) {
  const ArmControllerOutput& out = controller_->Step(
      state_, nullptr, Command(Cmd::ARM_HOME_POSTURE, Cmd::BASE_ROTATE_YAW_PI), state_.utime);
  EXPECT_DOUBLE_EQ(out.base.w_B[2], config_.max_yaw_rate);
  EXPECT_EQ(out.status.reached & (Cmd::BASE_ROTATE_YAW_PI << 16), 0);
}

TEST_F(ArmControllerTest, GripperModes) {
  sag_command_t c = Command(Cmd::ARM_HOME_POSTURE);
  c.gripper_mode = arm_command_t::GRIPPER_CLOSE;
  c.gripper_force = 0;
  const ArmControllerOutput* out = &controller_->Step(state_, nullptr, c, state_.utime);
  EXPECT_EQ(out->arm.gripper_mode, int8_t{arm_command_t::GRIPPER_CLOSE});
  EXPECT_DOUBLE_EQ(out->arm.gripper_force, config_.default_grip_force);
  c.gripper_force = 1000;
  out = &controller_->Step(state_, nullptr, c, state_.utime);
  EXPECT_DOUBLE_EQ(out->arm.gripper_force, config_.max_grip_force);
  // Fingers still closing (opening shrinking 1 mm per tick): pushing, not holding yet.
  state_.gripper_force = 40;
  for (int i = 0; i < 20; ++i) {
    state_.gripper_opening = 0.085 - 0.001 * i;
    state_.utime += 1000;
    out = &controller_->Step(state_, nullptr, c, state_.utime);
    EXPECT_FALSE(out->status.object_in_gripper);
  }
  // Stopped on the object: holding once still for grip_settle_time.
  const int settle_ticks = static_cast<int>(std::lround(config_.grip_settle_time / config_.dt));
  for (int i = 0; i <= settle_ticks; ++i) {
    state_.gripper_opening = 0.07;
    state_.utime += 1000;
    out = &controller_->Step(state_, nullptr, c, state_.utime);
    EXPECT_EQ(out->status.object_in_gripper, i >= settle_ticks) << i;
  }
  c.gripper_mode = arm_command_t::GRIPPER_OPEN;
  out = &controller_->Step(state_, nullptr, c, state_.utime);
  EXPECT_EQ(out->arm.gripper_mode, int8_t{arm_command_t::GRIPPER_OPEN});
  EXPECT_DOUBLE_EQ(out->arm.gripper_opening, config_.gripper_open_opening);
  EXPECT_FALSE(out->status.object_in_gripper);
}

TEST_F(ArmControllerTest, GraspPoseTakesAllJoints) {
  sag_command_t c = Command(Cmd::ARM_GRASP_POSE);
  c.has_grasp = true;
  c.grasp.p_W_tcp[0] = 1.2;
  c.grasp.p_W_tcp[2] = 0.3;
  c.grasp.p_W_pregrasp[0] = 1.1;
  c.grasp.p_W_pregrasp[2] = 0.3;
  c.grasp.quat_WG[0] = 1;
  const ArmControllerOutput& out = controller_->Step(state_, nullptr, c, state_.utime);
  EXPECT_EQ(controller_->upper_mode(), UpperMode::kPose);
  EXPECT_EQ(controller_->lower_mode(), LowerMode::kPose);
  for (int i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(out.arm.kp[i], 0.0);
    EXPECT_TRUE(std::isfinite(out.arm.tau_ff[i]));
    EXPECT_LE(std::abs(out.arm.tau_ff[i]), arm_->effort_limits()[i]);
  }
  EXPECT_EQ(out.status.reached & Cmd::ARM_GRASP_POSE, 0);
}

TEST_F(ArmControllerTest, BadStateIsHeldAndCounted) {
  controller_->Step(state_, nullptr, Command(Cmd::ARM_HOME_POSTURE), state_.utime);
  robot_state_t bad = state_;
  bad.arm_q[3] = std::numeric_limits<double>::quiet_NaN();
  const ArmControllerOutput& out =
      controller_->Step(bad, nullptr, Command(Cmd::ARM_HOME_POSTURE), state_.utime);
  EXPECT_EQ(controller_->counters().bad_states, 1);
  EXPECT_EQ(out.status.mode, int8_t{arm_status_t::MODE_HOLD_STALE_STATE});
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(std::isfinite(out.arm.tau_ff[i]));
    EXPECT_DOUBLE_EQ(out.arm.q_des[i], state_.arm_q[i]);
    EXPECT_DOUBLE_EQ(out.arm.kd[i], config_.hold_kd);
  }
  const ArmControllerOutput& stale = controller_->HoldStale();
  EXPECT_EQ(stale.arm.utime, state_.utime);
  EXPECT_EQ(controller_->counters().stale_state_holds, 1);
}

TEST_F(ArmControllerTest, BadDetectionIsIgnored) {
  detections_t d = Detection(Vector3d(2, 0.3, 0.1));
  d.target_center_norm[0] = std::numeric_limits<double>::quiet_NaN();
  const ArmControllerOutput& out =
      controller_->Step(state_, &d, Command(Cmd::ARM_VISUAL_SERVOING), state_.utime);
  EXPECT_FALSE(out.status.target_visible);
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(std::isfinite(out.arm.q_des[i]));
}

TEST_F(ArmControllerTest, StepDoesNotAllocate) {
  detections_t d = Detection(Vector3d(2.0, 0.5, 0.1));
  sag_command_t grasp = Command(Cmd::ARM_GRASP_POSE, Cmd::BASE_ADJUST_PITCH);
  grasp.has_grasp = true;
  grasp.grasp.p_W_tcp[0] = 1.2;
  grasp.grasp.p_W_pregrasp[0] = 1.1;
  grasp.grasp.quat_WG[0] = 1;
  const sag_command_t commands[] = {
      Command(Cmd::ARM_HOME_POSTURE, Cmd::BASE_ROTATE_YAW_PI),
      Command(Cmd::ARM_WRIST_CIRCLE),
      Command(Cmd::ARM_EE_LOOK_BACK),
      Command(int32_t{Cmd::ARM_WRIST_POSITION} | Cmd::ARM_VISUAL_SERVOING,
              int32_t{Cmd::BASE_ROTATE_YAW_AS_EE} | Cmd::BASE_MOVE_FORWARD_DISTANCE),
      Command(Cmd::ARM_EE_HEIGHT_ROLL, Cmd::BASE_MAINTAIN_POSE),
      grasp,
      Command(Cmd::ARM_LOOK_NEAR),
  };
  controller_->Step(state_, &d, commands[0], state_.utime);  // warm-up
  const long before = quadsag::testing::AllocationCount();
  for (int k = 0; k < 700; ++k) {
    state_.utime += 1000;
    d.utime = state_.utime;
    sag_command_t c = commands[(k / 100) % 7];
    c.utime = state_.utime;
    controller_->Step(state_, &d, c, state_.utime);
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
}

}  // namespace
}  // namespace quadsag::arm_control
