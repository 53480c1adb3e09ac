// The joint-space units on the arm model: a posture is driven to and reported reached, the hold
// keeps the joints where they were.
#include "quadsag/arm_control/joint_units.hpp"

#include "unit_sim.hpp"

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
using JointUnitsTest = testing::UnitSim;

TEST_F(JointUnitsTest, HomePostureDrivesAllJointsThereAndReportsReached) {
  ArmVector q = config_.home_q;
  q[0] += 0.3;
  q[5] -= 0.2;
  Measure(q, ArmVector::Zero());
  PostureUnit home(Cmd::ARM_HOME_POSTURE, config_.home_q);
  Begin(home, true, true);
  EXPECT_EQ(home.CheckReached(Context(), true), 0);
  int reached_at = -1;
  for (int i = 0; i < 3000 && reached_at < 0; ++i) {
    Tick(home, true, true);
    if (home.CheckReached(Context(), true) == Cmd::ARM_HOME_POSTURE) reached_at = i;
  }
  ASSERT_GT(reached_at, 0);
  EXPECT_LT(reached_at, 3000);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(q_[i], config_.home_q[i], config_.joint_tolerance) << i;
    EXPECT_DOUBLE_EQ(command_.q_des[i], config_.home_q[i]) << i;
    EXPECT_DOUBLE_EQ(command_.kp[i], config_.joint_kp[i]) << i;
  }
}

// Owning joints 1-4 only, completion is judged on them: joints 5-7 elsewhere do not matter.
TEST_F(JointUnitsTest, PostureOwningTheUpperGroupIsReachedOnJoints1To4) {
  PostureUnit near(Cmd::ARM_LOOK_NEAR, config_.near_q);
  Measure(config_.home_q, ArmVector::Zero());  // differs from near_q in joint 6 only
  EXPECT_EQ(near.CheckReached(Context(), false), Cmd::ARM_LOOK_NEAR);
  EXPECT_EQ(near.CheckReached(Context(), true), 0);
}

TEST_F(JointUnitsTest, JointHoldKeepsTheJointsWhereTheyWere) {
  ArmVector q = config_.home_q;
  q[1] += 0.2;
  q[4] += 0.3;
  Measure(q, ArmVector::Zero());
  JointHoldUnit hold;
  Begin(hold, true, true);
  for (int i = 0; i < 1000; ++i) Tick(hold, true, true);
  for (int i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(hold.hold_q()[i], q[i]) << i;
    EXPECT_NEAR(q_[i], q[i], 0.01) << i;
  }
  EXPECT_EQ(hold.Reached(), 0);
}

}  // namespace
}  // namespace quadsag::arm_control
