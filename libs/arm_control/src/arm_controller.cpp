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

}  // namespace

ArmController::ArmController(const model::ArmModel& arm, const ArmControlConfig& config)
    : arm_(arm),
      config_(config),
      grasp_pose_(config),
      look_near_(Cmd::ARM_LOOK_NEAR, config.near_q),
      home_posture_(Cmd::ARM_HOME_POSTURE, config.home_q),
      visual_servoing_(config.servo),
      gripper_(config) {
  model::ArmKinematics& kin = tick_.kin;
  arm_.ForwardKinematics(config_.home_q, &kin);
  const Eigen::Vector3d p_wrist = kin.pose(ArmFrame::kWrist).translation();
  circle_.radius = p_wrist.head<2>().norm();
  circle_.height = p_wrist.z();
  circle_.left_limit = config_.wrist_left_limit;
  circle_.right_limit = config_.wrist_right_limit;
  R_CEE_ =
      kin.pose(ArmFrame::kCamera).linear().transpose() * kin.pose(ArmFrame::kEndEffector).linear();
  q_last_good_ = config_.home_q;
}

ArmContext ArmController::Context(const sag_command_t& sag, int32_t arm_units) const {
  return ArmContext{config_, arm_, tick_, sag, arm_units, circle_, R_CEE_};
}

ArmUnit& ArmController::Unit(ArmUnitId id) {
  switch (id) {
    case ArmUnitId::kGraspPose:
      return grasp_pose_;
    case ArmUnitId::kWristAdjustHeight:
      return wrist_adjust_height_;
    case ArmUnitId::kWristPosition:
      return wrist_position_;
    case ArmUnitId::kWristCircle:
      return wrist_circle_;
    case ArmUnitId::kLookNear:
      return look_near_;
    case ArmUnitId::kHomePosture:
      return home_posture_;
    case ArmUnitId::kWristHold:
      return wrist_hold_;
    case ArmUnitId::kVisualServoing:
      return visual_servoing_;
    case ArmUnitId::kEeLookBack:
      return ee_look_back_;
    case ArmUnitId::kEeHeightRoll:
      return ee_height_roll_;
    case ArmUnitId::kJointHold:
      break;
  }
  return joint_hold_;
}

void ArmController::StartUnits(const sag_command_t& sag, int32_t arm_units, int32_t base_units) {
  const int32_t prev_arm = prev_arm_units_ < 0 ? 0 : prev_arm_units_;
  const int32_t prev_base = prev_base_units_ < 0 ? 0 : prev_base_units_;
  const int32_t new_arm = arm_units & ~prev_arm;
  const int32_t new_base = base_units & ~prev_base;
  const bool side_changed = sag.side != prev_side_;
  // Every arm unit with a command bit starts on the bit's rising edge, owner or not.
  const ArmContext ctx = Context(sag, arm_units);
  for (const ArmUnitBit& u : kArmUnitBits) {
    if (Has(new_arm, u.bit))
      Unit(u.unit).Start(ctx);
    else if (Has(arm_units, u.bit) && side_changed)
      Unit(u.unit).SideChanged(ctx);
  }
  const BaseContext base_ctx{config_, arm_, tick_, sag, ee_object_};
  for (const BaseUnitBit& u : kBaseUnitBits)
    if (Has(new_base, u.bit)) Unit(u.unit).Start(base_ctx);
  prev_arm_units_ = arm_units;
  prev_base_units_ = base_units;
  prev_side_ = sag.side;
}

void ArmController::RunArm(const sag_command_t& sag, int32_t arm_units) {
  const ArmControlConfig& k = config_;
  const ArmContext ctx = Context(sag, arm_units);
  // ---- who owns which joints this tick
  const int32_t arbitrated = ArbitratedUnits(arm_units, sag.has_grasp);
  const ArmUnitId upper_owner = OwnerOf(JointGroup::kUpper, arbitrated);
  const ArmUnitId lower_owner = OwnerOf(JointGroup::kLower, arbitrated);
  const UpperMode upper = UpperModeOf(upper_owner);
  const LowerMode lower = LowerModeOf(lower_owner);
  // Holds and the servo start from where the arm is when a group's control law changes.
  if (!has_mode_ || upper != upper_mode_) Unit(upper_owner).Acquire(ctx, JointGroup::kUpper);
  if (!has_mode_ || lower != lower_mode_) Unit(lower_owner).Acquire(ctx, JointGroup::kLower);
  upper_mode_ = upper;
  lower_mode_ = lower;
  has_mode_ = true;

  arm_command_t& c = out_.arm;
  for (int i = 0; i < 7; ++i) {
    c.q_des[i] = tick_.q[i];
    c.qd_des[i] = 0;
    c.kp[i] = 0;
    c.kd[i] = k.driver_damping[i];
  }

  // ---- the owners: one Step per unit, for the groups it owns
  ArmUnitOutput uo{out_.arm, tau_, wrist_target_A_, image_error_norm_};
  ArmUnit& upper_unit = Unit(upper_owner);
  if (upper_owner == lower_owner) {
    upper_unit.Step(ctx, true, true, uo);
    reached_ |= upper_unit.Reached();
  } else {
    ArmUnit& lower_unit = Unit(lower_owner);
    upper_unit.Step(ctx, true, false, uo);
    lower_unit.Step(ctx, false, true, uo);
    reached_ |= upper_unit.Reached() | lower_unit.Reached();
  }

  // ---- a posture reports completion whenever its bit is on, owning or not
  const PostureUnit* posture = Has(arm_units, Cmd::ARM_LOOK_NEAR)      ? &look_near_
                               : Has(arm_units, Cmd::ARM_HOME_POSTURE) ? &home_posture_
                                                                       : nullptr;
  if (posture != nullptr) reached_ |= posture->CheckReached(ctx, lower == LowerMode::kHome);
}

