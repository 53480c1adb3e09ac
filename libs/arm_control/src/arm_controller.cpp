#include "quadsag/arm_control/arm_controller.hpp"

#include <algorithm>
#include <cmath>

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using model::ArmFrame;
constexpr int kBaseShift = 16;  // ARM_STATUS.reached carries the base bits shifted by 16

bool Has(int32_t units, int32_t bit) {
  return (units & bit) != 0;
}

template <int N>
bool Finite(const double (&a)[N]) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

bool StateFinite(const robot_state_t& s) {
  return Finite(s.arm_q) && Finite(s.arm_qd) && Finite(s.p_WB) && Finite(s.quat_WB) &&
         Finite(s.v_WB_W) && Finite(s.w_WB_B) && std::isfinite(s.gripper_opening) &&
         std::abs(Eigen::Vector4d(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]).norm() -
                  1.0) < 1e-3;
}

}  // namespace

servoing::IbvsOptions ServoConfig::Options() const {
  servoing::IbvsOptions o;
  o.gain = gain;
  o.pinv_damping = pinv_damping;
  o.max_joint_rate = max_joint_rate;
  o.max_target_lead = max_target_lead;
  o.default_depth = default_depth;
  o.mapping = feature_space_mapping ? servoing::JointMapping::kFeatureSpace
                                    : servoing::JointMapping::kTwistSpace;
  return o;
}

ArmController::ArmController(const model::ArmModel& arm, const ArmControlConfig& config)
    : arm_(arm), config_(config), servo_(config.servo.Options()) {
  arm_.ForwardKinematics(config_.home_q, &kin_);
  const Eigen::Vector3d p_wrist = kin_.pose(ArmFrame::kWrist).translation();
  circle_.radius = p_wrist.head<2>().norm();
  circle_.height = p_wrist.z();
  circle_.left_limit = config_.wrist_left_limit;
  circle_.right_limit = config_.wrist_right_limit;
  R_CEE_ = kin_.pose(ArmFrame::kCamera).linear().transpose() *
           kin_.pose(ArmFrame::kEndEffector).linear();
  q_hold_ = config_.home_q;
  q_last_good_ = config_.home_q;
  held_options_.min_opening = config_.object_min_opening;
  held_options_.settle_time = config_.grip_settle_time;
  held_options_.settle_speed = config_.grip_settle_speed;
}

bool ArmController::ReadState(const robot_state_t& s) {
  if (!StateFinite(s)) return false;
  for (int i = 0; i < 7; ++i) {
    q_[i] = s.arm_q[i];
    qd_[i] = s.arm_qd[i];
  }
  const Eigen::Quaterniond quat_WB(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
  X_WB_ = Eigen::Isometry3d::Identity();
  X_WB_.linear() = quat_WB.normalized().toRotationMatrix();
  X_WB_.translation() = Eigen::Vector3d(s.p_WB[0], s.p_WB[1], s.p_WB[2]);
  v_WB_W_ = Eigen::Vector3d(s.v_WB_W[0], s.v_WB_W[1], s.v_WB_W[2]);
  w_WB_B_ = Eigen::Vector3d(s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]);
  // Gravity in A through the trunk's attitude: a pitched base is compensated correctly.
  const Eigen::Matrix3d R_WA = X_WB_.linear() * arm_.X_BA().linear();
  arm_.set_gravity_A(R_WA.transpose() * Eigen::Vector3d(0, 0, -9.81));
  arm_.ForwardKinematics(q_, &kin_);
  arm_.Jacobian(kin_, ArmFrame::kEndEffector, &J_ee_);
  arm_.Jacobian(kin_, ArmFrame::kCamera, &J_cam_);
  arm_.Jacobian(kin_, ArmFrame::kToolCentre, &J_tool_);
  p_A_wrist_ = kin_.pose(ArmFrame::kWrist).translation();
  return true;
}

