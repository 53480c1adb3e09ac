#include "quadsag/servoing/ibvs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadsag/model/description.hpp"

namespace quadsag::servoing {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Pose after moving with the body-frame twist (v, w) for dt (first-order exact for small dt).
Isometry3d Advance(const Isometry3d& X_WC, const Vector6d& twist_C, double dt) {
  Isometry3d delta = Isometry3d::Identity();
  const Vector3d w = twist_C.tail<3>() * dt;
  if (w.norm() > 0) delta.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  delta.translation() = twist_C.head<3>() * dt;
  return X_WC * delta;
}

// Features of a world point seen from camera pose X_WC, with the base attitude R_WB.
Vector3d Observe(const Isometry3d& X_WC, const Vector3d& p_W, const Matrix3d& R_WB) {
  const Vector3d p_C = X_WC.inverse() * p_W;
  return Features(p_C.x() / p_C.z(), p_C.y() / p_C.z(), R_WB.transpose() * X_WC.linear());
}

Isometry3d SomeCameraPose() {
  Isometry3d X = Isometry3d::Identity();
  X.linear() =
      (Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) * Eigen::AngleAxisd(-2.0, Vector3d::UnitX()) *
       Eigen::AngleAxisd(0.1, Vector3d::UnitY()))
          .toRotationMatrix();
  X.translation() = Vector3d(0.2, -0.1, 1.1);
  return X;
}

TEST(Ibvs, InteractionMatrixMatchesFiniteDifferencesOfTheProjection) {
  const Isometry3d X_WC = SomeCameraPose();
  const Matrix3d R_WB = Eigen::AngleAxisd(0.2, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d p_W = X_WC * Vector3d(0.15, -0.08, 0.9);  // in view, 0.9 m deep
  const Vector3d s0 = Observe(X_WC, p_W, R_WB);
  const Vector3d p_C = X_WC.inverse() * p_W;
  const InteractionMatrix L =
      ComputeInteractionMatrix(s0.x(), s0.y(), p_C.z(), R_WB.transpose() * X_WC.linear());
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d e = Vector6d::Zero();
    e[k] = 1.0;
    const Vector3d plus = Observe(Advance(X_WC, e, h), p_W, R_WB);
    const Vector3d minus = Observe(Advance(X_WC, e, -h), p_W, R_WB);
    const Vector3d fd = (plus - minus) / (2 * h);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(L(r, k), fd[r], 1e-6) << "row " << r << " col " << k;
  }
}

