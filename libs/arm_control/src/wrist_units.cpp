#include "quadsag/arm_control/wrist_units.hpp"

#include "quadsag/arm_control/torque_laws.hpp"

namespace quadsag::arm_control {

using Cmd = sag_command_t;

void ApplyWristImpedance(const ArmContext& ctx, const Eigen::Vector3d& target_A, double q3,
                         ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  const Eigen::Vector3d qd_124(t.qd[0], t.qd[1], t.qd[3]);
  out.wrist_target_A = target_A;
  const Eigen::Matrix3d J_w = ctx.arm.WristPositionJacobian(t.kin);
  const Eigen::Vector3d tau = WristImpedanceTorque(
      J_w, target_A, t.p_A_wrist, Eigen::Vector3d::Zero(), J_w * qd_124, k.wrist_kp, k.wrist_kd);
  out.tau[0] += tau[0];
  out.tau[1] += tau[1];
  out.tau[3] += tau[2];
  SetJointPd(ctx, out, 2, q3, 0, k.joint_kp[2], k.joint_kd[2]);
}

// ---- ARM_WRIST_ADJUST_HEIGHT

void WristAdjustHeightUnit::Start(const ArmContext& ctx) {
  generator_.Start(ctx.tick.p_A_wrist);
}

void WristAdjustHeightUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  std::optional<Eigen::Vector3d> p_A_grasp;
  if (ctx.sag.has_grasp) {
    const Eigen::Isometry3d X_AW = (t.X_WB * ctx.arm.X_BA()).inverse();
    p_A_grasp = X_AW * Eigen::Vector3d(ctx.sag.grasp.p_W_tcp[0], ctx.sag.grasp.p_W_tcp[1],
                                       ctx.sag.grasp.p_W_tcp[2]);
  }
  const Eigen::Vector3d target =
      generator_.Step(t.p_A_wrist, p_A_grasp, k.wrist_above_grasp, k.min_wrist_radius,
                      k.min_wrist_height, k.wrist_speed, k.dt, k.wrist_tolerance);
  // Joint 3 at the search posture's value while a wrist unit runs.
  ApplyWristImpedance(ctx, target, k.home_q[2], out);
}

int32_t WristAdjustHeightUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_WRIST_ADJUST_HEIGHT} : 0;
}

// ---- ARM_WRIST_POSITION

void WristPositionUnit::Start(const ArmContext& ctx) {
  generator_.Start(ctx.circle, ctx.tick.p_A_wrist);
}

void WristPositionUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  std::optional<Eigen::Vector3d> p_A_object;
  if (t.p_W_object) p_A_object = (t.X_WB * ctx.arm.X_BA()).inverse() * *t.p_W_object;
  const Eigen::Vector3d target = generator_.Step(t.p_A_wrist, p_A_object, k.wrist_circle_rate, k.dt,
                                                 k.azimuth_tolerance, k.wrist_tolerance);
  ApplyWristImpedance(ctx, target, k.home_q[2], out);
}

int32_t WristPositionUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_WRIST_POSITION} : 0;
}

// ---- ARM_WRIST_CIRCLE

void WristCircleUnit::Start(const ArmContext& ctx) {
  generator_.Start(ctx.circle, ctx.tick.p_A_wrist);
}

void WristCircleUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const Eigen::Vector3d target = generator_.Step(ctx.tick.p_A_wrist, ctx.sag.side,
                                                 k.wrist_circle_rate, k.dt, k.azimuth_tolerance);
  ApplyWristImpedance(ctx, target, k.home_q[2], out);
}

int32_t WristCircleUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_WRIST_CIRCLE} : 0;
}

// ---- wrist hold

void WristHoldUnit::Acquire(const ArmContext& ctx, JointGroup) {
  hold_A_ = ctx.tick.p_A_wrist;
  q3_ = ctx.tick.q[2];
}

void WristHoldUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  ApplyWristImpedance(ctx, hold_A_, q3_, out);
}

}  // namespace quadsag::arm_control