void ArmController::ReadDetection(const detections_t* d, int64_t utime) {
  target_visible_ = false;
  p_W_object_.reset();
  if (d == nullptr || !d->has_target || d->frames_since_seen != 0) return;
  const int64_t age_us = utime - d->utime;
  // A detection from the future (a reset clock) is as unusable as an old one.
  if (age_us < -1000 || age_us > static_cast<int64_t>(config_.detection_timeout * 1e6)) return;
  if (!std::isfinite(d->target_center_norm[0]) || !std::isfinite(d->target_center_norm[1])) return;
  target_visible_ = true;
  feature_x_ = d->target_center_norm[0];
  feature_y_ = d->target_center_norm[1];
  feature_depth_ = d->target_3d_valid ? d->target_depth : 0.0;
  if (d->target_index >= 0 && d->target_index < static_cast<int>(d->detections.size())) {
    const detection_t& det = d->detections[static_cast<std::size_t>(d->target_index)];
    image_error_px_ = Eigen::Vector2d(det.center_px[0] - 0.5 * d->image_width,
                                      det.center_px[1] - 0.5 * d->image_height);
  }
  if (d->target_3d_valid) {
    const Eigen::Vector3d p(d->p_W_target[0], d->p_W_target[1], d->p_W_target[2]);
    if (p.allFinite()) p_W_object_ = p;
  }
}

void ArmController::StartUnits(const sag_command_t& sag, int32_t arm_units, int32_t base_units) {
  const int32_t prev_arm = prev_arm_units_ < 0 ? 0 : prev_arm_units_;
  const int32_t prev_base = prev_base_units_ < 0 ? 0 : prev_base_units_;
  const int32_t new_arm = arm_units & ~prev_arm;
  const int32_t new_base = base_units & ~prev_base;
  const bool side_changed = sag.side != prev_side_;
  if (Has(new_arm, Cmd::ARM_WRIST_CIRCLE)) wrist_circle_.Start(circle_, p_A_wrist_);
  if (Has(new_arm, Cmd::ARM_WRIST_POSITION)) wrist_position_.Start(circle_, p_A_wrist_);
  if (Has(new_arm, Cmd::ARM_WRIST_ADJUST_HEIGHT)) wrist_height_.Start(p_A_wrist_);
  if (Has(new_arm, Cmd::ARM_EE_LOOK_BACK) ||
      (Has(arm_units, Cmd::ARM_EE_LOOK_BACK) && side_changed))
    ee_look_back_.Start(p_A_wrist_, sag.side, config_.look_back_angle);
  if (Has(new_arm, Cmd::ARM_GRASP_POSE)) grasp_started_for_.setConstant(1e9);  // restart
  if (Has(new_base, Cmd::BASE_MAINTAIN_POSE)) maintain_pose_.Start(X_WB_);
  if (Has(new_base, Cmd::BASE_ROTATE_YAW_PI)) rotate_pi_.Start(X_WB_);
  prev_arm_units_ = arm_units;
  prev_base_units_ = base_units;
  prev_side_ = sag.side;
}

void ArmController::SetJointPd(int i, double q_des, double qd_des, double kp, double kd) {
  arm_command_t& c = out_.arm;
  if (config_.joint_pd_in_driver) {
    c.q_des[i] = q_des;
    c.qd_des[i] = qd_des;
    c.kp[i] = kp;
    c.kd[i] = kd;
  } else {
    tau_[i] += kp * (q_des - q_[i]) + kd * (qd_des - qd_[i]);
  }
}