TEST(Ibvs, KnownEntriesAtTheImageCentre) {
  const InteractionMatrix L = ComputeInteractionMatrix(0, 0, 2.0, Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(L(0, 0), -0.5);
  EXPECT_DOUBLE_EQ(L(1, 1), -0.5);
  EXPECT_DOUBLE_EQ(L(0, 4), -1.0);
  EXPECT_DOUBLE_EQ(L(1, 3), 1.0);
  EXPECT_DOUBLE_EQ(L(2, 4), -1.0);  // -(R_BC)_zz with R = I
  EXPECT_DOUBLE_EQ(L(2, 5), 0.0);
}

TEST(Ibvs, DampedPseudoInverseOfFullRankMatrices) {
  Eigen::Matrix<double, 3, 6> wide;
  wide << 1, 2, 0, 1, 0, 3, 0, 1, 4, 0, 2, 1, 2, 0, 1, 1, 1, 0;
  const Eigen::Matrix<double, 6, 3> wide_pinv = DampedPseudoInverse(wide, 0.0);
  EXPECT_TRUE((wide * wide_pinv).isApprox(Matrix3d::Identity(), 1e-10));
  const Eigen::Matrix<double, 6, 3> tall = wide.transpose();
  const Eigen::Matrix<double, 3, 6> tall_pinv = DampedPseudoInverse(tall, 0.0);
  EXPECT_TRUE((tall_pinv * tall).isApprox(Matrix3d::Identity(), 1e-10));
  // Damping keeps a singular matrix finite.
  const Matrix3d singular = Vector3d(1, 2, 3) * Vector3d(1, 0, 1).transpose();
  EXPECT_TRUE(DampedPseudoInverse(singular, 0.01).allFinite());
}

// A free-flying camera following v_c exactly: every feature decays as exp(-lambda t).
TEST(Ibvs, ErrorDecaysExponentiallyForAStaticPointWithAPerfectModel) {
  Isometry3d X_WC = SomeCameraPose();
  const Matrix3d R_WB = Matrix3d::Identity();
  const Vector3d p_W = X_WC * Vector3d(0.25, 0.12, 1.2);
  IbvsOptions options;
  options.gain = 2.0;
  options.pinv_damping = 0.0;
  const double dt = 1e-3;
  const Vector3d e0 = Observe(X_WC, p_W, R_WB);
  ASSERT_GT(e0.norm(), 0.1);
  for (int k = 1; k <= 2000; ++k) {
    const Vector3d p_C = X_WC.inverse() * p_W;
    IbvsInput in;
    in.x = p_C.x() / p_C.z();
    in.y = p_C.y() / p_C.z();
    in.depth = p_C.z();
    in.R_BC = R_WB.transpose() * X_WC.linear();
    const IbvsOutput out = ComputeIbvs(in, options);
    ASSERT_TRUE(out.ok);
    X_WC = Advance(X_WC, out.camera_twist, dt);
    if (k % 250 == 0) {
      const Vector3d e = Observe(X_WC, p_W, R_WB);
      const double expected = std::exp(-options.gain * k * dt);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(e[i], e0[i] * expected, 0.01 * std::abs(e0[i]) + 1e-4) << "t=" << k * dt;
    }
  }
  EXPECT_LT(Observe(X_WC, p_W, R_WB).norm(), 0.02 * e0.norm());
}

class ArmIbvsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(
        model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_, &error))
        << error;
    arm_ = std::make_unique<model::ArmModel>(desc_);
  }

  // Runs IBVS on joints 5-7 for `seconds`; joints 1-4 move at qd_1234 (compensated or not).
  // Returns the feature error norm at the end and at t = 0.
  std::pair<double, double> Run(const model::ArmVector& qd_1234, bool compensate,
                                JointMapping mapping, double seconds) {
    model::ArmVector q = arm_->home_q();
    model::ArmKinematics kin;
    arm_->ForwardKinematics(q, &kin);
    // Target 1 m in front of the camera, off-centre; fixed in A (base static, B = A rotation).
    const Vector3d p_A = kin.pose(model::ArmFrame::kCamera) * Vector3d(0.2, -0.15, 1.0);
    IbvsOptions options;
    options.gain = 2.0;
    options.mapping = mapping;
    options.max_joint_rate = 10;
    const double dt = 1e-3;
    double e_start = -1, e_end = 0;
    for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
      arm_->ForwardKinematics(q, &kin);
      const Isometry3d& X_AC = kin.pose(model::ArmFrame::kCamera);
      const Vector3d p_C = X_AC.inverse() * p_A;
      IbvsInput in;
      in.x = p_C.x() / p_C.z();
      in.y = p_C.y() / p_C.z();
      in.depth = p_C.z();
      in.R_BC = X_AC.linear();  // R_BA = I
      in.J_C = CameraWristJacobian(*arm_, kin);
      model::ArmJacobian J;
      arm_->Jacobian(kin, model::ArmFrame::kCamera, &J);
      model::ArmVector qd_other = model::ArmVector::Zero();
      qd_other.head<4>() = qd_1234.head<4>();
      if (compensate) in.v_arm_other_C = RotateTwist(X_AC.linear().transpose(), J * qd_other);
      const IbvsOutput out = ComputeIbvs(in, options);
      EXPECT_TRUE(out.ok);
      if (e_start < 0) e_start = out.error.norm();
      e_end = out.error.norm();
      q.head<4>() += qd_other.head<4>() * dt;
      q.tail<3>() += out.joint_rates * dt;
    }
    return {e_start, e_end};
  }

  model::RobotDescription desc_;
  std::unique_ptr<model::ArmModel> arm_;
};

