#pragma once
// Image-based visual servoing (IBVS) of one image point, the thesis' eye-in-hand law.
//
// Features s = (x, y, (R_BC)_zx): the target's bounding-box centre in normalised image
// coordinates (desired (0, 0)) and the base-z component of the camera's x axis (desired 0, so
// the image stays level with the base). With the camera twist v_c = (v, w) expressed in the
// camera optical frame C,
//     s_dot = L v_c,   L = [ -1/Z   0    x/Z   x y      -(1 + x^2)   y  ]
//                          [  0   -1/Z   y/Z   1 + y^2  -x y        -x  ]
//                          [  0     0     0     0       -(R_BC)_zz  (R_BC)_zy ]
// The point rows hold for a static point and the camera's motion relative to the world; the
// level row for the camera's rotation relative to the base B.
//
// Everything here is a pure function or a small class on fixed-size Eigen types; nothing
// allocates.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quadsag/model/arm_model.hpp"

namespace quadsag::servoing {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using InteractionMatrix = Eigen::Matrix<double, 3, 6>;
using WristJacobian = Eigen::Matrix<double, 6, 3>;  // joints 5, 6, 7 -> camera twist in C

// Feature vector s = (x, y, (R_BC)_zx) for a point at normalised image coordinates (x, y).
Eigen::Vector3d Features(double x, double y, const Eigen::Matrix3d& R_BC);

// The 3x6 interaction matrix above; Z is the point's depth along the optical axis (m, > 0).
InteractionMatrix ComputeInteractionMatrix(double x, double y, double Z,
                                           const Eigen::Matrix3d& R_BC);

// Damped pseudo-inverse A^T (A A^T + damping^2 I)^-1 of a wide or square matrix, and
// (A^T A + damping^2 I)^-1 A^T of a tall one. damping = 0 gives the Moore-Penrose inverse of a
// full-rank matrix.
template <int R, int C>
Eigen::Matrix<double, C, R> DampedPseudoInverse(const Eigen::Matrix<double, R, C>& A,
                                                double damping) {
  const double d2 = damping * damping;
  if constexpr (R <= C) {
    const Eigen::Matrix<double, R, R> AAt =
        A * A.transpose() + d2 * Eigen::Matrix<double, R, R>::Identity();
    return A.transpose() * AAt.ldlt().solve(Eigen::Matrix<double, R, R>::Identity());
  } else {
    const Eigen::Matrix<double, C, C> AtA =
        A.transpose() * A + d2 * Eigen::Matrix<double, C, C>::Identity();
    return AtA.ldlt().solve(Eigen::Matrix<double, C, C>::Identity()) * A.transpose();
  }
}

// A twist (v, w) expressed in frame F, re-expressed in G: both halves rotate by R_GF.
Vector6d RotateTwist(const Eigen::Matrix3d& R_GF, const Vector6d& twist_F);

// Camera twist (in C) caused by the base moving with linear velocity v_W (of B's origin, in W)
// and angular velocity w_B (in B), for a camera at X_BC.
Vector6d CameraTwistFromBase(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& v_WB_W,
                             const Eigen::Vector3d& w_WB_B, const Eigen::Isometry3d& X_BC);

// The camera-frame Jacobian of joints 5, 6, 7 from the arm model (6x3, linear on top).
WristJacobian CameraWristJacobian(const model::ArmModel& arm, const model::ArmKinematics& kin);

// How the compensated camera twist becomes joint rates.
enum class JointMapping {
  // q_dot = (L J)^+ (-lambda e - L v_other): exact feature-space mapping through the 3x3
  // feature Jacobian of joints 5-7 (the error decays as exp(-lambda t) where L J is regular).
  kFeatureSpace,
  // q_dot = J^+ (v_c - v_other), v_c = -lambda L^+ e: least squares in twist space.
  kTwistSpace,
};

struct IbvsOptions {
  double gain = 2.0;              // lambda, 1/s
  double pinv_damping = 1e-3;     // damping of L^+ and of the joint mapping
  double max_joint_rate = 1.0;    // rad/s, each of joints 5-7
  double max_target_lead = 0.25;  // rad: targets stay this close to the measured joints
  double default_depth = 1.0;     // m, used when the detection has no valid depth
  double min_depth = 0.1;         // m: smaller depths are clamped (avoids 1/Z blow-up)
  JointMapping mapping = JointMapping::kFeatureSpace;
};

struct IbvsInput {
  double x = 0, y = 0;  // normalised image coordinates of the target
  double depth = 0;     // m; <= 0 or non-finite: options.default_depth
  Eigen::Matrix3d R_BC = Eigen::Matrix3d::Identity();
  WristJacobian J_C = WristJacobian::Zero();  // joints 5-7 -> camera twist (in C)
  // Camera twist in C caused by everything else: joints 1-4 (relative to B) and the base
  // (relative to W). Only the first moves the level feature.
  Vector6d v_arm_other_C = Vector6d::Zero();
  Vector6d v_base_C = Vector6d::Zero();
};

struct IbvsOutput {
  Eigen::Vector3d error = Eigen::Vector3d::Zero();        // s - s*
  Vector6d camera_twist = Vector6d::Zero();               // v_c = -lambda L^+ e (in C)
  Eigen::Vector3d joint_rates = Eigen::Vector3d::Zero();  // joints 5, 6, 7, rad/s (clamped)
  bool ok = false;  // false: non-finite input; joint_rates are zero
};

// One IBVS evaluation (no state).
IbvsOutput ComputeIbvs(const IbvsInput& in, const IbvsOptions& options);

// IBVS plus the integration of joint targets for joints 5-7 (the joint PD follows them).
class WristServo {
 public:
  explicit WristServo(const IbvsOptions& options = IbvsOptions{}) : options_(options) {}

  // Starts from the measured joints (call when servoing (re)starts).
  void Reset(const Eigen::Vector3d& q_567) {
    q_target_ = q_567;
    qd_target_.setZero();
  }
  // Integrates one step of dt seconds; q_567 are the measured joints, lower/upper their limits.
  const IbvsOutput& Step(const IbvsInput& in, const Eigen::Vector3d& q_567,
                         const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double dt);
  // Holds the targets (no fresh detection): zero rate.
  void Hold() { qd_target_.setZero(); }

  const Eigen::Vector3d& q_target() const { return q_target_; }
  const Eigen::Vector3d& qd_target() const { return qd_target_; }
  const IbvsOutput& last() const { return last_; }
  const IbvsOptions& options() const { return options_; }

 private:
  IbvsOptions options_;
  Eigen::Vector3d q_target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d qd_target_ = Eigen::Vector3d::Zero();
  IbvsOutput last_;
};

}  // namespace quadsag::servoing