void ArmController::RunArm(const sag_command_t& sag, int32_t arm_units) {
  const ArmControlConfig& k = config_;
  const double dt = k.dt;
  // ---- who owns which joints this tick
  const bool pose = Has(arm_units, Cmd::ARM_GRASP_POSE) && sag.has_grasp;
  const bool wrist_unit = Has(arm_units, Cmd::ARM_WRIST_ADJUST_HEIGHT) ||
                          Has(arm_units, Cmd::ARM_WRIST_POSITION) ||
                          Has(arm_units, Cmd::ARM_WRIST_CIRCLE);
  const bool ee_unit = Has(arm_units, Cmd::ARM_VISUAL_SERVOING) ||
                       Has(arm_units, Cmd::ARM_EE_LOOK_BACK) ||
                       Has(arm_units, Cmd::ARM_EE_HEIGHT_ROLL);
  // The near search posture is a joint posture like home, with its own joint targets.
  const bool near = Has(arm_units, Cmd::ARM_LOOK_NEAR);
  const bool home = Has(arm_units, Cmd::ARM_HOME_POSTURE) || near;
  const ArmVector& posture = near ? k.near_q : k.home_q;
  const UpperMode upper = pose         ? UpperMode::kPose
                          : wrist_unit ? UpperMode::kWristImpedance
                          : home       ? UpperMode::kHome
                          : ee_unit    ? UpperMode::kWristHold
                                       : UpperMode::kJointHold;
  const LowerMode lower = pose                                       ? LowerMode::kPose
                          : Has(arm_units, Cmd::ARM_VISUAL_SERVOING) ? LowerMode::kServo
                          : ee_unit                                  ? LowerMode::kEeImpedance
                          : home                                     ? LowerMode::kHome
                                                                     : LowerMode::kJointHold;
  // Holds and the servo start from where the arm is when ownership changes.
  if (!has_mode_ || upper != upper_mode_) {
    q_hold_.head<4>() = q_.head<4>();
    wrist_hold_A_ = p_A_wrist_;
  }
  if (!has_mode_ || lower != lower_mode_) {
    q_hold_.tail<3>() = q_.tail<3>();
    servo_.Reset(q_.tail<3>());
  }
  upper_mode_ = upper;
  lower_mode_ = lower;
  has_mode_ = true;

  arm_command_t& c = out_.arm;
  for (int i = 0; i < 7; ++i) {
    c.q_des[i] = q_[i];
    c.qd_des[i] = 0;
    c.kp[i] = 0;
    c.kd[i] = k.driver_damping[i];
  }

  // ---- joints 1-4
  const Eigen::Vector3d qd_124(qd_[0], qd_[1], qd_[3]);
  if (upper == UpperMode::kWristImpedance || upper == UpperMode::kWristHold) {
    Eigen::Vector3d target = wrist_hold_A_;
    if (Has(arm_units, Cmd::ARM_WRIST_ADJUST_HEIGHT)) {
      std::optional<Eigen::Vector3d> p_A_grasp;
      if (sag.has_grasp) {
        const Eigen::Isometry3d X_AW = (X_WB_ * arm_.X_BA()).inverse();
        p_A_grasp = X_AW * Eigen::Vector3d(sag.grasp.p_W_tcp[0], sag.grasp.p_W_tcp[1],
                                           sag.grasp.p_W_tcp[2]);
      }
      target = wrist_height_.Step(p_A_wrist_, p_A_grasp, k.wrist_above_grasp, k.min_wrist_radius,
                                  k.min_wrist_height, k.wrist_speed, dt, k.wrist_tolerance);
    } else if (Has(arm_units, Cmd::ARM_WRIST_POSITION)) {
      std::optional<Eigen::Vector3d> p_A_object;
      if (p_W_object_) p_A_object = (X_WB_ * arm_.X_BA()).inverse() * *p_W_object_;
      target = wrist_position_.Step(p_A_wrist_, p_A_object, k.wrist_circle_rate, dt,
                                    k.azimuth_tolerance, k.wrist_tolerance);
    } else if (Has(arm_units, Cmd::ARM_WRIST_CIRCLE)) {
      target =
          wrist_circle_.Step(p_A_wrist_, sag.side, k.wrist_circle_rate, dt, k.azimuth_tolerance);
    }
    wrist_target_A_ = target;
    const Eigen::Matrix3d J_w = arm_.WristPositionJacobian(kin_);
    const Eigen::Vector3d t = WristImpedanceTorque(J_w, target, p_A_wrist_, Eigen::Vector3d::Zero(),
                                                   J_w * qd_124, k.wrist_kp, k.wrist_kd);
    tau_[0] += t[0];
    tau_[1] += t[1];
    tau_[3] += t[2];
    // Joint 3 is held: at the search posture's value while a wrist unit runs, else where it was.
    const double q3 = upper == UpperMode::kWristImpedance ? k.home_q[2] : q_hold_[2];
    SetJointPd(2, q3, 0, k.joint_kp[2], k.joint_kd[2]);
  } else if (upper == UpperMode::kHome || upper == UpperMode::kJointHold) {
    const ArmVector& target = upper == UpperMode::kHome ? posture : q_hold_;
    for (int i = 0; i < 4; ++i) SetJointPd(i, target[i], 0, k.joint_kp[i], k.joint_kd[i]);
    wrist_target_A_ = p_A_wrist_;
  }

  // ---- joints 5-7
  if (lower == LowerMode::kServo) {
    if (target_visible_) {
      servoing::IbvsInput in;
      in.x = feature_x_;
      in.y = feature_y_;
      in.depth = feature_depth_;
      const Eigen::Isometry3d& X_AC = kin_.pose(ArmFrame::kCamera);
      in.R_BC = arm_.X_BA().linear() * X_AC.linear();
      in.J_C = servoing::CameraWristJacobian(arm_, kin_);
      ArmVector qd_other = qd_;
      qd_other.tail<3>().setZero();
      in.v_arm_other_C = servoing::RotateTwist(X_AC.linear().transpose(), J_cam_ * qd_other);
      in.v_base_C = servoing::CameraTwistFromBase(X_WB_, v_WB_W_, w_WB_B_, arm_.X_BA() * X_AC);
      const Eigen::Vector3d lower_lim = arm_.lower_limits().tail<3>();
      const Eigen::Vector3d upper_lim = arm_.upper_limits().tail<3>();
      const servoing::IbvsOutput& o = servo_.Step(in, q_.tail<3>(), lower_lim, upper_lim, dt);
      image_error_norm_ = o.error.norm();
      if (o.ok && o.error.norm() <= k.servo.reached_error) reached_ |= Cmd::ARM_VISUAL_SERVOING;
    } else {
      servo_.Hold();  // stale detection: no servoing term, hold the pose
    }
    for (int j = 0; j < 3; ++j)
      SetJointPd(4 + j, servo_.q_target()[j], servo_.qd_target()[j], k.servo.kp[j], k.servo.kd[j]);
  } else if (lower == LowerMode::kEeImpedance) {
    const Eigen::Matrix3d& R_AC = kin_.pose(ArmFrame::kCamera).linear();
    Eigen::Matrix3d R_AC_des;
    int32_t bit;
    if (Has(arm_units, Cmd::ARM_EE_LOOK_BACK)) {
      R_AC_des = ee_look_back_.Step(k.look_down_angle, k.look_back_rate, dt, R_AC, k.ee_tolerance);
      bit = ee_look_back_.reached() ? int32_t{Cmd::ARM_EE_LOOK_BACK} : 0;
    } else {
      R_AC_des = ee_height_roll_.Step(p_A_wrist_, k.look_down_angle, R_AC, k.ee_tolerance);
      bit = ee_height_roll_.reached() ? int32_t{Cmd::ARM_EE_HEIGHT_ROLL} : 0;
    }
    reached_ |= bit;
    const Eigen::Matrix3d J_rot = J_ee_.block<3, 3>(3, 4);
    const Eigen::Vector3d w = J_ee_.bottomRows<3>() * qd_;
    const Eigen::Vector3d t = EeOrientationTorque(
        J_rot, R_AC_des * R_CEE_, kin_.pose(ArmFrame::kEndEffector).linear(), w, k.ee_kp, k.ee_kd);
    tau_.tail<3>() += t;
  } else if (lower == LowerMode::kHome || lower == LowerMode::kJointHold) {
    const ArmVector& target = lower == LowerMode::kHome ? posture : q_hold_;
    for (int i = 4; i < 7; ++i) SetJointPd(i, target[i], 0, k.joint_kp[i], k.joint_kd[i]);
  }

  // ---- all joints: grasp pose impedance on the tool centre
  if (pose) {
    const Eigen::Isometry3d X_WA = X_WB_ * arm_.X_BA();
    const Eigen::Isometry3d X_W_tool = X_WA * kin_.pose(ArmFrame::kToolCentre);
    const Eigen::Vector3d p_W_grasp(sag.grasp.p_W_tcp[0], sag.grasp.p_W_tcp[1],
                                    sag.grasp.p_W_tcp[2]);
    if ((p_W_grasp - grasp_started_for_).norm() > 1e-6) {
      Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
      X_WG.translation() = p_W_grasp;
      X_WG.linear() =
          ToolRotationFromGrasp(Eigen::Quaterniond(sag.grasp.quat_WG[0], sag.grasp.quat_WG[1],
                                                   sag.grasp.quat_WG[2], sag.grasp.quat_WG[3])
                                    .normalized()
                                    .toRotationMatrix());
      grasp_pose_.Start(X_W_tool,
                        Eigen::Vector3d(sag.grasp.p_W_pregrasp[0], sag.grasp.p_W_pregrasp[1],
                                        sag.grasp.p_W_pregrasp[2]),
                        X_WG, /*settle_at_pregrasp=*/true);
      grasp_started_for_ = p_W_grasp;
    }
    grasp_pose_.Settle(X_W_tool, k.pregrasp_position_tolerance, k.pregrasp_orientation_tolerance,
                       k.pregrasp_max_wait, dt);
    Eigen::Vector3d v_W_des;
    const Eigen::Isometry3d X_W_des = grasp_pose_.Step(k.grasp_speed, dt, &v_W_des);
    grasp_pose_.UpdateReached(X_W_tool, k.grasp_position_tolerance, k.grasp_orientation_tolerance);
    if (grasp_pose_.reached()) reached_ |= Cmd::ARM_GRASP_POSE;
    // The target is fixed in W; the arm sees it in A through the current base pose.
    const Eigen::Isometry3d X_AW = X_WA.inverse();
    Vector6d V_des = Vector6d::Zero();
    V_des.head<3>() = X_AW.linear() * v_W_des;
    PoseImpedanceGains g;
    g.kp_position = k.pose_kp_position;
    g.kd_position = k.pose_kd_position;
    g.kp_rotation = k.pose_kp_rotation;
    g.kd_rotation = k.pose_kd_rotation;
    g.null_kp = k.null_kp;
    g.null_kd = k.null_kd;
    tau_ += PoseImpedanceTorque(J_tool_, X_AW * X_W_des, kin_.pose(ArmFrame::kToolCentre), V_des,
                                q_, qd_, k.home_q, g);
    wrist_target_A_ = p_A_wrist_;
  }

  // ---- reached bits of the arm units that have their own completion
  if (home) {
    const unsigned mask = lower == LowerMode::kHome ? model::kAllJoints : 0b0001111u;
    if (PostureReached(q_, qd_, posture, mask, k.joint_tolerance, k.joint_speed_tolerance))
      reached_ |= near ? int32_t{Cmd::ARM_LOOK_NEAR} : int32_t{Cmd::ARM_HOME_POSTURE};
  }
  if (upper == UpperMode::kWristImpedance) {
    if (Has(arm_units, Cmd::ARM_WRIST_ADJUST_HEIGHT)) {
      if (wrist_height_.reached()) reached_ |= Cmd::ARM_WRIST_ADJUST_HEIGHT;
    } else if (Has(arm_units, Cmd::ARM_WRIST_POSITION)) {
      if (wrist_position_.reached()) reached_ |= Cmd::ARM_WRIST_POSITION;
    } else if (wrist_circle_.reached()) {
      reached_ |= Cmd::ARM_WRIST_CIRCLE;
    }
  }
}

