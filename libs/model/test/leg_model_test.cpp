#include "quadsag/model/leg_model.hpp"

#include <gtest/gtest.h>

#include "quadsag/model/robot_model.hpp"
#include "test_util.hpp"

namespace quadsag::model {
namespace {

class LegModelTest : public ::testing::Test {
 protected:
  LegModelTest() : desc_(testing::LoadProjectRobot()), robot_(desc_) {}
  RobotDescription desc_;
  RobotModel robot_;
};

TEST_F(LegModelTest, HomePostureGivesReferenceFeet) {
  // robot_facts.yaml: home feet at (+-0.367, +-0.323, -0.574) in the trunk frame.
  for (int i = 0; i < kLegCount; ++i) {
    const LegModel& leg = robot_.leg(static_cast<LegId>(i));
    const Eigen::Vector3d p = leg.FootPosition(leg.home_q());
    const double sx = i < 2 ? 1.0 : -1.0, sy = i % 2 == 0 ? 1.0 : -1.0;
    EXPECT_NEAR(p.x(), sx * 0.367, 1e-3) << LegName(leg.id());
    EXPECT_NEAR(p.y(), sy * 0.323, 1e-3) << LegName(leg.id());
    EXPECT_NEAR(p.z(), -0.574, 1e-3) << LegName(leg.id());
  }
}

TEST_F(LegModelTest, ZeroPostureIsAStraightLegUnderTheHip) {
  const LegModel& leg = robot_.leg(LegId::kRF);
  const Eigen::Vector3d p = leg.FootPosition(Eigen::Vector3d::Zero());
  EXPECT_NEAR((p - Eigen::Vector3d(0.3735, -0.207, -(0.08 + 0.35 + 0.341))).norm(), 0, 1e-12);
}

TEST_F(LegModelTest, FootJacobianMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (int i = 0; i < kLegCount; ++i) {
    const LegModel& leg = robot_.leg(static_cast<LegId>(i));
    for (const Eigen::Vector3d& q : {leg.home_q(), Eigen::Vector3d(0.1, 0.3, leg.home_q()(2) * 0.5),
                                     Eigen::Vector3d(-0.9, -0.4, leg.home_q()(2) * 1.4)}) {
      Eigen::Matrix3d Jn;
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector3d qp = q, qm = q;
        qp(j) += h;
        qm(j) -= h;
        Jn.col(j) = (leg.FootPosition(qp) - leg.FootPosition(qm)) / (2 * h);
      }
      EXPECT_LT((leg.FootJacobian(q) - Jn).cwiseAbs().maxCoeff(), 1e-6) << LegName(leg.id());
    }
  }
}

TEST_F(LegModelTest, IkRoundTripsFkOverTheWorkspace) {
  const int n = 11;
  for (int i = 0; i < kLegCount; ++i) {
    const LegModel& leg = robot_.leg(static_cast<LegId>(i));
    const Eigen::Vector3d lo = leg.lower_limits(), hi = leg.upper_limits();
    int checked = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c) {
          const Eigen::Vector3d q = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(a, b, c) / (n - 1));
          const Eigen::Vector3d p = leg.FootPosition(q);
          const LegIkResult r = leg.InverseKinematics(p);
          ASSERT_EQ(r.status, LegIkStatus::kOk) << LegName(leg.id()) << " q " << q.transpose();
          EXPECT_LT((leg.FootPosition(r.q) - p).norm(), 1e-9);
          EXPECT_TRUE(leg.WithinLimits(r.q));
          // Inside the limits the solution is unique (knee side and HAA branch fixed), except
          // where the foot lies on the HAA axis and the HAA angle is undefined.
          const Eigen::Vector3d p_hip = p - desc_.legs.legs[i].haa_position;
          if (std::hypot(p_hip.y(), p_hip.z()) > 1e-3) {
            EXPECT_LT((r.q - q).norm(), 1e-7) << LegName(leg.id()) << " q " << q.transpose();
          }
          ++checked;
        }
    EXPECT_EQ(checked, n * n * n);
  }
}