BaseUnit& ArmController::Unit(BaseUnitId id) {
  switch (id) {
    case BaseUnitId::kMaintainPose:
      return maintain_pose_;
    case BaseUnitId::kRotateYawPi:
      return rotate_yaw_pi_;
    case BaseUnitId::kMoveForwardDistance:
      return move_forward_distance_;
    case BaseUnitId::kRotateYawAsEe:
      return rotate_yaw_as_ee_;
    case BaseUnitId::kMoveForwardGrasp:
      return move_forward_grasp_;
    case BaseUnitId::kAdjustPitch:
      break;
  }
  return adjust_pitch_;
}

void ArmController::RunBase(const sag_command_t& sag, int32_t base_units) {
  const ArmControlConfig& k = config_;
  const BaseContext ctx{config_, arm_, tick_, sag, ee_object_};
  const bool needs_object = Has(base_units, Cmd::BASE_MOVE_FORWARD_DISTANCE) ||
                            Has(base_units, Cmd::BASE_ROTATE_YAW_AS_EE);
  if (needs_object && !tick_.p_W_object) ++counters_.stale_detections;
  BaseTwist sum;
  GraspStance stance;  // nominal unless BASE_ADJUST_PITCH runs
  BaseUnitOutput bo{sum, stance};
  for (const BaseUnitBit& u : kBaseUnitBits) {
    if (!Has(base_units, u.bit)) continue;
    BaseUnit& unit = Unit(u.unit);
    if (unit.Ready(ctx) && unit.Step(ctx, bo)) reached_ |= u.bit << kBaseShift;
  }
  base_command_t& b = out_.base;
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

void ArmController::FillStatus(const robot_state_t& state, const sag_command_t& sag,
                               int32_t arm_units, int32_t base_units) {
  arm_status_t& s = out_.status;
  s.utime = state.utime;
  s.sag_sequence = sag.sequence;
  const Eigen::Isometry3d X_BEE = arm_.X_BF(tick_.kin, ArmFrame::kEndEffector);
  const Eigen::Vector3d p_B_wrist = arm_.X_BF(tick_.kin, ArmFrame::kWrist).translation();
  const Eigen::Quaterniond quat_BEE(X_BEE.linear());
  const Eigen::Vector3d p_W_ee = tick_.X_WB * X_BEE.translation();
  for (int i = 0; i < 3; ++i) {
    s.p_B_wrist[i] = p_B_wrist[i];
    s.p_B_ee[i] = X_BEE.translation()[i];
    s.p_W_ee[i] = p_W_ee[i];
  }
  s.quat_B_ee[0] = quat_BEE.w();
  s.quat_B_ee[1] = quat_BEE.x();
  s.quat_B_ee[2] = quat_BEE.y();
  s.quat_B_ee[3] = quat_BEE.z();
  s.target_visible = tick_.target_visible;
  s.image_error_px[0] = tick_.image_error_px[0];
  s.image_error_px[1] = tick_.image_error_px[1];
  s.image_error_norm = image_error_norm_;
  s.ee_object_distance = ee_object_.distance;
  s.yaw_error = ee_object_.yaw_error;
  s.active_arm_units = arm_units;
  s.active_base_units = base_units;
  s.reached = reached_;
  const double azimuth = WristCircle::Azimuth(tick_.p_A_wrist);
  s.at_left_limit = azimuth >= circle_.left_limit - config_.azimuth_tolerance;
  s.at_right_limit = azimuth <= circle_.right_limit + config_.azimuth_tolerance;
  s.gripper_opening = state.gripper_opening;
  s.object_in_gripper = gripper_.UpdateHeld(out_.arm.gripper_mode == arm_command_t::GRIPPER_CLOSE,
                                            state.gripper_opening, state.gripper_force);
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

const ArmControllerOutput& ArmController::Estop(const robot_state_t& state) {
  MakeHoldCommand(state.utime);
  // The status still says where the arm is (the supervisor and the logs read it), from the
  // first state on: a controller may start while the E-stop is engaged.
  if (ReadArmTick(state, &arm_, &tick_)) {
    last_state_utime_ = state.utime;
    static const sag_command_t kNoUnits{};
    FillStatus(state, kNoUnits, 0, 0);
  } else if (out_.status.quat_B_ee[0] == 0 && out_.status.quat_B_ee[1] == 0 &&
             out_.status.quat_B_ee[2] == 0 && out_.status.quat_B_ee[3] == 0) {
    out_.status.quat_B_ee[0] = 1;  // never a state seen: a valid, neutral status
  }
  arm_command_t& c = out_.arm;
  for (int i = 0; i < 7; ++i) {
    c.tau_ff[i] = 0;
    c.q_des[i] = std::isfinite(state.arm_q[i]) ? state.arm_q[i] : q_last_good_[i];
    c.kp[i] = 0;
  }
  out_.base.gait = base_command_t::GAIT_DAMP;
  out_.status.mode = arm_status_t::MODE_ESTOP;
  // After the release every commanded unit starts afresh and the holds take the arm where the
  // damping left it, as in a controller just started.
  prev_arm_units_ = prev_base_units_ = -1;
  has_mode_ = false;
  return out_;
}

bool ArmController::OutputFinite() const {
  const arm_command_t& c = out_.arm;
  const base_command_t& b = out_.base;
  const arm_status_t& s = out_.status;
  return AllFinite(c.tau_ff) && AllFinite(c.q_des) && AllFinite(c.qd_des) && AllFinite(c.kp) &&
         AllFinite(c.kd) && std::isfinite(c.gripper_opening) && std::isfinite(c.gripper_force) &&
         AllFinite(b.v_B) && AllFinite(b.w_B) && std::isfinite(b.pitch) && AllFinite(s.p_B_wrist) &&
         AllFinite(s.p_B_ee) && AllFinite(s.quat_B_ee) && AllFinite(s.p_W_ee) &&
         AllFinite(s.image_error_px) && std::isfinite(s.image_error_norm) &&
         std::isfinite(s.ee_object_distance) && std::isfinite(s.yaw_error);
}

const ArmControllerOutput& ArmController::Step(const robot_state_t& state,
                                               const detections_t* latest, const sag_command_t& sag,
                                               int64_t utime) {
  ++counters_.ticks;
  if (!ReadArmTick(state, &arm_, &tick_)) {
    ++counters_.bad_states;
    MakeHoldCommand(state.utime);
    return out_;
  }
  last_state_utime_ = state.utime;
  ReadDetection(latest, utime, config_, &tick_);
  if (tick_.p_W_object) {
    const Eigen::Vector3d p_B_object = tick_.X_WB.inverse() * *tick_.p_W_object;
    ee_object_ =
        ComputeEeObject(arm_.X_BF(tick_.kin, ArmFrame::kEndEffector).translation(), p_B_object);
  }

  const bool has_command =
      !(sag.utime == 0 && sag.sequence == 0) &&
      utime - sag.utime <= static_cast<int64_t>(config_.sag_command_timeout * 1e6);
  const int32_t arm_units = has_command ? sag.arm_units : 0;
  const int32_t base_units = has_command ? sag.base_units : 0;
  if (!has_command) ++counters_.no_command_ticks;
  if (Has(arm_units, Cmd::ARM_VISUAL_SERVOING) && !tick_.target_visible)
    ++counters_.stale_detections;

  StartUnits(sag, arm_units, base_units);
  reached_ = 0;
  tau_ = arm_.BiasTorque(tick_.q, tick_.qd);  // h(q, qd): every sub-chain's share, summed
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
    gripper_.Command(state.gripper_opening, sag, &out_.arm);
  } else {
    sag_command_t none{};
    gripper_.Command(state.gripper_opening, none, &out_.arm);
  }
  FillStatus(state, sag, arm_units, base_units);
  out_.status.mode = has_command ? arm_status_t::MODE_OK : arm_status_t::MODE_NO_COMMAND;

  q_last_good_ = tick_.q;
  gravity_last_good_ = arm_.GravityTorque(tick_.q);
  has_good_state_ = true;
  if (!OutputFinite()) {
    ++counters_.non_finite_outputs;
    MakeHoldCommand(state.utime);
  }
  return out_;
}

}  // namespace quadsag::arm_control
