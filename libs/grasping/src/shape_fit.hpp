#pragma once
// Shape primitives fitted to one view of a known object class: a sphere (ball), a cylinder
// (bottle, standing or lying) or a box resting on a face. A single view sees about half of an
// object; the primitive supplies the hidden half, so grasps can close on surfaces the camera
// cannot see (a ball's equator, a box's far face) and the hand's path can be checked against
// the whole object instead of the visible skin.
#include <Eigen/Core>
#include <string>

#include "quadsag/grasping/params.hpp"

namespace quadsag::grasping::internal {

struct FittedShape {
  ShapeKind kind = ShapeKind::kSphere;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // W
  // Shape axes in W: z is the cylinder's axis or the box's up axis; x, y the box's face normals.
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();
  // Sphere (r, r, r); cylinder (r, r, half length); box (half x, half y, half z).
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  double rms = 0;        // m, residual of the points against the fitted surface
  double support_z = 0;  // m, height of the surface the object rests on (ground or table)
  int points = 0;

  // Signed distance of a W point to the shape's surface (negative inside).
  double SignedDistance(const Eigen::Vector3d& p_W) const;
};

// Fits `kind` to the object points (W). Points of a horizontal support (a table top inside the
// detection box) are recognised as the lowest of two upward-facing layers and left out; the
// support height is the ground's (`ground_z`) unless such a layer is found. False with *why when
// the points do not make a plausible shape of that kind (too few, residual above max_rms, size
// out of range).
bool FitShape(ShapeKind kind, const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals,
              double ground_z, const ShapeParams& params, FittedShape* out, std::string* why);

}  // namespace quadsag::grasping::internal
