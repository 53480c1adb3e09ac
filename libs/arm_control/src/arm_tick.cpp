#include "quadsag/arm_control/arm_tick.hpp"

namespace quadsag::arm_control {
namespace {

using model::ArmFrame;

bool StateFinite(const robot_state_t& s) {
  return AllFinite(s.arm_q) && AllFinite(s.arm_qd) && AllFinite(s.p_WB) && AllFinite(s.quat_WB) &&
         AllFinite(s.v_WB_W) && AllFinite(s.w_WB_B) && std::isfinite(s.gripper_opening) &&
         std::abs(Eigen::Vector4d(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]).norm() -
                  1.0) < 1e-3;
}

}  // namespace

bool ReadArmTick(const robot_state_t& s, model::ArmModel* arm, ArmTick* tick) {
  if (!StateFinite(s)) return false;
  for (int i = 0; i < 7; ++i) {
    tick->q[i] = s.arm_q[i];
    tick->qd[i] = s.arm_qd[i];
  }
  const Eigen::Quaterniond quat_WB(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
  tick->X_WB = Eigen::Isometry3d::Identity();
  tick->X_WB.linear() = quat_WB.normalized().toRotationMatrix();
  tick->X_WB.translation() = Eigen::Vector3d(s.p_WB[0], s.p_WB[1], s.p_WB[2]);
  tick->v_WB_W = Eigen::Vector3d(s.v_WB_W[0], s.v_WB_W[1], s.v_WB_W[2]);
  tick->w_WB_B = Eigen::Vector3d(s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]);
  // Gravity in A through the trunk's attitude: a pitched base is compensated correctly.
  const Eigen::Matrix3d R_WA = tick->X_WB.linear() * arm->X_BA().linear();
  arm->set_gravity_A(R_WA.transpose() * Eigen::Vector3d(0, 0, -9.81));
  arm->ForwardKinematics(tick->q, &tick->kin);
  arm->Jacobian(tick->kin, ArmFrame::kEndEffector, &tick->J_ee);
  arm->Jacobian(tick->kin, ArmFrame::kCamera, &tick->J_cam);
  arm->Jacobian(tick->kin, ArmFrame::kToolCentre, &tick->J_tool);
  tick->p_A_wrist = tick->kin.pose(ArmFrame::kWrist).translation();
  return true;
}

void ReadDetection(const detections_t* d, int64_t utime, const ArmControlConfig& config,
                   ArmTick* tick) {
  tick->target_visible = false;
  tick->p_W_object.reset();
  if (d == nullptr || !d->has_target || d->frames_since_seen != 0) return;
  const int64_t age_us = utime - d->utime;
  // A detection from the future (a reset clock) is as unusable as an old one.
  if (age_us < -static_cast<int64_t>(config.detection_future_tolerance * 1e6) ||
      age_us > static_cast<int64_t>(config.detection_timeout * 1e6))
    return;
  if (!std::isfinite(d->target_center_norm[0]) || !std::isfinite(d->target_center_norm[1])) return;
  tick->target_visible = true;
  tick->feature_x = d->target_center_norm[0];
  tick->feature_y = d->target_center_norm[1];
  tick->feature_depth = d->target_3d_valid ? d->target_depth : 0.0;
  if (d->target_index >= 0 && d->target_index < static_cast<int>(d->detections.size())) {
    const detection_t& det = d->detections[static_cast<std::size_t>(d->target_index)];
    tick->image_error_px = Eigen::Vector2d(det.center_px[0] - 0.5 * d->image_width,
                                           det.center_px[1] - 0.5 * d->image_height);
  }
  if (d->target_3d_valid) {
    const Eigen::Vector3d p(d->p_W_target[0], d->p_W_target[1], d->p_W_target[2]);
    if (p.allFinite()) tick->p_W_object = p;
  }
}

}  // namespace quadsag::arm_control
