#include "quadsag/arm_control/joint_units.hpp"

namespace quadsag::arm_control {
namespace {

constexpr unsigned kUpperJoints = 0b0001111u;

// Joint PD to q_des on joints 1-4 and/or 5-7; the wrist target follows the wrist with 1-4.
void JointPd(const ArmContext& ctx, const ArmVector& q_des, bool upper, bool lower,
             ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  if (upper) {
    for (int i = 0; i < 4; ++i) SetJointPd(ctx, out, i, q_des[i], 0, k.joint_kp[i], k.joint_kd[i]);
    out.wrist_target_A = ctx.tick.p_A_wrist;
  }
  if (lower)
    for (int i = 4; i < 7; ++i) SetJointPd(ctx, out, i, q_des[i], 0, k.joint_kp[i], k.joint_kd[i]);
}

}  // namespace

void PostureUnit::Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) {
  JointPd(ctx, posture_, upper, lower, out);
}

int32_t PostureUnit::CheckReached(const ArmContext& ctx, bool owns_lower) const {
  const ArmControlConfig& k = ctx.config;
  const unsigned mask = owns_lower ? model::kAllJoints : kUpperJoints;
  return PostureReached(ctx.tick.q, ctx.tick.qd, posture_, mask, k.joint_tolerance,
                        k.joint_speed_tolerance)
             ? bit_
             : 0;
}

void JointHoldUnit::Acquire(const ArmContext& ctx, JointGroup group) {
  if (group == JointGroup::kUpper)
    hold_q_.head<4>() = ctx.tick.q.head<4>();
  else
    hold_q_.tail<3>() = ctx.tick.q.tail<3>();
}

void JointHoldUnit::Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) {
  JointPd(ctx, hold_q_, upper, lower, out);
}

}  // namespace quadsag::arm_control