TEST_F(ArmIbvsTest, WristJointsCentreAStaticPoint) {
  const auto [e0, e1] = Run(model::ArmVector::Zero(), true, JointMapping::kFeatureSpace, 2.0);
  EXPECT_GT(e0, 0.1);
  // exp(-2 * 2) = 0.018; allow for the discretisation.
  EXPECT_LT(e1, 0.03 * e0);
}

TEST_F(ArmIbvsTest, TwistSpaceMappingAlsoConverges) {
  const auto [e0, e1] = Run(model::ArmVector::Zero(), true, JointMapping::kTwistSpace, 4.0);
  EXPECT_LT(e1, 0.1 * e0);
}

TEST_F(ArmIbvsTest, CompensatingTheOtherJointsKeepsThePointCentred) {
  model::ArmVector qd = model::ArmVector::Zero();
  qd[0] = 0.3;  // joint 1 swings the whole arm
  qd[1] = 0.1;
  const auto [e0c, e1c] = Run(qd, true, JointMapping::kFeatureSpace, 1.5);
  const auto [e0u, e1u] = Run(qd, false, JointMapping::kFeatureSpace, 1.5);
  EXPECT_DOUBLE_EQ(e0c, e0u);
  EXPECT_LT(e1c, 0.06 * e0c);
  // Without compensation the motion leaves a steady lag.
  EXPECT_GT(e1u, 2.0 * e1c);
}

TEST(Ibvs, NonFiniteInputGivesNoMotion) {
  IbvsInput in;
  in.x = std::numeric_limits<double>::quiet_NaN();
  const IbvsOutput out = ComputeIbvs(in, IbvsOptions{});
  EXPECT_FALSE(out.ok);
  EXPECT_TRUE(out.joint_rates.isZero());
}

TEST(Ibvs, BadDepthFallsBackToTheDefault) {
  IbvsInput in;
  in.x = 0.1;
  in.y = 0.0;
  in.depth = -1;
  in.J_C.bottomRows<3>() = Matrix3d::Identity();
  in.J_C(0, 1) = 0.1;  // some lever arm
  IbvsOptions options;
  const IbvsOutput a = ComputeIbvs(in, options);
  in.depth = options.default_depth;
  const IbvsOutput b = ComputeIbvs(in, options);
  ASSERT_TRUE(a.ok);
  EXPECT_TRUE(a.joint_rates.isApprox(b.joint_rates));
}

TEST(Ibvs, WristServoIntegratesAndClampsTargets) {
  WristServo servo;
  servo.Reset(Vector3d(0, 2.0, 0));
  IbvsInput in;
  in.x = 0.3;
  in.J_C.bottomRows<3>() = Matrix3d::Identity();
  const Vector3d lower(-10, -2.09, -10), upper(10, 2.09, 10);
  for (int k = 0; k < 1000; ++k) servo.Step(in, Vector3d(0, 2.0, 0), lower, upper, 1e-3);
  EXPECT_TRUE(servo.last().ok);
  // The target never leads the (stuck) joints by more than max_target_lead, nor leaves limits.
  EXPECT_LE((servo.q_target() - Vector3d(0, 2.0, 0)).cwiseAbs().maxCoeff(),
            servo.options().max_target_lead + 1e-12);
  EXPECT_LE(servo.q_target()[1], 2.09);
  servo.Hold();
  EXPECT_TRUE(servo.qd_target().isZero());
}

// The base-motion twist of the camera: pure yaw moves the camera sideways by w x p_BC.
TEST(Ibvs, CameraTwistFromBaseYaw) {
  Isometry3d X_BC = Isometry3d::Identity();
  X_BC.translation() = Vector3d(1.0, 0, 0);
  const Vector6d t =
      CameraTwistFromBase(Isometry3d::Identity(), Vector3d::Zero(), Vector3d(0, 0, 0.5), X_BC);
  EXPECT_NEAR(t[1], 0.5, 1e-12);
  EXPECT_NEAR(t[5], 0.5, 1e-12);
  EXPECT_NEAR(t[0], 0.0, 1e-12);
}

}  // namespace
}  // namespace quadsag::servoing
