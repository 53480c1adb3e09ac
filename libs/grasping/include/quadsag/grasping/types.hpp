#pragma once
// Inputs and outputs of the grasp generator, as plain structs (no PCL, no LCM I/O).
//
// Gripper frame G (as grasp_t): x = approach (from the palm towards the object), y = closing
// direction (the line the fingers move along), z = x cross y (across the finger width). The
// origin is the tool centre point (between the finger pads). The arm's end-effector frame EE has
// the approach along EE z and the fingers closing along EE x, so
//   G x = EE z,  G y = EE x,  G z = EE y,   i.e.  R_EE_G = [e_y e_z e_x] (columns: G axes in EE)
// and X_W_EE = X_W_G * X_G_EE with p_G_EE = -R_G_EE p_EE_Tcp (see EndEffectorPose()).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace quadsag::grasping {

// Target region in colour-image pixels: x_min, y_min, x_max, y_max (as detection_t.box).
struct Box {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
};

struct Grasp {
  Eigen::Vector3d p_W_tcp = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_WG = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_W_pregrasp = Eigen::Vector3d::Zero();  // p_W_tcp - pregrasp_distance * G x
  double width = 0;  // m, extent of the object between the fingers along G y
  double score = 0;  // higher is better, in [0, 1]
  // Diagnostics.
  double antipodal_quality = 0;  // in [0, 1]
  int points_between = 0;
  bool refined = false;     // pose adjusted by the Ceres refinement
  bool from_shape = false;  // placed on the fitted shape of the class (model-based)

  Eigen::Vector3d approach_W() const { return quat_WG * Eigen::Vector3d::UnitX(); }
  Eigen::Vector3d closing_W() const { return quat_WG * Eigen::Vector3d::UnitY(); }
  Eigen::Vector3d finger_axis_W() const { return quat_WG * Eigen::Vector3d::UnitZ(); }
};

// Rotation of the gripper frame G in the end-effector frame EE (see the top of this file).
Eigen::Matrix3d RotationEndEffectorGripper();
// The end-effector pose X_W_EE that puts the tool centre point and G axes where `grasp` says,
// for a tool centre point at p_EE_Tcp in EE.
Eigen::Isometry3d EndEffectorPose(const Grasp& grasp, const Eigen::Vector3d& p_EE_Tcp);

// Wall-clock time of each stage of one request, ms.
struct GraspTimings {
  double cloud_ms = 0;       // back-projection, crop, depth band, transform to W
  double filter_ms = 0;      // voxel grid and outlier removal
  double normals_ms = 0;     // normals and local reference frames
  double candidates_ms = 0;  // sampling and hand orientations
  double scoring_ms = 0;     // hand search: collisions, points between, antipodal, reach
  double refine_ms = 0;      // Ceres refinement and final ranking
  double total_ms = 0;
};

// Counts that explain a result (why candidates were rejected).
struct GraspStats {
  int pixels_in_box = 0;
  int valid_depth_pixels = 0;
  int object_points = 0;       // after the depth band and ground removal
  int obstacle_points = 0;     // valid points near the box that are not the object
  int dropped_non_finite = 0;  // input points that were NaN or infinite
  int filtered_points = 0;     // object points after voxel grid and outlier removal
  int samples = 0;
  int hands_evaluated = 0;
  int rejected_too_wide = 0;
  int rejected_collision = 0;  // no slide along the approach free of the cloud and the ground
  int rejected_few_points = 0;
  int rejected_antipodal = 0;
  int rejected_reach = 0;
  int valid_hands = 0;
  bool shape_fitted = false;  // the class's shape was fitted (model-based grasps)
  double shape_rms = 0;       // m, its residual
  Eigen::Vector3d shape_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d shape_half_extents = Eigen::Vector3d::Zero();
  int shape_poses = 0;          // poses placed on the shape
  int shape_valid = 0;          // ... that passed the path, collision and reach checks
  double robust_depth = 0;      // m, along the optical axis
  double min_object_width = 0;  // m, narrowest visible extent of the object (0 if unknown)
};

struct GraspResult {
  bool success = false;
  std::string failure_reason;  // empty on success
  std::vector<Grasp> grasps;   // best first
  GraspTimings timings;
  GraspStats stats;
};

}  // namespace quadsag::grasping
