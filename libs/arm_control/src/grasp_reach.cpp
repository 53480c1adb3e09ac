#include "quadsag/arm_control/grasp_reach.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quadsag/arm_control/generators.hpp"

namespace quadsag::arm_control {
namespace {

Eigen::Vector3d Vec(const double (&a)[3]) {
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

}  // namespace

Eigen::Isometry3d PredictGraspStance(const grasp_t& grasp, const Eigen::Isometry3d& X_WB_now,
                                     const model::ArmModel& arm, const ArmControlConfig& k) {
  const Eigen::Vector3d p_pre = Vec(grasp.p_W_pregrasp);
  const GraspStance stance = AdjustPitch(grasp.p_W_tcp[2], k.crouch_below, k.crouch_height,
                                         k.pitch_per_metre, k.max_pitch);
  const double height = stance.body_height > 0 ? stance.body_height : X_WB_now.translation().z();
  // Facing the pre-grasp, at the distance MoveForwardGrasp settles at.
  const Eigen::Vector3d p_BA = arm.X_BA().translation();
  const Eigen::Vector3d p_WA_now = X_WB_now * p_BA;
  Eigen::Vector2d to_pre = (p_pre - p_WA_now).head<2>();
  const double r_now = to_pre.norm();
  const Eigen::Vector2d dir = r_now > 1e-6 ? Eigen::Vector2d(to_pre / r_now)
                                           : Eigen::Vector2d(X_WB_now.linear().col(0).head<2>());
  const double r = std::clamp(r_now, k.min_reach, k.workspace_reach);
  const double yaw = std::atan2(dir.y(), dir.x());
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(stance.pitch, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  const Eigen::Vector2d p_WA_xy = p_pre.head<2>() - r * dir;
  const Eigen::Vector3d offset = X_WB.linear() * p_BA;
  X_WB.translation() = Eigen::Vector3d(p_WA_xy.x() - offset.x(), p_WA_xy.y() - offset.y(), height);
  return X_WB;
}

GraspReachResult CheckGraspReach(const grasp_t& grasp, const Eigen::Isometry3d& X_WB_now,
                                 const model::ArmModel& arm, const ArmControlConfig& k,
                                 const GraspReachOptions& o, const model::ArmVector* q_now) {
  GraspReachResult out;
  const Eigen::Quaterniond q_WG(grasp.quat_WG[0], grasp.quat_WG[1], grasp.quat_WG[2],
                                grasp.quat_WG[3]);
  if (!(std::abs(q_WG.norm() - 1.0) < 1e-3) || !Vec(grasp.p_W_tcp).allFinite() ||
      !Vec(grasp.p_W_pregrasp).allFinite()) {
    out.why = "grasp pose is not finite or its quaternion is not unit";
    return out;
  }
  out.X_WB_stance = PredictGraspStance(grasp, X_WB_now, arm, k);
  const Eigen::Isometry3d X_AW = (out.X_WB_stance * arm.X_BA()).inverse();
  const Eigen::Matrix3d R_W_tool = ToolRotationFromGrasp(q_WG.normalized().toRotationMatrix());
  struct Pose {
    const char* name;
    Eigen::Vector3d p_W;
  };
  const Pose poses[] = {{"pre-grasp", Vec(grasp.p_W_pregrasp)},
                        {"grasp", Vec(grasp.p_W_tcp)},
                        {"lift", Vec(grasp.p_W_tcp) + Eigen::Vector3d(0, 0, o.lift_height)}};
  model::ArmVector seed = q_now != nullptr && q_now->allFinite() ? *q_now : k.home_q;
  const model::ArmVector& lo = arm.lower_limits();
  const model::ArmVector& hi = arm.upper_limits();
  for (const Pose& pose : poses) {
    Eigen::Isometry3d X_W_tool = Eigen::Isometry3d::Identity();
    X_W_tool.linear() = R_W_tool;
    X_W_tool.translation() = pose.p_W;
    model::IkTarget target;
    target.frame = model::ArmFrame::kToolCentre;
    target.kind = model::IkTarget::Kind::kPose;
    target.X_AF = X_AW * X_W_tool;
    const model::IkResult ik = arm.SolveIk(target, seed);
    char text[160];
    if (ik.position_error > o.position_tolerance ||
        ik.orientation_error > o.orientation_tolerance) {
      std::snprintf(text, sizeof(text),
                    "%s out of reach from the grasp stance (%.3f m, %.2f rad off)", pose.name,
                    ik.position_error, ik.orientation_error);
      out.why = text;
      return out;
    }
    for (int i = 0; i < model::kArmDof; ++i) {
      if (ik.q[i] < lo[i] + o.joint_margin || ik.q[i] > hi[i] - o.joint_margin) {
        std::snprintf(text, sizeof(text), "%s needs joint %d within %.2f rad of its limit",
                      pose.name, i + 1, o.joint_margin);
        out.why = text;
        return out;
      }
    }
    seed = ik.q;
  }
  out.reachable = true;
  return out;
}

}  // namespace quadsag::arm_control
