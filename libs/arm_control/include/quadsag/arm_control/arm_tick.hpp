#pragma once
// What the arm controller measures each tick: the arm's state with its kinematics and Jacobians,
// the trunk's pose and twist, and the latest usable detection. Filled in place (no allocation).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>

#include "quadsag/arm_control/config.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/model/arm_model.hpp"
#include "quadsag/robot_state_t.hpp"

namespace quadsag::arm_control {

template <int N>
bool AllFinite(const double (&a)[N]) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

// What one ROBOT_STATE tick measured (the controller's workspace, filled before the units run).
struct ArmTick {
  ArmVector q = ArmVector::Zero(), qd = ArmVector::Zero();
  model::ArmKinematics kin;
  model::ArmJacobian J_ee = model::ArmJacobian::Zero(), J_cam = model::ArmJacobian::Zero(),
                     J_tool = model::ArmJacobian::Zero();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero(), w_WB_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_A_wrist = Eigen::Vector3d::Zero();
  // The latest usable detection.
  std::optional<Eigen::Vector3d> p_W_object;
  bool target_visible = false;
  double feature_x = 0, feature_y = 0, feature_depth = 0;
  // Pixel offset of the target from the image centre, kept from the last detection with one.
  Eigen::Vector2d image_error_px = Eigen::Vector2d::Zero();
};

// Reads a ROBOT_STATE into tick and sets the arm's gravity from the trunk's attitude. False
// (nothing read) for non-finite fields or a quaternion that is not a unit one.
bool ReadArmTick(const robot_state_t& state, model::ArmModel* arm, ArmTick* tick);

// The target of the latest DETECTIONS, if it is seen now and fresh at utime (robot clock).
void ReadDetection(const detections_t* latest, int64_t utime, const ArmControlConfig& config,
                   ArmTick* tick);

}  // namespace quadsag::arm_control
