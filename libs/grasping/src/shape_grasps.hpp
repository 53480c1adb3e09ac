#pragma once
// Hand poses placed on a fitted shape (shape_fit.hpp): closing through a sphere's centre, across
// a cylinder's axis (from the side or from the top of a standing one, from above a lying one)
// and along a box's face normals (from above or from the side facing the robot). Approaches
// come from the robot's side; their yaw and tilt are spread so that the reach and collision
// checks can drop some and still leave others.
#include <Eigen/Core>
#include <vector>

#include "quadsag/grasping/params.hpp"
#include "shape_fit.hpp"

namespace quadsag::grasping::internal {

struct ShapeGrasp {
  Eigen::Vector3d p_W_tcp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();  // x approach, y closing
  double width = 0;                                    // the shape's extent along the closing axis
  double preference = 0;  // 0..1, from the family and the approach (higher first)
};

// Gripper frame from an approach (kept) and a closing direction (made orthogonal to it).
Eigen::Matrix3d GripperFrame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing);

// Appends the poses for `shape` (not yet checked for collisions or reach).
void ShapeGrasps(const FittedShape& shape, const HandGeometry& hand, const ShapeParams& params,
                 const Eigen::Vector3d& p_W_robot, std::vector<ShapeGrasp>* out);

}  // namespace quadsag::grasping::internal
