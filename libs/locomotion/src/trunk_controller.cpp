#include "quadsag/locomotion/trunk_controller.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "quadsag/locomotion/swing.hpp"

namespace quadsag::locomotion {
namespace {

constexpr double kGravity = 9.81;
// m above fall_height a standing-up trunk must reach before a low trunk is a fall again.
constexpr double kRiseMargin = 0.02;
constexpr int kJoints = 3 * kLegs;

double WrapAngle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

double MoveTowards(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

Eigen::Matrix3d RotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

template <int N>
bool AllFinite(const double (&a)[N]) {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(a[i])) return false;
  }
  return true;
}

}  // namespace

const char* ControllerModeName(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kStand:
      return "stand";
    case ControllerMode::kTrot:
      return "trot";
    case ControllerMode::kStaleHold:
      return "stale-hold";
    case ControllerMode::kDampCommanded:
      return "damp-commanded";
    case ControllerMode::kFallen:
      return "fallen";
    case ControllerMode::kInvalidInput:
      return "invalid-input";
  }
  return "unknown";
}

TrunkController::TrunkController(const model::RobotDescription& robot,
                                 const TrunkControllerConfig& config)
    : config_(config),
      model_(robot),
      gait_(config.gait),
      qp_(config.qp),
      mass_(model_.total_mass()),
      foot_radius_(robot.legs.foot_radius),
      effort_limit_(robot.legs.effort_limit) {
  const model::FootPositions home = model_.FootPositionsInBase(model_.home_leg_q());
  for (int leg = 0; leg < kLegs; ++leg) nominal_BFoot_[leg] = home[leg];
  Reset();
}

void TrunkController::Reset() {
  gait_.Reset();
  clock_started_ = false;
  last_utime_ = 0;
  references_valid_ = false;
  holding_ = false;
  fallen_ = false;
  rising_ = false;
  prev_cmd_wz_ = 0;
  v_ref_W_.setZero();
  wz_ref_ = 0;
  was_stance_.fill(true);
  grf_ = GrfSolution{};
  wrench_W_.setZero();
}

bool TrunkController::ReadState(const robot_state_t& s) {
  if (!AllFinite(s.p_WB) || !AllFinite(s.quat_WB) || !AllFinite(s.v_WB_W) || !AllFinite(s.w_WB_B) ||
      !AllFinite(s.leg_q) || !AllFinite(s.leg_qd) || !AllFinite(s.arm_q)) {
    return false;
  }
  Eigen::Quaterniond quat(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
  if (quat.norm() < 0.5 || quat.norm() > 1.5) return false;
  quat.normalize();
  Kinematics& k = kin_;
  k.R_WB = quat.toRotationMatrix();
  k.p_WB = Eigen::Vector3d(s.p_WB[0], s.p_WB[1], s.p_WB[2]);
  k.v_WB_W = Eigen::Vector3d(s.v_WB_W[0], s.v_WB_W[1], s.v_WB_W[2]);
  k.w_WB_B = Eigen::Vector3d(s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]);
  for (int i = 0; i < kJoints; ++i) {
    k.q[i] = s.leg_q[i];
    k.qd[i] = s.leg_qd[i];
  }
  model::ArmVector q_arm;
  for (int i = 0; i < model::kArmDof; ++i) q_arm[i] = s.arm_q[i];
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto& lm = model_.leg(static_cast<model::LegId>(leg));
    const Eigen::Vector3d q = k.q.segment<3>(3 * leg);
    k.p_BFoot[leg] = lm.FootPosition(q);
    k.J_B[leg] = lm.FootJacobian(q);
    k.p_WFoot[leg] = k.p_WB + k.R_WB * k.p_BFoot[leg];
  }
  k.p_WCom = k.p_WB + k.R_WB * model_.CenterOfMass(k.q, q_arm);
  k.roll = std::atan2(k.R_WB(2, 1), k.R_WB(2, 2));
  k.pitch = -std::asin(std::clamp(k.R_WB(2, 0), -1.0, 1.0));
  k.yaw = std::atan2(k.R_WB(1, 0), k.R_WB(0, 0));
  return true;
}

