// The trunk controller on the real ODE simulator: standing, trotting, walking, turning,
// pitching, pushes and the safe behaviours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim_harness.hpp"

namespace quadsag::locomotion::testing {
namespace {

TEST(LocomotionSim, StandsWhileTheArmSweeps) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(1.0);
  const double start_height = h.p_WB().z();
  const model::FootPositions feet0 = h.FeetInWorld();
  const model::ArmVector home = h.world().model().arm().home_q();
  double min_h = 1e9, max_h = -1e9, max_slip = 0;
  h.Run(30.0, [&](double t) {
    h.arm_q_des()[0] = home[0] + 0.8 * std::sin(2 * M_PI * 0.25 * (t - 1.0));
    const double z = h.state().p_WB[2];
    min_h = std::min(min_h, z);
    max_h = std::max(max_h, z);
    if (std::lround(t * 1000) % 100 == 0) {
      const model::FootPositions feet = h.FeetInWorld();
      for (int f = 0; f < 4; ++f) max_slip = std::max(max_slip, (feet[f] - feet0[f]).norm());
    }
  });
  std::printf("stand: height %.4f..%.4f (start %.4f), max foot slip %.4f m\n", min_h, max_h,
              start_height, max_slip);
  EXPECT_GT(min_h, start_height - 0.03);
  EXPECT_LT(max_h, start_height + 0.03);
  EXPECT_LT(max_slip, 0.02);
  EXPECT_FALSE(h.fallen());
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStand);
}

base_command_t Trot(double vx = 0, double wz = 0) {
  base_command_t c{};
  c.gait = base_command_t::GAIT_TROT;
  c.v_B[0] = vx;
  c.w_B[2] = wz;
  return c;
}

TEST(LocomotionSim, TrotsInPlaceForAMinute) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  const Eigen::Vector3d start = h.p_WB();
  h.command() = Trot();
  double max_drift = 0, min_h = 1e9, max_tilt = 0, max_foot_lift = 0;
  bool fell = false;
  h.Run(60.0, [&](double t) {
    if (std::lround(t * 1000) % 20 == 0) {
      for (const Eigen::Vector3d& p : h.FeetInWorld())
        max_foot_lift = std::max(max_foot_lift, p.z());
    }
    Eigen::Vector3d d = h.p_WB() - start;
    d.z() = 0;
    max_drift = std::max(max_drift, d.norm());
    min_h = std::min(min_h, h.state().p_WB[2]);
    fell = fell || h.fallen();
  });
  max_tilt = std::max(std::abs(h.roll()), std::abs(h.pitch()));
  std::printf(
      "trot in place: max drift %.3f m, min height %.3f m, final tilt %.3f rad, "
      "highest foot centre %.3f m\n",
      max_drift, min_h, max_tilt, max_foot_lift);
  EXPECT_GT(max_foot_lift, 0.07);  // the feet really swing
  EXPECT_FALSE(fell);
  EXPECT_LT(max_drift, 0.2);
  EXPECT_TRUE(h.controller().status().trotting);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kTrot);
}

TEST(LocomotionSim, WalksForwardOnCommand) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.command() = Trot();
  h.Run(1.0);
  const Eigen::Vector3d start = h.p_WB();
  const double yaw0 = h.yaw();
  h.command() = Trot(0.3);
  h.Run(5.0);
  const Eigen::Vector3d travelled = h.p_WB() - start;
  const double heading_drift = std::abs(std::remainder(h.yaw() - yaw0, 2 * M_PI));
  std::printf("walk: travelled %.3f m (x %.3f, y %.3f) in 5 s at 0.3 m/s, heading drift %.2f deg\n",
              travelled.head<2>().norm(), travelled.x(), travelled.y(), heading_drift * 180 / M_PI);
  EXPECT_NEAR(travelled.head<2>().norm(), 1.5, 0.15);
  EXPECT_LT(heading_drift, 3.0 * M_PI / 180);
  EXPECT_FALSE(h.fallen());
}

TEST(LocomotionSim, RotatesByPiOnTheSpot) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  const double yaw0 = h.yaw();
  double turned = 0, last_yaw = yaw0;
  bool done = false;
  h.command() = Trot(0, 0.5);
  h.Run(12.0, [&](double) {
    const double y = h.yaw();
    turned += std::remainder(y - last_yaw, 2 * M_PI);
    last_yaw = y;
    if (!done && turned >= M_PI) {
      done = true;
      h.command() = base_command_t{};  // stand
    }
  });
  EXPECT_TRUE(done);
  h.Run(2.0, [&](double) {
    const double y = h.yaw();
    turned += std::remainder(y - last_yaw, 2 * M_PI);
    last_yaw = y;
  });
  std::printf("rotate: turned %.4f rad, error %.2f deg\n", turned,
              std::abs(turned - M_PI) * 180 / M_PI);
  EXPECT_LT(std::abs(turned - M_PI), 5.0 * M_PI / 180);
  EXPECT_FALSE(h.controller().status().trotting);
  EXPECT_FALSE(h.fallen());
}

