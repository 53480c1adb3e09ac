#include "quadsag/arm_control/torque_laws.hpp"

#include <algorithm>
#include <cmath>

#include "quadsag/servoing/ibvs.hpp"

namespace quadsag::arm_control {

Eigen::Vector3d OrientationError(const Eigen::Matrix3d& R_desired, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R_desired * R.transpose());
  return aa.axis() * aa.angle();
}

ArmVector JointPdTorque(const ArmVector& q, const ArmVector& qd, const ArmVector& q_des,
                        const ArmVector& qd_des, const ArmVector& kp, const ArmVector& kd) {
  return kp.cwiseProduct(q_des - q) + kd.cwiseProduct(qd_des - qd);
}

Eigen::Vector3d WristImpedanceTorque(const Eigen::Matrix3d& J_w, const Eigen::Vector3d& p_des,
                                     const Eigen::Vector3d& p, const Eigen::Vector3d& v_des,
                                     const Eigen::Vector3d& v, double kp, double kd) {
  return J_w.transpose() * (kp * (p_des - p) + kd * (v_des - v));
}

Eigen::Vector3d EeOrientationTorque(const Eigen::Matrix3d& J_rot, const Eigen::Matrix3d& R_des,
                                    const Eigen::Matrix3d& R, const Eigen::Vector3d& w, double kp,
                                    double kd) {
  return J_rot.transpose() * (kp * OrientationError(R_des, R) - kd * w);
}

ArmVector PoseImpedanceTorque(const model::ArmJacobian& J, const Eigen::Isometry3d& X_des,
                              const Eigen::Isometry3d& X, const Vector6d& V_des, const ArmVector& q,
                              const ArmVector& qd, const ArmVector& q_rest,
                              const PoseImpedanceGains& g) {
  const Vector6d V = J * qd;
  Vector6d wrench;
  wrench.head<3>() = g.kp_position * (X_des.translation() - X.translation()) +
                     g.kd_position * (V_des.head<3>() - V.head<3>());
  wrench.tail<3>() = g.kp_rotation * OrientationError(X_des.linear(), X.linear()) +
                     g.kd_rotation * (V_des.tail<3>() - V.tail<3>());
  const Eigen::Matrix<double, 7, 6> J_pinv = servoing::DampedPseudoInverse(J, g.pinv_damping);
  const model::ArmMatrix N = model::ArmMatrix::Identity() - J_pinv * J;
  const ArmVector posture = g.null_kp * (q_rest - q) - g.null_kd * qd;
  return J.transpose() * wrench + N.transpose() * posture;
}

bool ClampTorque(const ArmVector& limits, double margin, ArmVector* tau) {
  bool changed = false;
  for (int i = 0; i < tau->size(); ++i) {
    double& t = (*tau)[i];
    if (!std::isfinite(t)) {
      t = 0;
      changed = true;
      continue;
    }
    const double lim = limits[i] * margin;
    if (std::abs(t) > lim) {
      t = std::clamp(t, -lim, lim);
      changed = true;
    }
  }
  return changed;
}

}  // namespace quadsag::arm_control
