#include "quadsag/arm_control/base_units.hpp"

#include <cmath>

namespace quadsag::arm_control {

bool MaintainPoseUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  AddTwist(generator_.Step(ctx.tick.X_WB, k.maintain_kp, k.max_forward_speed, k.max_yaw_rate,
                           k.distance_tolerance, k.yaw_tolerance),
           out);
  return generator_.reached();
}

bool RotateYawPiUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  AddTwist(generator_.Step(ctx.tick.X_WB, k.yaw_kp, k.max_yaw_rate, k.yaw_tolerance), out);
  return generator_.reached();
}

bool MoveForwardDistanceUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const double set =
      ctx.sag.ee_object_distance > 0 ? ctx.sag.ee_object_distance : k.default_ee_object_distance;
  bool reached = false;
  AddTwist(MoveForwardDistance(ctx.ee_object.distance, set, k.forward_kp, k.max_forward_speed,
                               k.max_backward_speed, k.distance_tolerance, &reached),
           out);
  return reached;
}

bool RotateYawAsEeUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  bool reached = false;
  AddTwist(
      RotateYawAsEe(ctx.ee_object.yaw_error, k.yaw_kp, k.max_yaw_rate, k.yaw_tolerance, &reached),
      out);
  return reached;
}

bool MoveForwardGraspUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const sag_command_t& sag = ctx.sag;
  const Eigen::Isometry3d X_AW = (ctx.tick.X_WB * ctx.arm.X_BA()).inverse();
  const Eigen::Vector3d p_A_pre =
      X_AW * Eigen::Vector3d(sag.grasp.p_W_pregrasp[0], sag.grasp.p_W_pregrasp[1],
                             sag.grasp.p_W_pregrasp[2]);
  bool reached = false;
  AddTwist(MoveForwardGrasp(p_A_pre, k.min_reach, k.workspace_reach, k.forward_kp,
                            k.max_forward_speed, k.max_backward_speed, k.distance_tolerance,
                            k.yaw_kp, k.max_yaw_rate, k.max_grasp_bearing, &reached),
           out);
  return reached;
}

bool AdjustPitchUnit::Step(const BaseContext& ctx, BaseUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const Eigen::Isometry3d& X_WB = ctx.tick.X_WB;
  // Heights are world z: the driver's world frame has the ground under the robot at z = 0
  // (DRIVER_CONTRACT.md), so the stance does not depend on the stance it commands.
  out.stance = AdjustPitch(ctx.sag.grasp.p_W_tcp[2], k.crouch_below, k.crouch_height,
                           k.pitch_per_metre, k.max_pitch);
  const bool height_ok =
      out.stance.body_height <= 0 ||
      std::abs(X_WB.translation().z() - out.stance.body_height) <= k.height_tolerance;
  return height_ok && std::abs(PitchOf(X_WB.linear()) - out.stance.pitch) <= k.pitch_tolerance;
}

}  // namespace quadsag::arm_control