TrunkController::Command TrunkController::EffectiveCommand(const base_command_t& c, bool stale) {
  const CommandLimitsConfig& lim = config_.limits;
  const double height_now = kin_.p_WB.z() - (ground_foot_z_ - foot_radius_);
  Command out;
  if (stale) {
    if (!holding_) {
      holding_ = true;
      hold_height_ = std::clamp(height_now, lim.min_height, lim.max_height);
    }
    out.gait = base_command_t::GAIT_STAND;
    out.height = hold_height_;
    return out;
  }
  holding_ = false;
  out.gait = c.gait;
  out.vx = std::clamp(c.v_B[0], -lim.max_vx, lim.max_vx);
  out.vy = std::clamp(c.v_B[1], -lim.max_vy, lim.max_vy);
  out.wz = std::clamp(c.w_B[2], -lim.max_yaw_rate, lim.max_yaw_rate);
  out.height = c.body_height <= 0 ? lim.nominal_height : c.body_height;
  out.height = std::clamp(out.height, lim.min_height, lim.max_height);
  out.roll = std::clamp(c.roll, -lim.max_roll, lim.max_roll);
  out.pitch = std::clamp(c.pitch, -lim.max_pitch, lim.max_pitch);
  return out;
}

void TrunkController::LatchReferences() {
  gait_.Reset();
  double z = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    anchor_W_[leg] = kin_.p_WFoot[leg];
    liftoff_W_[leg] = kin_.p_WFoot[leg];
    foot_target_W_[leg] = kin_.p_WFoot[leg];
    last_q_des_[leg] = kin_.q.segment<3>(3 * leg);
    z += kin_.p_WFoot[leg].z();
  }
  was_stance_.fill(true);
  ground_foot_z_ = z / kLegs;
  p_ref_W_ = kin_.p_WB;
  v_ref_W_.setZero();
  yaw_ref_ = kin_.yaw;
  wz_ref_ = 0;
  prev_cmd_wz_ = 0;
  height_ref_ = kin_.p_WB.z() - (ground_foot_z_ - foot_radius_);
  roll_ref_ = std::clamp(kin_.roll, -config_.limits.max_roll, config_.limits.max_roll);
  pitch_ref_ = std::clamp(kin_.pitch, -config_.limits.max_pitch, config_.limits.max_pitch);
  references_valid_ = true;
  // Upright but low (sagged in the driver's damping while no controller ran): stand up from
  // here (the height reference ramps up at height_rate) instead of calling it a fall.
  const SafetyConfig& safety = config_.safety;
  rising_ = !fallen_ && height_ref_ < safety.fall_height &&
            std::abs(kin_.roll) <= safety.fall_tilt && std::abs(kin_.pitch) <= safety.fall_tilt;
}

void TrunkController::UpdateReferences(const Command& cmd, double dt) {
  const CommandLimitsConfig& lim = config_.limits;
  // Yaw: integrate the ramped rate; a stop latches the yaw reached, so the base does not swing
  // back to a reference that ran ahead.
  const bool yaw_stop = std::abs(cmd.wz) < 1e-6 && std::abs(prev_cmd_wz_) >= 1e-6;
  prev_cmd_wz_ = cmd.wz;
  if (yaw_stop) {
    wz_ref_ = 0;
    yaw_ref_ = kin_.yaw;
  } else {
    wz_ref_ = MoveTowards(wz_ref_, cmd.wz, lim.yaw_accel * dt);
    yaw_ref_ = WrapAngle(yaw_ref_ + wz_ref_ * dt);
  }
  const double max_yaw_err = config_.base.max_yaw_error;
  yaw_ref_ =
      WrapAngle(kin_.yaw + std::clamp(WrapAngle(yaw_ref_ - kin_.yaw), -max_yaw_err, max_yaw_err));

  const Eigen::Vector3d v_target_W = RotZ(yaw_ref_) * Eigen::Vector3d(cmd.vx, cmd.vy, 0);
  const Eigen::Vector3d dv = v_target_W - v_ref_W_;
  const double dv_max = lim.accel * dt;
  v_ref_W_ += dv.norm() > dv_max ? Eigen::Vector3d(dv * (dv_max / dv.norm())) : dv;
  p_ref_W_ += v_ref_W_ * dt;
  // The reference may not run away from a robot that cannot follow.
  Eigen::Vector3d err = p_ref_W_ - kin_.p_WB;
  err.z() = 0;
  const double max_err = config_.base.max_position_error;
  if (err.norm() > max_err) err *= max_err / err.norm();
  p_ref_W_ = kin_.p_WB + err;

  height_ref_ = MoveTowards(height_ref_, cmd.height, lim.height_rate * dt);
  // Roll and pitch while standing only: a trot keeps the trunk level.
  const bool standing = !gait_.trotting();
  roll_ref_ = MoveTowards(roll_ref_, standing ? cmd.roll : 0.0, lim.attitude_rate * dt);
  pitch_ref_ = MoveTowards(pitch_ref_, standing ? cmd.pitch : 0.0, lim.attitude_rate * dt);
}

