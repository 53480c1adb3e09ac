#include "quadsag/servoing/ibvs.hpp"

#include <algorithm>
#include <cmath>

namespace quadsag::servoing {

Eigen::Vector3d Features(double x, double y, const Eigen::Matrix3d& R_BC) {
  return {x, y, R_BC(2, 0)};
}

InteractionMatrix ComputeInteractionMatrix(double x, double y, double Z,
                                           const Eigen::Matrix3d& R_BC) {
  const double iz = 1.0 / Z;
  InteractionMatrix L;
  L << -iz, 0, x * iz, x * y, -(1 + x * x), y,  //
      0, -iz, y * iz, 1 + y * y, -x * y, -x,    //
      0, 0, 0, 0, -R_BC(2, 2), R_BC(2, 1);
  return L;
}

Vector6d RotateTwist(const Eigen::Matrix3d& R_GF, const Vector6d& twist_F) {
  Vector6d out;
  out.head<3>() = R_GF * twist_F.head<3>();
  out.tail<3>() = R_GF * twist_F.tail<3>();
  return out;
}

Vector6d CameraTwistFromBase(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& v_WB_W,
                             const Eigen::Vector3d& w_WB_B, const Eigen::Isometry3d& X_BC) {
  const Eigen::Matrix3d R_CB = X_BC.linear().transpose();
  const Eigen::Vector3d v_B = X_WB.linear().transpose() * v_WB_W;
  Vector6d twist_C;
  twist_C.head<3>() = R_CB * (v_B + w_WB_B.cross(X_BC.translation()));
  twist_C.tail<3>() = R_CB * w_WB_B;
  return twist_C;
}

WristJacobian CameraWristJacobian(const model::ArmModel& arm, const model::ArmKinematics& kin) {
  const WristJacobian J_A = arm.WristJointsJacobian(kin, model::ArmFrame::kCamera);
  const Eigen::Matrix3d R_CA = kin.pose(model::ArmFrame::kCamera).linear().transpose();
  WristJacobian J_C;
  J_C.topRows<3>() = R_CA * J_A.topRows<3>();
  J_C.bottomRows<3>() = R_CA * J_A.bottomRows<3>();
  return J_C;
}

namespace {

bool AllFinite(const IbvsInput& in) {
  return std::isfinite(in.x) && std::isfinite(in.y) && in.R_BC.allFinite() && in.J_C.allFinite() &&
         in.v_arm_other_C.allFinite() && in.v_base_C.allFinite();
}

}  // namespace

IbvsOutput ComputeIbvs(const IbvsInput& in, const IbvsOptions& options) {
  IbvsOutput out;
  if (!AllFinite(in)) return out;
  double Z = (std::isfinite(in.depth) && in.depth > 0) ? in.depth : options.default_depth;
  Z = std::max(Z, options.min_depth);
  const InteractionMatrix L = ComputeInteractionMatrix(in.x, in.y, Z, in.R_BC);
  out.error = Features(in.x, in.y, in.R_BC);  // desired features are all zero
  out.camera_twist = -options.gain * DampedPseudoInverse(L, options.pinv_damping) * out.error;

  // The base's rotation does not change the camera's attitude relative to the base.
  InteractionMatrix L_points = L;
  L_points.row(2).setZero();
  Eigen::Vector3d qd;
  if (options.mapping == JointMapping::kFeatureSpace) {
    const Eigen::Matrix3d LJ = L * in.J_C;
    const Eigen::Vector3d wanted =
        -options.gain * out.error - L * in.v_arm_other_C - L_points * in.v_base_C;
    qd = DampedPseudoInverse(LJ, options.pinv_damping) * wanted;
  } else {
    const Vector6d needed = out.camera_twist - in.v_arm_other_C - in.v_base_C;
    qd = DampedPseudoInverse(in.J_C, options.pinv_damping) * needed;
  }
  if (!qd.allFinite()) return out;
  // Scale the whole vector (keeps the direction) so no joint exceeds its rate.
  const double peak = qd.cwiseAbs().maxCoeff();
  if (peak > options.max_joint_rate) qd *= options.max_joint_rate / peak;
  out.joint_rates = qd;
  out.ok = true;
  return out;
}

const IbvsOutput& WristServo::Step(const IbvsInput& in, const Eigen::Vector3d& q_567,
                                   const Eigen::Vector3d& lower, const Eigen::Vector3d& upper,
                                   double dt) {
  last_ = ComputeIbvs(in, options_);
  if (!last_.ok || !q_567.allFinite()) {
    Hold();
    return last_;
  }
  qd_target_ = last_.joint_rates;
  q_target_ += qd_target_ * dt;
  // No wind-up: a blocked joint does not let its target run away.
  const Eigen::Vector3d lead = Eigen::Vector3d::Constant(options_.max_target_lead);
  q_target_ = q_target_.cwiseMax(q_567 - lead).cwiseMin(q_567 + lead);
  q_target_ = q_target_.cwiseMax(lower).cwiseMin(upper);
  return last_;
}

}  // namespace quadsag::servoing
