#include "quadsag/arm_control/grasp_pose_unit.hpp"

namespace quadsag::arm_control {

using Cmd = sag_command_t;
using model::ArmFrame;

GraspPoseUnit::GraspPoseUnit(const ArmControlConfig& k) {
  generator_.SetPathShape(k.grasp_turn_until, k.grasp_final_speed_fraction, k.grasp_rise_first);
  gains_.kp_position = k.pose_kp_position;
  gains_.kd_position = k.pose_kd_position;
  gains_.kp_rotation = k.pose_kp_rotation;
  gains_.kd_rotation = k.pose_kd_rotation;
  gains_.null_kp = k.null_kp;
  gains_.null_kd = k.null_kd;
  gains_.pinv_damping = k.pose_pinv_damping;
}

void GraspPoseUnit::Start(const ArmContext&) {
  started_for_.setConstant(1e9);  // restart
}

void GraspPoseUnit::Step(const ArmContext& ctx, bool, bool, ArmUnitOutput& out) {
  const ArmControlConfig& k = ctx.config;
  const ArmTick& t = ctx.tick;
  const sag_command_t& sag = ctx.sag;
  const double dt = k.dt;
  const Eigen::Isometry3d X_WA = t.X_WB * ctx.arm.X_BA();
  const Eigen::Isometry3d X_W_tool = X_WA * t.kin.pose(ArmFrame::kToolCentre);
  const Eigen::Vector3d p_W_grasp(sag.grasp.p_W_tcp[0], sag.grasp.p_W_tcp[1], sag.grasp.p_W_tcp[2]);
  const Eigen::Vector3d p_W_pregrasp(sag.grasp.p_W_pregrasp[0], sag.grasp.p_W_pregrasp[1],
                                     sag.grasp.p_W_pregrasp[2]);
  const Eigen::Quaterniond q_WG(sag.grasp.quat_WG[0], sag.grasp.quat_WG[1], sag.grasp.quat_WG[2],
                                sag.grasp.quat_WG[3]);
  const Eigen::Vector3d moved = p_W_grasp - started_for_;
  // The same grasp shifted as a whole (the closed-loop reach): the path shifts, no restart.
  const bool shifted = moved.norm() > k.grasp_restart_distance &&
                       moved.norm() <= k.grasp_shift_distance &&
                       ((p_W_pregrasp - started_pregrasp_) - moved).norm() < 1e-9 &&
                       q_WG.coeffs() == started_quat_.coeffs();
  if (shifted) {
    generator_.Shift(moved);
    started_for_ = p_W_grasp;
    started_pregrasp_ = p_W_pregrasp;
  } else if (moved.norm() > k.grasp_restart_distance) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.translation() = p_W_grasp;
    X_WG.linear() = ToolRotationFromGrasp(q_WG.normalized().toRotationMatrix());
    generator_.Start(X_W_tool, p_W_pregrasp, X_WG, /*settle_at_pregrasp=*/true);
    started_for_ = p_W_grasp;
    started_pregrasp_ = p_W_pregrasp;
    started_quat_ = q_WG;
  }
  generator_.Settle(X_W_tool, k.pregrasp_position_tolerance, k.pregrasp_orientation_tolerance,
                    k.pregrasp_max_wait, dt);
  Eigen::Vector3d v_W_des;
  const Eigen::Isometry3d X_W_des = generator_.Step(k.grasp_speed, dt, &v_W_des);
  generator_.UpdateReached(X_W_tool, k.grasp_position_tolerance, k.grasp_orientation_tolerance);
  // The target is fixed in W; the arm sees it in A through the current base pose.
  const Eigen::Isometry3d X_AW = X_WA.inverse();
  Vector6d V_des = Vector6d::Zero();
  V_des.head<3>() = X_AW.linear() * v_W_des;
  out.tau += PoseImpedanceTorque(t.J_tool, X_AW * X_W_des, t.kin.pose(ArmFrame::kToolCentre), V_des,
                                 t.q, t.qd, k.home_q, gains_);
  out.wrist_target_A = t.p_A_wrist;
}

int32_t GraspPoseUnit::Reached() const {
  return generator_.reached() ? int32_t{Cmd::ARM_GRASP_POSE} : 0;
}

}  // namespace quadsag::arm_control