void TrunkController::ComputeWrench() {
  const BaseGainsConfig& g = config_.base;
  const Eigen::Matrix3d R_yaw = RotZ(kin_.yaw);
  Eigen::Vector3d e_p = p_ref_W_ - kin_.p_WB;
  e_p.z() = ground_foot_z_ - foot_radius_ + height_ref_ - kin_.p_WB.z();
  const Eigen::Vector3d e_v = v_ref_W_ - kin_.v_WB_W;
  const Eigen::Vector3d accel_Y = g.kp_position.cwiseProduct(R_yaw.transpose() * e_p) +
                                  g.kd_position.cwiseProduct(R_yaw.transpose() * e_v);
  const Eigen::Vector3d force_W = mass_ * (R_yaw * accel_Y + Eigen::Vector3d(0, 0, kGravity));

  const Eigen::Matrix3d R_des = (Eigen::AngleAxisd(yaw_ref_, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch_ref_, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll_ref_, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  const Eigen::AngleAxisd err_R(R_des * kin_.R_WB.transpose());
  const Eigen::Vector3d e_R_W = err_R.angle() * err_R.axis();
  const Eigen::Vector3d e_w_W = Eigen::Vector3d(0, 0, wz_ref_) - kin_.R_WB * kin_.w_WB_B;
  const Eigen::Vector3d torque_Y = g.kp_orientation.cwiseProduct(R_yaw.transpose() * e_R_W) +
                                   g.kd_orientation.cwiseProduct(R_yaw.transpose() * e_w_W);
  wrench_W_ << force_W, R_yaw * torque_Y;
}

Eigen::Vector3d TrunkController::LegGravityTorque(int leg) const {
  // tau = dV/dq with V = -g_B . (sum m_i p_BCom_i); the derivative by central differences of the
  // model's first mass moment (three cheap FK calls).
  const auto& lm = model_.leg(static_cast<model::LegId>(leg));
  const Eigen::Vector3d g_B = kin_.R_WB.transpose() * Eigen::Vector3d(0, 0, -kGravity);
  const Eigen::Vector3d q = kin_.q.segment<3>(3 * leg);
  constexpr double h = 1e-5;
  Eigen::Vector3d tau;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    tau[j] = -g_B.dot(lm.FirstMassMoment(qp) - lm.FirstMassMoment(qm)) / (2 * h);
  }
  return tau;
}

Eigen::Vector3d TrunkController::JointRates(int leg, const Eigen::Vector3d& v_BFoot_rel) const {
  const Eigen::Matrix3d& J = kin_.J_B[leg];
  const Eigen::Matrix3d JtJ = J.transpose() * J + 1e-4 * Eigen::Matrix3d::Identity();
  return JtJ.ldlt().solve(J.transpose() * v_BFoot_rel);
}

void TrunkController::FillLeg(int leg, const Eigen::Vector3d& q_des, const Eigen::Vector3d& qd_des,
                              const Eigen::Vector3d& tau_ff, double kp, double kd,
                              leg_command_t* out) const {
  const bool fold = config_.legs.implicit_feedforward && kp >= 1.0;
  for (int j = 0; j < 3; ++j) {
    const int i = 3 * leg + j;
    const double tau = std::clamp(tau_ff[j], -effort_limit_, effort_limit_);
    // Same law tau_ff + kp (q_des - q) either way; folded, the driver applies it implicitly.
    out->q_des[i] = fold ? q_des[j] + tau / kp : q_des[j];
    out->tau_ff[i] = fold ? 0.0 : tau;
    out->qd_des[i] = qd_des[j];
    out->kp[i] = kp;
    out->kd[i] = kd;
  }
}

Eigen::Vector3d TrunkController::SqueezeForce(int leg,
                                              const std::array<bool, kLegs>& stance) const {
  // Only on four feet: left and right pairs at the same x cancel in force and moment.
  for (int l = 0; l < kLegs; ++l) {
    if (!stance[l]) return Eigen::Vector3d::Zero();
  }
  const double side = (leg == 0 || leg == 2) ? -1.0 : 1.0;  // towards the centre line
  Eigen::Vector3d f = RotZ(kin_.yaw) * Eigen::Vector3d(0, side * config_.legs.stance_squeeze, 0);
  // Stay inside the pyramid the QP used, with the QP's own tangential force.
  const Eigen::Vector3d total = grf_.f_W[leg] + f;
  const double limit = config_.qp.friction * total.z();
  const double tangential = std::abs(total.x()) + std::abs(total.y());
  if (tangential > limit && tangential > 0) f *= std::max(0.0, limit / tangential);
  return f;
}

leg_command_t TrunkController::Damping(const robot_state_t& state) const {
  leg_command_t out{};
  out.utime = state.utime;
  for (int i = 0; i < kJoints; ++i) {
    out.q_des[i] = std::isfinite(state.leg_q[i]) ? state.leg_q[i] : 0.0;
    out.kd[i] = config_.legs.damping_kd;
  }
  return out;
}

leg_command_t TrunkController::Step(const robot_state_t& state, const base_command_t& command,
                                    int64_t utime) {
  ++status_.ticks;
  status_.detail = "";
  if (clock_started_ && utime < last_utime_) {
    // The robot clock started over (simulator reset, log replay): start over too.
    Reset();
    ++status_.clock_restarts;
  }
  const double nominal_dt = 1.0 / config_.rate_hz;
  const double dt =
      clock_started_ ? std::clamp((utime - last_utime_) * 1e-6, 0.0, 5 * nominal_dt) : nominal_dt;
  clock_started_ = true;
  last_utime_ = utime;

  if (!ReadState(state)) {
    ++status_.invalid_inputs;
    status_.mode = ControllerMode::kInvalidInput;
    status_.detail = "non-finite ROBOT_STATE: damping";
    references_valid_ = false;
    return Damping(state);
  }
  status_.roll = kin_.roll;
  status_.pitch = kin_.pitch;
  status_.yaw = kin_.yaw;
  if (!references_valid_) LatchReferences();
  status_.height = kin_.p_WB.z() - (ground_foot_z_ - foot_radius_);

  // Falls latch damping.
  const SafetyConfig& safety = config_.safety;
  if (rising_ && status_.height >= safety.fall_height + kRiseMargin) rising_ = false;
  if (std::abs(kin_.roll) > safety.fall_tilt || std::abs(kin_.pitch) > safety.fall_tilt ||
      (!rising_ && status_.height < safety.fall_height)) {
    fallen_ = true;
  }
  status_.fallen = fallen_;
  if (fallen_) {
    status_.mode = ControllerMode::kFallen;
    status_.detail = "fall detected (tilt or height beyond limits): damping";
    status_.trotting = false;
    references_valid_ = false;
    return Damping(state);
  }

  const int64_t timeout_us = static_cast<int64_t>(safety.stale_timeout * 1e6);
  status_.state_stale = utime - state.utime > timeout_us;
  const bool command_valid = command.gait >= base_command_t::GAIT_STAND &&
                             command.gait <= base_command_t::GAIT_DAMP && AllFinite(command.v_B) &&
                             AllFinite(command.w_B) && std::isfinite(command.body_height) &&
                             std::isfinite(command.roll) && std::isfinite(command.pitch);
  status_.command_stale = !command_valid || std::abs(state.utime - command.utime) > timeout_us;
  const bool stale = status_.state_stale || status_.command_stale;
  if (stale) ++status_.stale_ticks;
  Command cmd = EffectiveCommand(command, stale);
  if (rising_ && cmd.gait == base_command_t::GAIT_TROT) {
    // Up first: a trot from a sagged trunk has no room to swing the feet.
    cmd.gait = base_command_t::GAIT_STAND;
    cmd.vx = cmd.vy = cmd.wz = 0;
  }

  if (cmd.gait == base_command_t::GAIT_DAMP) {
    status_.mode = ControllerMode::kDampCommanded;
    status_.detail = "GAIT_DAMP commanded";
    status_.trotting = false;
    references_valid_ = false;
    return Damping(state);
  }

  UpdateReferences(cmd, dt);
  gait_.Update(dt, cmd.gait == base_command_t::GAIT_TROT);
  status_.trotting = gait_.trotting();
  if (stale) {
    status_.mode = ControllerMode::kStaleHold;
    status_.detail = status_.state_stale
                         ? "stale ROBOT_STATE: holding a stand"
                         : "stale, missing or invalid BASE_COMMAND: holding a stand";
  } else {
    status_.mode = gait_.trotting() ? ControllerMode::kTrot : ControllerMode::kStand;
  }
  if (rising_ && !stale) status_.detail = "standing up from a low trunk";

  // Contact transitions: lift-off remembers where the swing starts, touch-down anchors the foot.
  std::array<bool, kLegs> stance;
  double ground_sum = 0;
  int stance_count = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    stance[leg] = gait_.InStance(leg);
    if (was_stance_[leg] && !stance[leg]) liftoff_W_[leg] = kin_.p_WFoot[leg];
    if (!was_stance_[leg] && stance[leg]) anchor_W_[leg] = kin_.p_WFoot[leg];
    was_stance_[leg] = stance[leg];
    if (stance[leg]) {
      ground_sum += anchor_W_[leg].z();
      ++stance_count;
    }
  }
  if (stance_count > 0) {
    // Slow filter: a single foot landing a little high must not move the height reference.
    ground_foot_z_ += 0.05 * (ground_sum / stance_count - ground_foot_z_);
  }

  ComputeWrench();
  for (int leg = 0; leg < kLegs; ++leg) {
    problem_.stance[leg] = stance[leg];
    problem_.r_W[leg] = kin_.p_WFoot[leg] - kin_.p_WCom;
  }
  problem_.wrench_W = wrench_W_;
  status_.qp_status = qp_.Solve(problem_, &grf_);
  if (status_.qp_status != GrfStatus::kOk) ++status_.qp_failures;
  status_.qp_iterations = grf_.iterations;
  status_.wrench_error = (grf_.achieved_wrench_W - wrench_W_).norm();

  leg_command_t out{};
  out.utime = state.utime;
  const LegGainsConfig& gains = config_.legs;
  const Eigen::Matrix3d R_BW = kin_.R_WB.transpose();
  const Eigen::Matrix3d R_yaw = RotZ(kin_.yaw);
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto& lm = model_.leg(static_cast<model::LegId>(leg));
    const Eigen::Vector3d tau_g = LegGravityTorque(leg);
    Eigen::Vector3d p_W_des, v_W_des;
    double kp, kd;
    Eigen::Vector3d tau_ff = tau_g;
    if (stance[leg]) {
      p_W_des = anchor_W_[leg];
      v_W_des.setZero();
      kp = gains.stance_kp;
      kd = gains.stance_kd;
      tau_ff -= kin_.J_B[leg].transpose() * (R_BW * (grf_.f_W[leg] + SqueezeForce(leg, stance)));
    } else {
      FootholdInput in;
      const Eigen::Vector3d r_nominal_W =
          R_yaw * Eigen::Vector3d(nominal_BFoot_[leg].x(), nominal_BFoot_[leg].y(), 0);
      in.r_W_nominal = r_nominal_W;
      in.p_W_nominal = kin_.p_WB + r_nominal_W;
      in.v_W = Eigen::Vector3d(kin_.v_WB_W.x(), kin_.v_WB_W.y(), 0);
      in.v_W_des = v_ref_W_;
      in.yaw_rate_des = wz_ref_;
      in.time_to_touchdown = gait_.SwingTimeLeft(leg);
      in.stance_duration = gait_.stance_duration();
      in.capture_gain = config_.swing.capture_gain;
      in.max_step = config_.swing.max_step;
      in.ground_z = ground_foot_z_;
      const Eigen::Vector3d foothold = RaibertFoothold(in);
      const SwingPoint sp = SwingTrajectory(liftoff_W_[leg], foothold, config_.swing.height,
                                            gait_.swing_duration(), gait_.SwingProgress(leg));
      p_W_des = sp.p_W;
      v_W_des = sp.v_W;
      kp = gains.swing_kp;
      kd = gains.swing_kd;
    }
    foot_target_W_[leg] = p_W_des;
    const Eigen::Vector3d p_B_des = R_BW * (p_W_des - kin_.p_WB);
    const model::LegIkResult ik = lm.InverseKinematics(p_B_des);
    if (ik.status == model::LegIkStatus::kOk) {
      last_q_des_[leg] = ik.q;
    } else {
      ++status_.ik_failures;  // keep the last reachable target
    }
    // Foot velocity relative to the trunk, in B: R^T (v_foot - v_base) - w x p_BFoot.
    const Eigen::Vector3d v_B_rel =
        R_BW * (v_W_des - kin_.v_WB_W) - kin_.w_WB_B.cross(kin_.p_BFoot[leg]);
    FillLeg(leg, last_q_des_[leg], JointRates(leg, v_B_rel), tau_ff, kp, kd, &out);
  }

  bool finite = true;
  for (int i = 0; i < kJoints; ++i) {
    finite = finite && std::isfinite(out.q_des[i]) && std::isfinite(out.qd_des[i]) &&
             std::isfinite(out.tau_ff[i]);
  }
  if (!finite) {
    ++status_.invalid_inputs;
    status_.mode = ControllerMode::kInvalidInput;
    status_.detail = "non-finite leg command computed: damping";
    references_valid_ = false;
    return Damping(state);
  }
  return out;
}

}  // namespace quadsag::locomotion
