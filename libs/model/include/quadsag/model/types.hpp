#pragma once
// Fixed-size types shared by the model library.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quadsag/model/description.hpp"

namespace quadsag::model {

using ArmVector = Eigen::Matrix<double, kArmDof, 1>;
using ArmMatrix = Eigen::Matrix<double, kArmDof, kArmDof>;
// Geometric Jacobian of a frame: LINEAR velocity on top (rows 0-2, velocity of the frame's
// origin), ANGULAR velocity below (rows 3-5), both expressed in the arm base frame A unless
// said otherwise. Linear-on-top matches the IBVS twist [v; w].
using ArmJacobian = Eigen::Matrix<double, 6, kArmDof>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Mass properties of a rigid body in some frame F: CoM p_FCom and rotational inertia about
// the CoM expressed in F.
struct MassProperties {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

  static MassProperties From(const InertialDescription& d);
  // The same body described in frame G, given X_GF.
  MassProperties Transformed(const Eigen::Isometry3d& X_GF) const;
  // Two bodies welded together (both in the same frame).
  MassProperties Combined(const MassProperties& other) const;
};

// Rotation R = Rz(rpy[2]) Ry(rpy[1]) Rx(rpy[0]) (URDF convention).
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

}  // namespace quadsag::model