void ArmController::RunBase(const sag_command_t& sag, int32_t base_units) {
  const ArmControlConfig& k = config_;
  base_command_t& b = out_.base;
  BaseTwist sum;
  auto add = [&sum](const BaseTwist& t) {
    sum.v_B += t.v_B;
    sum.w_B += t.w_B;
  };
  auto mark = [this](bool reached, int32_t bit) {
    if (reached) reached_ |= bit << kBaseShift;
  };
  if (Has(base_units, Cmd::BASE_MAINTAIN_POSE)) {
    add(maintain_pose_.Step(X_WB_, k.maintain_kp, k.max_forward_speed, k.max_yaw_rate,
                            k.distance_tolerance, k.yaw_tolerance));
    mark(maintain_pose_.reached(), Cmd::BASE_MAINTAIN_POSE);
  }
  if (Has(base_units, Cmd::BASE_ROTATE_YAW_PI)) {
    add(rotate_pi_.Step(X_WB_, k.yaw_kp, k.max_yaw_rate, k.yaw_tolerance));
    mark(rotate_pi_.reached(), Cmd::BASE_ROTATE_YAW_PI);
  }
  const bool needs_object = Has(base_units, Cmd::BASE_MOVE_FORWARD_DISTANCE) ||
                            Has(base_units, Cmd::BASE_ROTATE_YAW_AS_EE);
  if (needs_object && !p_W_object_) ++counters_.stale_detections;
  if (p_W_object_) {
    bool reached = false;
    if (Has(base_units, Cmd::BASE_MOVE_FORWARD_DISTANCE)) {
      const double set = sag.ee_object_distance > 0 ? sag.ee_object_distance : 0.60;
      add(MoveForwardDistance(ee_object_.distance, set, k.forward_kp, k.max_forward_speed,
                              k.max_backward_speed, k.distance_tolerance, &reached));
      mark(reached, Cmd::BASE_MOVE_FORWARD_DISTANCE);
    }
    if (Has(base_units, Cmd::BASE_ROTATE_YAW_AS_EE)) {
      add(RotateYawAsEe(ee_object_.yaw_error, k.yaw_kp, k.max_yaw_rate, k.yaw_tolerance, &reached));
      mark(reached, Cmd::BASE_ROTATE_YAW_AS_EE);
    }
  }
  GraspStance stance;  // nominal unless BASE_ADJUST_PITCH runs
  if (sag.has_grasp) {
    const Eigen::Isometry3d X_AW = (X_WB_ * arm_.X_BA()).inverse();
    const Eigen::Vector3d p_A_pre =
        X_AW * Eigen::Vector3d(sag.grasp.p_W_pregrasp[0], sag.grasp.p_W_pregrasp[1],
                               sag.grasp.p_W_pregrasp[2]);
    if (Has(base_units, Cmd::BASE_MOVE_FORWARD_GRASP)) {
      bool reached = false;
      add(MoveForwardGrasp(p_A_pre, k.min_reach, k.workspace_reach, k.forward_kp,
                           k.max_forward_speed, k.max_backward_speed, k.distance_tolerance,
                           k.yaw_kp, k.max_yaw_rate, k.max_grasp_bearing, &reached));
      mark(reached, Cmd::BASE_MOVE_FORWARD_GRASP);
    }
    if (Has(base_units, Cmd::BASE_ADJUST_PITCH)) {
      // Heights are world z: the driver's world frame has the ground under the robot at z = 0
      // (DRIVER_CONTRACT.md), so the stance does not depend on the stance it commands.
      stance = AdjustPitch(sag.grasp.p_W_tcp[2], k.crouch_below, k.crouch_height, k.pitch_per_metre,
                           k.max_pitch);
      const bool height_ok =
          stance.body_height <= 0 ||
          std::abs(X_WB_.translation().z() - stance.body_height) <= k.height_tolerance;
      mark(height_ok && std::abs(PitchOf(X_WB_.linear()) - stance.pitch) <= k.pitch_tolerance,
           Cmd::BASE_ADJUST_PITCH);
    }
  }
  const double v_max = std::max(k.max_forward_speed, k.max_backward_speed);
  for (int i = 0; i < 3; ++i) {
    b.v_B[i] = std::clamp(sum.v_B[i], -v_max, v_max);
    b.w_B[i] = std::clamp(sum.w_B[i], -k.max_yaw_rate, k.max_yaw_rate);
  }
  b.v_B[2] = 0;
  b.w_B[0] = b.w_B[1] = 0;
  b.gait = sag.gait;
  b.body_height = stance.body_height;
  b.roll = 0;
  b.pitch = stance.pitch;
}

