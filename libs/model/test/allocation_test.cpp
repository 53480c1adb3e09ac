// A control tick (FK, Jacobians, RNEA, mass matrix, IK, leg kinematics) must not touch the
// heap. This binary replaces the global operator new to count allocations.
// GCC cannot see that these replacements pair malloc with free on purpose.

#include <gtest/gtest.h>

#include "quadsag/testing/allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "quadsag/model/robot_model.hpp"
#include "test_util.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::model {
namespace {

TEST(Allocation, CounterSeesHeapUse) {
  // The test must be able to fail: a plain allocation is counted.
  const long before = quadsag::testing::AllocationCount();
  // Through a volatile pointer, so the compiler cannot elide the allocation.
  static std::vector<double>* volatile sink = nullptr;
  sink = new std::vector<double>(100);
  delete sink;
  EXPECT_GE(quadsag::testing::AllocationCount() - before, 2);
}

TEST(Allocation, ControlTickDoesNotAllocate) {
  const RobotDescription desc = testing::LoadProjectRobot();
  RobotModel robot(desc);
  const ArmModel& arm = robot.arm();
  ArmKinematics kin;
  ArmJacobian J;
  ArmVector q = arm.home_q(), qd = ArmVector::Constant(0.3), qdd = ArmVector::Constant(0.1);
  IkTarget target;
  target.X_AF = arm.FramePose(q, ArmFrame::kToolCentre);
  target.X_AF.translation() += Eigen::Vector3d(0.02, -0.01, 0.03);
  LegJointVector q_legs = robot.home_leg_q();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  double sink = 0;

  const long before = quadsag::testing::AllocationCount();
  for (int tick = 0; tick < 100; ++tick) {
    q(0) += 1e-3;
    arm.ForwardKinematics(q, &kin);
    arm.Jacobian(kin, ArmFrame::kCamera, &J);
    sink += J(0, 0);
    sink += arm.WristPositionJacobian(kin)(0, 0) + arm.WristJointsJacobian(kin)(0, 0);
    sink += arm.X_WF(kin, ArmFrame::kEndEffector, X_WB).translation().x();
    sink += arm.InverseDynamics(q, qd, qdd)(0) + arm.BiasTorque(q, qd)(1) +
            arm.GravityTorque(q)(2) + arm.CoriolisTorque(q, qd)(3);
    sink += arm.MassMatrix(q)(0, 0) + arm.ForwardDynamics(q, qd, qdd)(0);
    sink += arm.SolveIk(target, q).q(0);
    for (int i = 0; i < kLegCount; ++i) {
      const LegModel& leg = robot.leg(static_cast<LegId>(i));
      const Eigen::Vector3d p = leg.FootPosition(q_legs.segment<3>(3 * i));
      sink += leg.InverseKinematics(p).q(0) + leg.FootJacobian(q_legs.segment<3>(3 * i))(0, 0);
    }
    sink += robot.FootPositionsInWorld(X_WB, q_legs)[0].x();
    sink += robot.CenterOfMass(q_legs, q).x();
  }
  const long allocations = quadsag::testing::AllocationCount() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace quadsag::model