TEST_F(LegModelTest, IkReportsOutOfReachAndLimits) {
  const LegModel& leg = robot_.leg(LegId::kLF);
  // 1 m below the hip: the leg is 0.771 m long.
  EXPECT_EQ(leg.InverseKinematics(Eigen::Vector3d(0.3735, 0.207, -1.0)).status,
            LegIkStatus::kOutOfReach);
  // Reachable only with the HAA at 1.2 rad (limit 0.436): both HAA branches are outside.
  const Eigen::Vector3d p = leg.FootPosition(Eigen::Vector3d(1.2, 0.75, -1.5));
  EXPECT_EQ(leg.InverseKinematics(p).status, LegIkStatus::kOutsideLimits);
  EXPECT_EQ(leg.InverseKinematics(Eigen::Vector3d(NAN, 0, 0)).status, LegIkStatus::kInvalidInput);
}

TEST_F(LegModelTest, FeetInWorldForAFloatingBase) {
  // Standing at the nominal height, the feet touch the ground: centre one foot radius up.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, desc_.trunk.nominal_height);
  const FootPositions feet = robot_.FootPositionsInWorld(X_WB, robot_.home_leg_q());
  for (const auto& f : feet) EXPECT_NEAR(f.z(), desc_.legs.foot_radius, 1e-3);
  // Rotated and moved base.
  X_WB.translate(Eigen::Vector3d(1, -2, 0))
      .rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.1, 1).normalized()));
  const FootPositions moved = robot_.FootPositionsInWorld(X_WB, robot_.home_leg_q());
  for (int i = 0; i < kLegCount; ++i) {
    const LegModel& leg = robot_.leg(static_cast<LegId>(i));
    EXPECT_LT((moved[i] - X_WB * leg.FootPosition(leg.home_q())).norm(), 1e-12);
  }
}

TEST_F(LegModelTest, TotalMassAndCentreOfMass) {
  // Trunk 58.96 + 4 x (2.93 + 2.638 + 0.881) (the reference's 84.76 kg) + arm 8.1879 + gripper.
  EXPECT_NEAR(robot_.total_mass(), 58.96 + 4 * (2.93 + 2.638 + 0.881) + 8.1879 + 0.925, 1e-9);
  // At zero leg angles the link frames are parallel to B, so the CoM is hand-computable.
  const LegJointVector q_legs = LegJointVector::Zero();
  const ArmVector q_arm = ArmVector::Zero();
  Eigen::Vector3d moment = 58.96 * Eigen::Vector3d(0.01, 0, 0.00358);
  for (const auto& leg : desc_.legs.legs) {
    moment += leg.hip.inertial.mass * (leg.haa_position + leg.hip.inertial.com);
    moment += leg.upper.inertial.mass *
              (leg.haa_position + Eigen::Vector3d(0, 0, -0.08) + leg.upper.inertial.com);
    moment += leg.lower.inertial.mass *
              (leg.haa_position + Eigen::Vector3d(0, 0, -0.08 - 0.35) + leg.lower.inertial.com);
  }
  ArmKinematics kin;
  robot_.arm().ForwardKinematics(q_arm, &kin);
  for (int b = 0; b <= kArmDof; ++b)
    moment += robot_.arm().link_mass(b).mass *
              (Eigen::Vector3d(0.40, 0, 0.10) + kin.X_AL[b] * robot_.arm().link_mass(b).com);
  const Eigen::Vector3d expected = moment / robot_.total_mass();
  EXPECT_LT((robot_.CenterOfMass(q_legs, q_arm) - expected).norm(), 1e-12);
  // Moving the arm forward and down moves the CoM forward.
  EXPECT_GT(robot_.CenterOfMass(q_legs, robot_.arm().home_q()).x(), expected.x() + 0.01);
}

}  // namespace
}  // namespace quadsag::model