void ArmController::FillGripper(const robot_state_t& state, const sag_command_t& sag) {
  const ArmControlConfig& k = config_;
  arm_command_t& c = out_.arm;
  c.gripper_mode = arm_command_t::GRIPPER_HOLD;
  c.gripper_opening = std::clamp(state.gripper_opening, 0.0, k.gripper_open_opening);
  c.gripper_force = 0;
  switch (sag.gripper_mode) {
    case arm_command_t::GRIPPER_OPEN:
      c.gripper_mode = arm_command_t::GRIPPER_OPEN;
      c.gripper_opening = k.gripper_open_opening;
      break;
    case arm_command_t::GRIPPER_CLOSE:
      c.gripper_mode = arm_command_t::GRIPPER_CLOSE;
      c.gripper_opening = 0;
      c.gripper_force = std::clamp(sag.gripper_force > 0 ? sag.gripper_force : k.default_grip_force,
                                   k.min_grip_force, k.max_grip_force);
      break;
    case arm_command_t::GRIPPER_POSITION:
      // SAG_COMMAND carries no opening: open to the grasp's width plus a margin.
      c.gripper_mode = arm_command_t::GRIPPER_POSITION;
      c.gripper_opening = sag.has_grasp
                              ? std::clamp(sag.grasp.width + 0.02, 0.0, k.gripper_open_opening)
                              : k.gripper_open_opening;
      break;
    default:
      break;
  }
}

