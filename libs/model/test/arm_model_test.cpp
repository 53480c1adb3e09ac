#include "quadsag/model/arm_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "test_util.hpp"

namespace quadsag::model {
namespace {

class ArmModelTest : public ::testing::Test {
 protected:
  ArmModelTest() : desc_(testing::LoadProjectRobot()), arm_(desc_) {}

  // Random configuration inside the limits (continuous joints in [-pi, pi]).
  ArmVector RandomQ() {
    ArmVector q;
    for (int i = 0; i < kArmDof; ++i) {
      const double lo = std::max(arm_.lower_limits()(i), -M_PI);
      const double hi = std::min(arm_.upper_limits()(i), M_PI);
      q(i) = std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    return q;
  }
  ArmVector RandomVector(double scale) {
    ArmVector v;
    for (int i = 0; i < kArmDof; ++i)
      v(i) = std::uniform_real_distribution<double>(-scale, scale)(rng_);
    return v;
  }

  RobotDescription desc_;
  ArmModel arm_;
  std::mt19937 rng_{42};
};

TEST_F(ArmModelTest, VendorHomePostureGivesReferenceEndEffector) {
  // robot_facts.yaml: home_q -> home_ee_in_base [0.456, 0.002, 0.434] (end_effector frame).
  const Eigen::Vector3d p = arm_.FramePose(arm_.home_q(), ArmFrame::kEndEffector).translation();
  EXPECT_NEAR(p.x(), 0.456, 1e-3);
  EXPECT_NEAR(p.y(), 0.002, 1e-3);
  EXPECT_NEAR(p.z(), 0.434, 1e-3);
}

TEST_F(ArmModelTest, ZeroPoseGivesReferenceEndEffector) {
  // robot_facts.yaml: zero_pose_ee_in_base [0, -0.0249, 1.1874], arm straight up.
  const Eigen::Isometry3d X = arm_.FramePose(ArmVector::Zero(), ArmFrame::kEndEffector);
  EXPECT_NEAR(X.translation().x(), 0.0, 1e-3);
  EXPECT_NEAR(X.translation().y(), -0.0249, 1e-3);
  EXPECT_NEAR(X.translation().z(), 1.1874, 1e-3);
  // EE z points up, out of the flange; the tool centre is 0.12 m further along it.
  EXPECT_NEAR(X.linear().col(2).z(), 1.0, 1e-9);
  const Eigen::Vector3d tcp =
      arm_.FramePose(ArmVector::Zero(), ArmFrame::kToolCentre).translation();
  EXPECT_NEAR((tcp - X.translation() - Eigen::Vector3d(0, 0, 0.12)).norm(), 0.0, 1e-12);
}

TEST_F(ArmModelTest, CameraOpticalFrameLooksAlongTheTool) {
  ArmKinematics kin;
  arm_.ForwardKinematics(arm_.home_q(), &kin);
  const Eigen::Isometry3d X_EC =
      kin.pose(ArmFrame::kEndEffector).inverse() * kin.pose(ArmFrame::kCamera);
  EXPECT_NEAR((X_EC.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-6);  // z forward
  // The tool centre appears below the image centre (positive y in the optical frame) and
  // in front of the camera.
  const Eigen::Vector3d p_C_tcp =
      kin.pose(ArmFrame::kCamera).inverse() * kin.pose(ArmFrame::kToolCentre).translation();
  EXPECT_GT(p_C_tcp.y(), 0.05);
  EXPECT_GT(p_C_tcp.z(), 0.1);
  EXPECT_NEAR(p_C_tcp.x(), 0.0, 1e-6);
}

TEST_F(ArmModelTest, FramesInTrunkAndWorld) {
  ArmKinematics kin;
  arm_.ForwardKinematics(arm_.home_q(), &kin);
  const Eigen::Vector3d p_B = arm_.X_BF(kin, ArmFrame::kEndEffector).translation();
  // Mount [0.40, 0, 0.10] (trunk.yaml), A parallel to B.
  EXPECT_NEAR(
      (p_B - kin.pose(ArmFrame::kEndEffector).translation() - Eigen::Vector3d(0.40, 0, 0.10))
          .norm(),
      0, 1e-12);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translate(Eigen::Vector3d(1, 2, 0.6))
      .rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p_W = arm_.X_WF(kin, ArmFrame::kEndEffector, X_WB).translation();
  EXPECT_NEAR((p_W - Eigen::Vector3d(1 - p_B.y(), 2 + p_B.x(), 0.6 + p_B.z())).norm(), 0, 1e-12);
}

// Central differences of FK: linear part of the position, angular part of the rotation.
ArmJacobian NumericJacobian(const ArmModel& arm, const ArmVector& q, ArmFrame frame) {
  const double h = 1e-6;
  ArmJacobian J;
  for (int i = 0; i < kArmDof; ++i) {
    ArmVector qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    const Eigen::Isometry3d Xp = arm.FramePose(qp, frame), Xm = arm.FramePose(qm, frame);
    J.block<3, 1>(0, i) = (Xp.translation() - Xm.translation()) / (2 * h);
    const Eigen::AngleAxisd aa(Xp.linear() * Xm.linear().transpose());
    J.block<3, 1>(3, i) = aa.angle() * aa.axis() / (2 * h);
  }
  return J;
}

TEST_F(ArmModelTest, JacobiansMatchFiniteDifferences) {
  for (int trial = 0; trial < 5; ++trial) {
    const ArmVector q = RandomQ();
    ArmKinematics kin;
    arm_.ForwardKinematics(q, &kin);
    for (int f = 0; f < kArmFrameCount; ++f) {
      const ArmFrame frame = static_cast<ArmFrame>(f);
      ArmJacobian J;
      arm_.Jacobian(kin, frame, &J);
      const ArmJacobian Jn = NumericJacobian(arm_, q, frame);
      EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-6) << ArmFrameName(frame) << " trial " << trial;
    }
  }
}

TEST_F(ArmModelTest, SubChainJacobiansAreTheRightColumns) {
  const ArmVector q = RandomQ();
  ArmKinematics kin;
  arm_.ForwardKinematics(q, &kin);
  ArmJacobian J_wrist, J_ee;
  arm_.Jacobian(kin, ArmFrame::kWrist, &J_wrist);
  arm_.Jacobian(kin, ArmFrame::kEndEffector, &J_ee);
  const Eigen::Matrix3d Jw = arm_.WristPositionJacobian(kin);
  const Eigen::Vector3d c1 = J_wrist.col(0).head<3>(), c2 = J_wrist.col(1).head<3>(),
                        c3 = J_wrist.col(2).head<3>(), c4 = J_wrist.col(3).head<3>();
  EXPECT_EQ(Jw.col(0), c1);
  EXPECT_EQ(Jw.col(1), c2);
  EXPECT_EQ(Jw.col(2), c4);
  // Joint 3 also moves the wrist, but the decoupled controller holds it.
  EXPECT_GT(c3.norm(), 1e-3);
  // Joints 6 and 7 do not move the wrist point (joint 6 frame origin); joint 5 only by the
  // vendor's 0.175 mm offset of joint 6 from joint 5's axis.
  EXPECT_LT((J_wrist.block<3, 2>(0, 5).norm()), 1e-12);
  EXPECT_LT((J_wrist.block<3, 1>(0, 4).norm()), 2e-4);
  EXPECT_EQ(arm_.WristJointsJacobian(kin), J_ee.rightCols<3>());
}

TEST_F(ArmModelTest, JacobianExpressedInWorldMatchesFiniteDifferences) {
  const ArmVector q = RandomQ();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Matrix3d R_WA = X_WB.linear() * arm_.X_BA().linear();
  ArmKinematics kin;
  arm_.ForwardKinematics(q, &kin);
  ArmJacobian J_A;
  arm_.Jacobian(kin, ArmFrame::kCamera, &J_A);
  const ArmJacobian J_W = ArmModel::Expressed(R_WA, J_A);
  const double h = 1e-6;
  for (int i = 0; i < kArmDof; ++i) {
    ArmVector qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    ArmKinematics kp, km;
    arm_.ForwardKinematics(qp, &kp);
    arm_.ForwardKinematics(qm, &km);
    const Eigen::Vector3d v = (arm_.X_WF(kp, ArmFrame::kCamera, X_WB).translation() -
                               arm_.X_WF(km, ArmFrame::kCamera, X_WB).translation()) /
                              (2 * h);
    EXPECT_LT((v - J_W.block<3, 1>(0, i)).norm(), 1e-6);
  }
}

TEST_F(ArmModelTest, MassMatrixAndBiasReproduceRnea) {
  for (int trial = 0; trial < 10; ++trial) {
    const ArmVector q = RandomQ(), qd = RandomVector(2.0), qdd = RandomVector(5.0);
    const ArmMatrix M = arm_.MassMatrix(q);
    const ArmVector tau = arm_.InverseDynamics(q, qd, qdd);
    EXPECT_LT((M * qdd + arm_.BiasTorque(q, qd) - tau).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<ArmMatrix>(M).eigenvalues().minCoeff(), 0.0);
    // h = c + g.
    EXPECT_LT((arm_.BiasTorque(q, qd) - arm_.CoriolisTorque(q, qd) - arm_.GravityTorque(q))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    // Forward dynamics inverts the RNEA.
    EXPECT_LT((arm_.ForwardDynamics(q, qd, tau) - qdd).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST_F(ArmModelTest, CoriolisIsQuadraticInVelocity) {
  const ArmVector q = RandomQ(), qd = RandomVector(1.0);
  EXPECT_LT((arm_.CoriolisTorque(q, 2 * qd) - 4 * arm_.CoriolisTorque(q, qd)).cwiseAbs().maxCoeff(),
            1e-10);
  EXPECT_LT(arm_.CoriolisTorque(q, ArmVector::Zero()).norm(), 1e-15);
}

// Gravity torque from the outboard masses computed independently: the joint must cancel the
// moment of the weights of every link beyond it about its axis.
ArmVector StaticEquilibriumTorque(const ArmModel& arm, const ArmVector& q) {
  ArmKinematics kin;
  arm.ForwardKinematics(q, &kin);
  ArmVector tau;
  for (int j = 0; j < kArmDof; ++j) {
    const Eigen::Vector3d p_joint = kin.pose(static_cast<ArmFrame>(j)).translation();
    const Eigen::Vector3d z = kin.pose(static_cast<ArmFrame>(j)).linear().col(2);  // axes are z
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int b = j + 1; b <= kArmDof; ++b) {
      const Eigen::Vector3d c = kin.X_AL[b] * arm.link_mass(b).com;
      moment += (c - p_joint).cross(arm.link_mass(b).mass * arm.gravity_A());
    }
    tau(j) = -z.dot(moment);
  }
  return tau;
}

TEST_F(ArmModelTest, GravityTorqueMatchesStaticEquilibrium) {
  for (int trial = 0; trial < 5; ++trial) {
    const ArmVector q = RandomQ();
    EXPECT_LT((arm_.GravityTorque(q) - StaticEquilibriumTorque(arm_, q)).cwiseAbs().maxCoeff(),
              1e-10);
  }
  // Pitched base: gravity given in A.
  arm_.set_gravity_A(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
                     Eigen::Vector3d(0, 0, -9.81));
  const ArmVector q = RandomQ();
  EXPECT_LT((arm_.GravityTorque(q) - StaticEquilibriumTorque(arm_, q)).cwiseAbs().maxCoeff(),
            1e-10);
  // Hand check at the zero pose (arm straight up, upright base): joint 1's axis is vertical,
  // so gravity exerts no torque on it.
  arm_.set_gravity_A(Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NEAR(arm_.GravityTorque(ArmVector::Zero())(0), 0.0, 1e-12);
}

TEST_F(ArmModelTest, GripperAndObjectPayloadOnTheLastLink) {
  // Link masses from arm.yaml (total 8.1879 kg; the reference rounds to 8.19) plus the 0.925 kg
  // gripper.
  EXPECT_NEAR(arm_.total_mass(), 8.1879 + 0.925, 1e-9);
  const ArmVector q = RandomQ();
  const ArmVector g0 = arm_.GravityTorque(q);
  MassProperties object;
  object.mass = 0.5;
  object.com = Eigen::Vector3d(0, 0, 0.12);  // at the tool centre
  object.inertia = 1e-4 * Eigen::Matrix3d::Identity();
  arm_.SetObjectPayload(object);
  EXPECT_NEAR(arm_.total_mass(), 8.1879 + 0.925 + 0.5, 1e-9);
  // The extra torque equals that of a 0.5 kg point weight at the tool centre.
  ArmKinematics kin;
  arm_.ForwardKinematics(q, &kin);
  const Eigen::Vector3d p_tcp = kin.pose(ArmFrame::kToolCentre).translation();
  const ArmVector extra = arm_.GravityTorque(q) - g0;
  for (int j = 0; j < kArmDof; ++j) {
    const Eigen::Isometry3d& X = kin.pose(static_cast<ArmFrame>(j));
    const double expected =
        -X.linear().col(2).dot((p_tcp - X.translation()).cross(0.5 * arm_.gravity_A()));
    EXPECT_NEAR(extra(j), expected, 1e-10) << j;
  }
  arm_.SetObjectPayload(MassProperties{});
  EXPECT_LT((arm_.GravityTorque(q) - g0).norm(), 1e-12);
}

TEST_F(ArmModelTest, TorqueFreeArmConservesEnergy) {
  // RK4 at 0.1 ms for 5 s, gravity on, no joint limits or friction in the model.
  ArmVector q = arm_.home_q(), qd = ArmVector::Constant(0.5);
  const ArmVector tau = ArmVector::Zero();
  auto energy = [&](const ArmVector& qq, const ArmVector& vv) {
    return arm_.KineticEnergy(qq, vv) + arm_.PotentialEnergy(qq);
  };
  const double e0 = energy(q, qd);
  const double dt = 1e-4;
  double max_drift = 0, max_kinetic = 0;
  for (int step = 0; step < 50000; ++step) {
    const ArmVector k1v = arm_.ForwardDynamics(q, qd, tau), k1q = qd;
    const ArmVector k2v = arm_.ForwardDynamics(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v, tau),
                    k2q = qd + 0.5 * dt * k1v;
    const ArmVector k3v = arm_.ForwardDynamics(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v, tau),
                    k3q = qd + 0.5 * dt * k2v;
    const ArmVector k4v = arm_.ForwardDynamics(q + dt * k3q, qd + dt * k3v, tau),
                    k4q = qd + dt * k3v;
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step % 100 == 0) {
      max_drift = std::max(max_drift, std::abs(energy(q, qd) - e0));
      max_kinetic = std::max(max_kinetic, arm_.KineticEnergy(q, qd));
    }
  }
  // The arm falls and swings: kinetic energy is large, so the bound is meaningful.
  EXPECT_GT(max_kinetic, 5.0);
  EXPECT_LT(max_drift, 1e-3 * std::abs(e0)) << "e0 " << e0;
  EXPECT_LT(max_drift, 1e-3 * max_kinetic);
}

TEST_F(ArmModelTest, PoseIkReachesPosesFromRandomConfigurations) {
  int converged = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const ArmVector q_goal = RandomQ();
    IkTarget target;
    target.frame = ArmFrame::kToolCentre;
    target.X_AF = arm_.FramePose(q_goal, ArmFrame::kToolCentre);
    // Seed near the goal (what a controller tracking a moving target does).
    const ArmVector seed = arm_.ClampToLimits(q_goal + RandomVector(0.3));
    const IkResult r = arm_.SolveIk(target, seed);
    ASSERT_TRUE((r.q.array() >= arm_.lower_limits().array()).all());
    ASSERT_TRUE((r.q.array() <= arm_.upper_limits().array()).all());
    if (!r.converged) continue;
    ++converged;
    const Eigen::Isometry3d X = arm_.FramePose(r.q, ArmFrame::kToolCentre);
    EXPECT_LT((X.translation() - target.X_AF.translation()).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(X.linear() * target.X_AF.linear().transpose()).angle(), 1e-3);
    EXPECT_NEAR(r.position_error, (X.translation() - target.X_AF.translation()).norm(), 1e-12);
  }
  EXPECT_GE(converged, 18);
}

TEST_F(ArmModelTest, PositionIkFromHome) {
  IkTarget target;
  target.frame = ArmFrame::kEndEffector;
  target.kind = IkTarget::Kind::kPosition;
  target.X_AF.translation() = Eigen::Vector3d(0.5, 0.2, 0.3);
  const IkResult r = arm_.SolveIk(target, arm_.home_q());
  ASSERT_TRUE(r.converged) << IkStatusName(r.status) << " " << r.position_error;
  EXPECT_LT(
      (arm_.FramePose(r.q, ArmFrame::kEndEffector).translation() - Eigen::Vector3d(0.5, 0.2, 0.3))
          .norm(),
      1e-4);
  EXPECT_EQ(r.orientation_error, 0.0);
}

TEST_F(ArmModelTest, SubChainIkMovesOnlyTheMaskedJoints) {
  ArmVector q_goal = arm_.home_q();
  q_goal(0) += 0.3;
  q_goal(1) -= 0.2;
  q_goal(3) += 0.25;
  IkTarget target;
  target.frame = ArmFrame::kWrist;
  target.kind = IkTarget::Kind::kPosition;
  target.joints = kWristPlacementJoints;
  target.X_AF.translation() = arm_.FramePose(q_goal, ArmFrame::kWrist).translation();
  const IkResult r = arm_.SolveIk(target, arm_.home_q());
  ASSERT_TRUE(r.converged) << IkStatusName(r.status);
  for (int i : {2, 4, 5, 6}) EXPECT_EQ(r.q(i), arm_.home_q()(i)) << i;
}

TEST_F(ArmModelTest, IkHonoursJointLimitsAndReportsUnreachable) {
  // A wrist position that needs joint 4 folded to 2.9 rad (limit 2.57): out of reach for the
  // sub-chain 1, 2, 4 (joint 3 held), which must say so and stay inside the limits.
  ArmVector q_goal = arm_.home_q();
  q_goal(3) = 2.9;
  IkTarget target;
  target.frame = ArmFrame::kWrist;
  target.kind = IkTarget::Kind::kPosition;
  target.joints = kWristPlacementJoints;
  target.X_AF.translation() = arm_.FramePose(q_goal, ArmFrame::kWrist).translation();
  const IkResult r = arm_.SolveIk(target, arm_.home_q());
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_GT(r.position_error, 1e-3);
  // Pressed against a limit (either elbow side folds the same way): the closest it can get.
  EXPECT_LE(std::abs(r.q(3)), 2.57);
  EXPECT_GE(std::abs(r.q(3)), 2.57 - 1e-6);
  EXPECT_LE(r.q(1), 2.24);

  // Far outside the workspace (reach ~1.2 m).
  target.joints = kAllJoints;
  target.X_AF.translation() = Eigen::Vector3d(2.0, 0, 0.5);
  const IkResult far = arm_.SolveIk(target, arm_.home_q());
  EXPECT_EQ(far.status, IkStatus::kUnreachable);
  EXPECT_GT(far.position_error, 0.7);
}

TEST_F(ArmModelTest, IkRejectsInvalidInput) {
  IkTarget target;
  target.X_AF.translation() = Eigen::Vector3d(NAN, 0, 0);
  EXPECT_EQ(arm_.SolveIk(target, arm_.home_q()).status, IkStatus::kInvalidInput);
  target.X_AF.translation() = Eigen::Vector3d(0.4, 0, 0.4);
  target.joints = 0;
  EXPECT_EQ(arm_.SolveIk(target, arm_.home_q()).status, IkStatus::kInvalidInput);
  IkOptions bad;
  bad.max_iterations = 0;
  target.joints = kAllJoints;
  EXPECT_EQ(arm_.SolveIk(target, arm_.home_q(), bad).status, IkStatus::kInvalidInput);
}

}  // namespace
}  // namespace quadsag::model
