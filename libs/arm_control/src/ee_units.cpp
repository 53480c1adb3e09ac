#include "quadsag/arm_control/ee_units.hpp"

#include "quadsag/arm_control/torque_laws.hpp"

namespace quadsag::arm_control {

using Cmd = sag_command_t;
using model::ArmFrame;

void ApplyEeOrientation(const ArmContext& ctx, const Eigen::Matrix3d& R_AC_des,
                        ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  const Eigen::Matrix3d J_rot = t.J_ee.block<3, 3>(3, 4);
  const Eigen::Vector3d w = t.J_ee.bottomRows<3>() * t.qd;
  const Eigen::Vector3d tau =
      EeOrientationTorque(J_rot, R_AC_des * ctx.R_CEE, t.kin.pose(ArmFrame::kEndEffector).linear(),
                          w, k.ee_kp, k.ee_kd);
  out.tau.tail<3>() += tau;
}

// ---- ARM_VISUAL_SERVOING

void VisualServoingUnit::Acquire(const ArmContext& ctx, JointGroup) {
  servo_.Reset(ctx.tick.q.tail<3>());
}

void VisualServoingUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  const model::ArmModel& arm = ctx.arm;
  reached_ = 0;
  if (t.target_visible) {
    servoing::IbvsInput in;
    in.x = t.feature_x;
    in.y = t.feature_y;
    in.depth = t.feature_depth;
    const Eigen::Isometry3d& X_AC = t.kin.pose(ArmFrame::kCamera);
    in.R_BC = arm.X_BA().linear() * X_AC.linear();
    in.J_C = servoing::CameraWristJacobian(arm, t.kin);
    ArmVector qd_other = t.qd;
    qd_other.tail<3>().setZero();
    in.v_arm_other_C = servoing::RotateTwist(X_AC.linear().transpose(), t.J_cam * qd_other);
    in.v_base_C = servoing::CameraTwistFromBase(t.X_WB, t.v_WB_W, t.w_WB_B, arm.X_BA() * X_AC);
    const Eigen::Vector3d lower_lim = arm.lower_limits().tail<3>();
    const Eigen::Vector3d upper_lim = arm.upper_limits().tail<3>();
    const servoing::IbvsOutput& o = servo_.Step(in, t.q.tail<3>(), lower_lim, upper_lim, k.dt);
    out.image_error_norm = o.error.norm();
    if (o.ok && o.error.norm() <= k.servo.reached_error) reached_ = Cmd::ARM_VISUAL_SERVOING;
  } else {
    servo_.Hold();  // stale detection: no servoing term, hold the pose
  }
  for (int j = 0; j < 3; ++j)
    SetJointPd(ctx, out, 4 + j, servo_.q_target()[j], servo_.qd_target()[j], k.servo.kp[j],
               k.servo.kd[j]);
}

// ---- ARM_EE_LOOK_BACK

void EeLookBackUnit::Start(const ArmContext& ctx) {
  generator_.Start(ctx.tick.p_A_wrist, ctx.sag.side, ctx.config.look_back_angle);
}

void EeLookBackUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const Eigen::Matrix3d& R_AC = ctx.tick.kin.pose(ArmFrame::kCamera).linear();
  const Eigen::Matrix3d R_AC_des =
      generator_.Step(k.look_down_angle, k.look_back_rate, k.dt, R_AC, k.ee_tolerance);
  ApplyEeOrientation(ctx, R_AC_des, out);
}

int32_t EeLookBackUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_EE_LOOK_BACK} : 0;
}

// ---- ARM_EE_HEIGHT_ROLL

void EeHeightRollUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const Eigen::Matrix3d& R_AC = ctx.tick.kin.pose(ArmFrame::kCamera).linear();
  const Eigen::Matrix3d R_AC_des =
      generator_.Step(ctx.tick.p_A_wrist, k.look_down_angle, R_AC, k.ee_tolerance);
  ApplyEeOrientation(ctx, R_AC_des, out);
}

int32_t EeHeightRollUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_EE_HEIGHT_ROLL} : 0;
}

}  // namespace quadsag::arm_control