void ArmController::FillStatus(const robot_state_t& state, const sag_command_t& sag,
                               int32_t arm_units, int32_t base_units) {
  arm_status_t& s = out_.status;
  s.utime = state.utime;
  s.sag_sequence = sag.sequence;
  const Eigen::Isometry3d X_BEE = arm_.X_BF(kin_, ArmFrame::kEndEffector);
  const Eigen::Vector3d p_B_wrist = arm_.X_BF(kin_, ArmFrame::kWrist).translation();
  const Eigen::Quaterniond quat_BEE(X_BEE.linear());
  const Eigen::Vector3d p_W_ee = X_WB_ * X_BEE.translation();
  for (int i = 0; i < 3; ++i) {
    s.p_B_wrist[i] = p_B_wrist[i];
    s.p_B_ee[i] = X_BEE.translation()[i];
    s.p_W_ee[i] = p_W_ee[i];
  }
  s.quat_B_ee[0] = quat_BEE.w();
  s.quat_B_ee[1] = quat_BEE.x();
  s.quat_B_ee[2] = quat_BEE.y();
  s.quat_B_ee[3] = quat_BEE.z();
  s.target_visible = target_visible_;
  s.image_error_px[0] = image_error_px_[0];
  s.image_error_px[1] = image_error_px_[1];
  s.image_error_norm = image_error_norm_;
  s.ee_object_distance = ee_object_.distance;
  s.yaw_error = ee_object_.yaw_error;
  s.active_arm_units = arm_units;
  s.active_base_units = base_units;
  s.reached = reached_;
  const double azimuth = WristCircle::Azimuth(p_A_wrist_);
  s.at_left_limit = azimuth >= circle_.left_limit - config_.azimuth_tolerance;
  s.at_right_limit = azimuth <= circle_.right_limit + config_.azimuth_tolerance;
  s.gripper_opening = state.gripper_opening;
  s.object_in_gripper =
      held_object_.Update(out_.arm.gripper_mode == arm_command_t::GRIPPER_CLOSE,
                          state.gripper_opening, state.gripper_force, config_.dt, held_options_);
}

