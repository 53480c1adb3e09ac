#include "quadsag/arm_control/torque_laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace quadsag::arm_control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(TorqueLaws, JointPd) {
  ArmVector q = ArmVector::Zero(), qd = ArmVector::Zero(), q_des = ArmVector::Zero(),
            qd_des = ArmVector::Zero();
  q_des[0] = 0.1;
  qd[1] = 2.0;
  qd_des[2] = 1.0;
  const ArmVector kp = ArmVector::Constant(100), kd = ArmVector::Constant(5);
  const ArmVector tau = JointPdTorque(q, qd, q_des, qd_des, kp, kd);
  EXPECT_DOUBLE_EQ(tau[0], 10.0);
  EXPECT_DOUBLE_EQ(tau[1], -10.0);
  EXPECT_DOUBLE_EQ(tau[2], 5.0);
  EXPECT_DOUBLE_EQ(tau[3], 0.0);
}

TEST(TorqueLaws, WristImpedanceIsJacobianTransposeOfTheSpringDamperForce) {
  Matrix3d J = Matrix3d::Zero();
  J(0, 0) = 2.0;  // joint 1 moves the wrist along x at 2 m/rad
  J(1, 1) = 1.0;
  J(2, 2) = 0.5;
  J(0, 2) = 1.0;
  const Vector3d tau = WristImpedanceTorque(J, Vector3d(0.01, 0, 0), Vector3d::Zero(),
                                            Vector3d::Zero(), Vector3d(0, 0, 0.1), 800, 60);
  // F = (8, 0, -6); tau = J^T F = (16, 0, 8 - 3).
  EXPECT_NEAR(tau[0], 16.0, 1e-12);
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
  EXPECT_NEAR(tau[2], 5.0, 1e-12);
}

TEST(TorqueLaws, OrientationErrorIsTheRotationVector) {
  const Matrix3d Rz = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(OrientationError(Rz, Matrix3d::Identity()).isApprox(Vector3d(0, 0, 0.3)));
  const Matrix3d Rx = Eigen::AngleAxisd(0.2, Vector3d::UnitX()).toRotationMatrix();
  // Expressed in the common frame: from Rz to Rx * Rz is a rotation about x by 0.2.
  EXPECT_TRUE(OrientationError(Rx * Rz, Rz).isApprox(Vector3d(0.2, 0, 0)));
  EXPECT_TRUE(OrientationError(Rz, Rz).isZero(1e-12));
}

TEST(TorqueLaws, EeOrientationTorque) {
  const Matrix3d R_des = Eigen::AngleAxisd(0.2, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d tau = EeOrientationTorque(Matrix3d::Identity(), R_des, Matrix3d::Identity(),
                                           Vector3d(0, 0, 0.5), 10, 1);
  EXPECT_NEAR(tau[2], 1.5, 1e-12);  // 10 * 0.2 - 1 * 0.5
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
}

TEST(TorqueLaws, PoseImpedanceWithARedundantJoint) {
  model::ArmJacobian J = model::ArmJacobian::Zero();
  J.leftCols<6>().setIdentity();  // joint 7 does not move the frame: it is the null space
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity(), X_des = X;
  X_des.translation() = Vector3d(0.1, 0, 0);
  X_des.linear() = Eigen::AngleAxisd(0.1, Vector3d::UnitY()).toRotationMatrix();
  ArmVector q = ArmVector::Zero(), qd = ArmVector::Zero(), q_rest = ArmVector::Zero();
  qd[1] = 0.2;
  q_rest[6] = 0.5;
  PoseImpedanceGains g;
  g.pinv_damping = 0;
  const ArmVector tau = PoseImpedanceTorque(J, X_des, X, model::Vector6d::Zero(), q, qd, q_rest, g);
  EXPECT_NEAR(tau[0], g.kp_position * 0.1, 1e-9);
  EXPECT_NEAR(tau[1], -g.kd_position * 0.2, 1e-9);
  EXPECT_NEAR(tau[4], g.kp_rotation * 0.1, 1e-9);
  EXPECT_NEAR(tau[6], g.null_kp * 0.5, 1e-9);
}

TEST(TorqueLaws, ClampTorqueLimitsAndRemovesNaN) {
  ArmVector tau;
  tau << 50, -50, 1, std::numeric_limits<double>::quiet_NaN(), 9.5, -2, 0;
  const ArmVector limits = (ArmVector() << 39, 39, 39, 39, 9, 9, 9).finished();
  EXPECT_TRUE(ClampTorque(limits, 1.0, &tau));
  EXPECT_DOUBLE_EQ(tau[0], 39);
  EXPECT_DOUBLE_EQ(tau[1], -39);
  EXPECT_DOUBLE_EQ(tau[3], 0);
  EXPECT_DOUBLE_EQ(tau[4], 9);
  ArmVector ok = ArmVector::Zero();
  EXPECT_FALSE(ClampTorque(limits, 1.0, &ok));
}

}  // namespace
}  // namespace quadsag::arm_control