TEST(LocomotionSim, PitchesAndChangesHeightWhileStanding) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  h.command().pitch = 0.2;
  h.Run(3.0);
  std::printf("pitch: %.4f rad for 0.2 (error %.4f)\n", h.pitch(), std::abs(h.pitch() - 0.2));
  EXPECT_NEAR(h.pitch(), 0.2, 0.02);
  h.command().pitch = -0.2;
  h.Run(3.0);
  std::printf("pitch: %.4f rad for -0.2\n", h.pitch());
  EXPECT_NEAR(h.pitch(), -0.2, 0.02);
  h.command().pitch = 0;
  h.command().body_height = 0.52;
  h.Run(3.0);
  std::printf("height: %.4f m for 0.52\n", h.p_WB().z());
  EXPECT_NEAR(h.p_WB().z(), 0.52, 0.02);
  EXPECT_NEAR(h.pitch(), 0.0, 0.02);
  EXPECT_FALSE(h.fallen());
}

TEST(LocomotionSim, LateralPushWhileTrottingDoesNotMakeItFall) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.command() = Trot();
  h.Run(2.0);
  std::string error;
  ASSERT_TRUE(h.world().ApplyForce("trunk", Eigen::Vector3d(0, 100, 0), 1.0, &error)) << error;
  bool fell = false;
  double max_y = 0;
  h.Run(4.0, [&](double) {
    fell = fell || h.fallen();
    max_y = std::max(max_y, h.p_WB().y());
  });
  EXPECT_GT(max_y, 0.02);  // the push did move it
  std::printf("push: pushed up to y %.3f m, back to y %.3f m, mode %s\n", max_y, h.p_WB().y(),
              ControllerModeName(h.controller().status().mode));
  EXPECT_FALSE(fell);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kTrot);
}

TEST(LocomotionSim, StaleCommandHoldsAStand) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.command() = Trot(0.2);
  h.Run(2.0);
  h.freeze_command = true;  // the commander stops: its utime no longer advances
  h.Run(0.2);
  EXPECT_TRUE(h.controller().status().command_stale);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStaleHold);
  const double height = h.p_WB().z();
  h.Run(2.0);
  const Eigen::Vector3d p_hold = h.p_WB();
  h.Run(1.0);
  std::printf("stale command: height %.3f -> %.3f, moved %.4f m in the last second\n", height,
              h.p_WB().z(), (h.p_WB() - p_hold).norm());
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStaleHold);
  EXPECT_FALSE(h.controller().status().trotting);  // stopped at a touch-down, stands
  EXPECT_NEAR(h.p_WB().z(), height, 0.03);
  EXPECT_LT((h.p_WB() - p_hold).norm(), 0.03);
  EXPECT_FALSE(h.fallen());
  // Fresh commands again: back to the commanded gait.
  h.freeze_command = false;
  h.Run(0.5);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kTrot);
}

TEST(LocomotionSim, StaleStateHoldsAStand) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  h.freeze_state = true;  // the controller keeps seeing an old state while time goes on
  h.Run(0.2);
  EXPECT_TRUE(h.controller().status().state_stale);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStaleHold);
  h.freeze_state = false;
  h.Run(1.0);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStand);
  EXPECT_FALSE(h.fallen());
}

TEST(LocomotionSim, FallGivesDampingAndIsReported) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  Eigen::Isometry3d X_WB = h.world().X_WB();
  X_WB.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitX()).toRotationMatrix();
  h.world().SetRobotConfiguration(X_WB, h.world().model().home_leg_q(),
                                  h.world().model().arm().home_q(), 0.0);
  h.Run(0.1);
  const TrunkControllerStatus& status = h.controller().status();
  EXPECT_TRUE(status.fallen);
  EXPECT_EQ(status.mode, ControllerMode::kFallen);
  const leg_command_t& cmd = h.last_leg_command();
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(cmd.kp[i], 0.0) << i;
    EXPECT_GT(cmd.kd[i], 0.0) << i;
    EXPECT_EQ(cmd.tau_ff[i], 0.0) << i;
  }
  h.Run(2.0);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kFallen);  // latched
}

TEST(LocomotionSim, HugePushIsDetectedAsAFall) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  std::string error;
  ASSERT_TRUE(h.world().ApplyForce("trunk", Eigen::Vector3d(0, 3000, 0), 0.3, &error)) << error;
  h.Run(2.0);
  EXPECT_TRUE(h.controller().status().fallen);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kFallen);
  EXPECT_EQ(h.last_leg_command().kp[0], 0.0);
}

TEST(LocomotionSim, DampCommandGivesDamping) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  h.command().gait = base_command_t::GAIT_DAMP;
  h.Run(0.1);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kDampCommanded);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(h.last_leg_command().kp[i], 0.0) << i;
    EXPECT_EQ(h.last_leg_command().tau_ff[i], 0.0) << i;
  }
}

}  // namespace
}  // namespace quadsag::locomotion::testing