void ArmController::MakeHoldCommand(int64_t stamp) {
  arm_command_t& c = out_.arm;
  c.utime = stamp;
  for (int i = 0; i < 7; ++i) {
    c.tau_ff[i] = gravity_last_good_[i];
    c.q_des[i] = q_last_good_[i];
    c.qd_des[i] = 0;
    c.kp[i] = config_.hold_kp;
    c.kd[i] = config_.hold_kd;
  }
  c.gripper_mode = arm_command_t::GRIPPER_HOLD;
  c.gripper_opening = 0;
  c.gripper_force = 0;
  base_command_t& b = out_.base;
  b.utime = stamp;
  b.gait = base_command_t::GAIT_STAND;
  for (int i = 0; i < 3; ++i) b.v_B[i] = b.w_B[i] = 0;
  b.body_height = b.roll = b.pitch = 0;
  out_.status.utime = stamp;
  out_.status.mode = arm_status_t::MODE_HOLD_STALE_STATE;
  out_.status.target_visible = false;
}

const ArmControllerOutput& ArmController::HoldStale() {
  ++counters_.stale_state_holds;
  MakeHoldCommand(last_state_utime_);
  return out_;
}

bool ArmController::OutputFinite() const {
  const arm_command_t& c = out_.arm;
  const base_command_t& b = out_.base;
  const arm_status_t& s = out_.status;
  return Finite(c.tau_ff) && Finite(c.q_des) && Finite(c.qd_des) && Finite(c.kp) && Finite(c.kd) &&
         std::isfinite(c.gripper_opening) && std::isfinite(c.gripper_force) && Finite(b.v_B) &&
         Finite(b.w_B) && std::isfinite(b.pitch) && Finite(s.p_B_wrist) && Finite(s.p_B_ee) &&
         Finite(s.quat_B_ee) && Finite(s.p_W_ee) && Finite(s.image_error_px) &&
         std::isfinite(s.image_error_norm) && std::isfinite(s.ee_object_distance) &&
         std::isfinite(s.yaw_error);
}

