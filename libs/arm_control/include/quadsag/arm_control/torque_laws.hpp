#pragma once
// The torque controllers of the decoupled arm, each tau = J^T (Kp e + Kd e_dot) on its sub-chain
// (joint-space PD: J = I). The caller adds h(q, qd) once for all joints and sums the
// sub-chains. Pure functions on fixed-size types.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quadsag/model/types.hpp"

namespace quadsag::arm_control {

using model::ArmVector;
using model::Vector6d;

// Rotation vector (axis * angle, in the frame both are expressed in) taking R to R_desired.
Eigen::Vector3d OrientationError(const Eigen::Matrix3d& R_desired, const Eigen::Matrix3d& R);

// Joint PD: kp (q_des - q) + kd (qd_des - qd), per joint.
ArmVector JointPdTorque(const ArmVector& q, const ArmVector& qd, const ArmVector& q_des,
                        const ArmVector& qd_des, const ArmVector& kp, const ArmVector& kd);

// Wrist position impedance on joints 1, 2, 4: J_w (3x3, wrist velocity in A from qd_1,2,4),
// position error and the wrist velocity v = J_w qd_124. Returns the torques of joints 1, 2, 4.
Eigen::Vector3d WristImpedanceTorque(const Eigen::Matrix3d& J_w, const Eigen::Vector3d& p_des,
                                     const Eigen::Vector3d& p, const Eigen::Vector3d& v_des,
                                     const Eigen::Vector3d& v, double kp, double kd);

// End-effector orientation impedance on joints 5, 6, 7: J_rot (3x3, angular rows of the EE
// Jacobian of joints 5-7), desired and current orientation, EE angular velocity.
Eigen::Vector3d EeOrientationTorque(const Eigen::Matrix3d& J_rot, const Eigen::Matrix3d& R_des,
                                    const Eigen::Matrix3d& R, const Eigen::Vector3d& w, double kp,
                                    double kd);

struct PoseImpedanceGains {
  double kp_position = 600, kd_position = 50;
  double kp_rotation = 25, kd_rotation = 2;
  double null_kp = 4, null_kd = 1;
  double pinv_damping = 0.02;
};

// Pose impedance on all joints for a frame with Jacobian J (6x7, linear on top, in A):
//   tau = J^T (K e + D (V_des - J qd)) + (I - J^+ J)^T (null_kp (q_rest - q) - null_kd qd).
ArmVector PoseImpedanceTorque(const model::ArmJacobian& J, const Eigen::Isometry3d& X_des,
                              const Eigen::Isometry3d& X, const Vector6d& V_des, const ArmVector& q,
                              const ArmVector& qd, const ArmVector& q_rest,
                              const PoseImpedanceGains& gains);

// Clamps each joint to +-limit * margin; non-finite entries become 0. Returns true if any
// entry was clamped or replaced.
bool ClampTorque(const ArmVector& limits, double margin, ArmVector* tau);

}  // namespace quadsag::arm_control