const ArmControllerOutput& ArmController::Step(const robot_state_t& state,
                                               const detections_t* latest, const sag_command_t& sag,
                                               int64_t utime) {
  ++counters_.ticks;
  if (!ReadState(state)) {
    ++counters_.bad_states;
    MakeHoldCommand(state.utime);
    return out_;
  }
  last_state_utime_ = state.utime;
  ReadDetection(latest, utime);
  if (p_W_object_) {
    const Eigen::Vector3d p_B_object = X_WB_.inverse() * *p_W_object_;
    ee_object_ = ComputeEeObject(arm_.X_BF(kin_, ArmFrame::kEndEffector).translation(), p_B_object);
  }

  const bool has_command =
      !(sag.utime == 0 && sag.sequence == 0) &&
      utime - sag.utime <= static_cast<int64_t>(config_.sag_command_timeout * 1e6);
  const int32_t arm_units = has_command ? sag.arm_units : 0;
  const int32_t base_units = has_command ? sag.base_units : 0;
  if (!has_command) ++counters_.no_command_ticks;
  if (Has(arm_units, Cmd::ARM_VISUAL_SERVOING) && !target_visible_) ++counters_.stale_detections;

  StartUnits(sag, arm_units, base_units);
  reached_ = 0;
  tau_ = arm_.BiasTorque(q_, qd_);  // h(q, qd): every sub-chain's share, summed
  out_.arm.utime = state.utime;
  out_.base.utime = state.utime;
  RunArm(sag, arm_units);
  if (has_command) {
    RunBase(sag, base_units);
  } else {
    base_command_t& b = out_.base;
    b.gait = base_command_t::GAIT_STAND;
    for (int i = 0; i < 3; ++i) b.v_B[i] = b.w_B[i] = 0;
    b.body_height = b.roll = b.pitch = 0;
  }
  if (ClampTorque(arm_.effort_limits(), config_.torque_margin, &tau_)) ++counters_.torque_clamps;
  for (int i = 0; i < 7; ++i) out_.arm.tau_ff[i] = tau_[i];
  if (has_command) {
    FillGripper(state, sag);
  } else {
    sag_command_t none{};
    FillGripper(state, none);
  }
  FillStatus(state, sag, arm_units, base_units);
  out_.status.mode = has_command ? arm_status_t::MODE_OK : arm_status_t::MODE_NO_COMMAND;

  q_last_good_ = q_;
  gravity_last_good_ = arm_.GravityTorque(q_);
  has_good_state_ = true;
  if (!OutputFinite()) {
    ++counters_.non_finite_outputs;
    MakeHoldCommand(state.utime);
  }
  return out_;
}

}  // namespace quadsag::arm_control
