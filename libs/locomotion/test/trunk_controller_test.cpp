#include "quadsag/locomotion/trunk_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "controller_fixture.hpp"

namespace quadsag::locomotion::testing {
namespace {

class TrunkControllerTest : public ::testing::Test {
 protected:
  TrunkControllerTest() : desc_(LoadRobot()), config_(LoadConfig()), controller_(desc_, config_) {}
  robot_state_t State(int64_t utime) const {
    return HomeState(controller_.model(), utime, desc_.trunk.nominal_height);
  }
  static void ExpectFinite(const leg_command_t& c) {
    for (int i = 0; i < 12; ++i) {
      EXPECT_TRUE(std::isfinite(c.tau_ff[i]) && std::isfinite(c.q_des[i]) &&
                  std::isfinite(c.qd_des[i]) && std::isfinite(c.kp[i]) && std::isfinite(c.kd[i]))
          << i;
      EXPECT_GE(c.kp[i], 0.0);
      EXPECT_GE(c.kd[i], 0.0);
    }
  }
  static void ExpectDamping(const leg_command_t& c) {
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(c.kp[i], 0.0) << i;
      EXPECT_GT(c.kd[i], 0.0) << i;
      EXPECT_EQ(c.tau_ff[i], 0.0) << i;
      EXPECT_TRUE(std::isfinite(c.q_des[i]));
    }
  }
  model::RobotDescription desc_;
  TrunkControllerConfig config_;
  TrunkController controller_;
};

TEST_F(TrunkControllerTest, ConfigLoadsAndValidates) {
  TrunkControllerConfig config;
  std::string error;
  ASSERT_TRUE(LoadTrunkControllerConfig(
      QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml", &config, &error))
      << error;
  EXPECT_TRUE(config.IsValid(&error)) << error;
  config.qp.min_normal_force = 2000;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("min_normal_force"), std::string::npos) << error;
  EXPECT_FALSE(LoadTrunkControllerConfig("/nonexistent.yaml", &config, &error));
  EXPECT_FALSE(config::LoadYamlString("rate_hz: 250\n", "bad.yaml", &config, &error));
}

TEST_F(TrunkControllerTest, StandingCarriesTheWholeRobot) {
  leg_command_t cmd{};
  for (int k = 0; k < 10; ++k) {
    cmd =
        controller_.Step(State(4000 * k), Command(base_command_t::GAIT_STAND, 4000 * k), 4000 * k);
  }
  EXPECT_EQ(cmd.utime, 36000);
  ExpectFinite(cmd);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStand);
  double fz = 0;
  for (const Eigen::Vector3d& f : controller_.grf().f_W) fz += f.z();
  // Weight plus the small height correction (the fixture's feet sit on z = 0 exactly).
  EXPECT_NEAR(fz, controller_.model().total_mass() * 9.81, 15.0);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(cmd.kp[i], config_.legs.stance_kp);
}

TEST_F(TrunkControllerTest, TrotSwingsDiagonalPairsWithStiffGains) {
  bool saw_swing_pair_b = false, saw_swing_pair_a = false;
  for (int k = 0; k < 150; ++k) {
    const leg_command_t cmd =
        controller_.Step(State(4000 * k), Command(base_command_t::GAIT_TROT, 4000 * k), 4000 * k);
    ExpectFinite(cmd);
    if (cmd.kp[3] == config_.legs.swing_kp) {  // RF swinging
      saw_swing_pair_b = true;
      EXPECT_EQ(cmd.kp[6], config_.legs.swing_kp);   // LH with it
      EXPECT_EQ(cmd.kp[0], config_.legs.stance_kp);  // LF stands
    }
    if (cmd.kp[0] == config_.legs.swing_kp) saw_swing_pair_a = true;
  }
  EXPECT_TRUE(saw_swing_pair_a);
  EXPECT_TRUE(saw_swing_pair_b);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kTrot);
}

TEST_F(TrunkControllerTest, IsDeterministic) {
  TrunkController other(desc_, config_);
  for (int k = 0; k < 100; ++k) {
    robot_state_t s = State(4000 * k);
    s.p_WB[0] = 0.001 * k;
    s.v_WB_W[0] = 0.1;
    base_command_t c = Command(base_command_t::GAIT_TROT, 4000 * k);
    c.v_B[0] = 0.3;
    const leg_command_t a = controller_.Step(s, c, s.utime);
    const leg_command_t b = other.Step(s, c, s.utime);
    ASSERT_EQ(std::memcmp(&a, &b, sizeof(a)), 0) << k;
  }
}

TEST_F(TrunkControllerTest, NanStateGivesDampingAndIsCounted) {
  controller_.Step(State(0), Command(base_command_t::GAIT_STAND, 0), 0);
  robot_state_t s = State(4000);
  s.leg_q[4] = std::nan("");
  const leg_command_t cmd = controller_.Step(s, Command(base_command_t::GAIT_STAND, 4000), 4000);
  ExpectDamping(cmd);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kInvalidInput);
  EXPECT_EQ(controller_.status().invalid_inputs, 1);
  s = State(8000);
  s.quat_WB[0] = 0;  // not a rotation
  ExpectDamping(controller_.Step(s, Command(base_command_t::GAIT_STAND, 8000), 8000));
  // A good state again: standing again.
  ExpectFinite(controller_.Step(State(12000), Command(base_command_t::GAIT_STAND, 12000), 12000));
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStand);
}

TEST_F(TrunkControllerTest, NanCommandIsTreatedAsStale) {
  base_command_t c = Command(base_command_t::GAIT_TROT, 0);
  c.v_B[0] = std::nan("");
  const leg_command_t cmd = controller_.Step(State(0), c, 0);
  ExpectFinite(cmd);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStaleHold);
  EXPECT_FALSE(controller_.status().trotting);
  c = Command(7, 0);  // unknown gait
  controller_.Step(State(4000), c, 4000);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStaleHold);
}

TEST_F(TrunkControllerTest, StaleCommandOrStateHoldsAStand) {
  for (int k = 0; k < 5; ++k) {
    controller_.Step(State(4000 * k), Command(base_command_t::GAIT_TROT, 4000 * k), 4000 * k);
  }
  EXPECT_EQ(controller_.status().mode, ControllerMode::kTrot);
  // Command stamped 52 ms before the state.
  controller_.Step(State(72000), Command(base_command_t::GAIT_TROT, 20000), 72000);
  EXPECT_TRUE(controller_.status().command_stale);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStaleHold);
  // Within the timeout: fresh again.
  controller_.Step(State(76000), Command(base_command_t::GAIT_TROT, 40000), 76000);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kTrot);
  // The state stops advancing while the robot clock goes on.
  controller_.Step(State(76000), Command(base_command_t::GAIT_TROT, 140000), 140000);
  EXPECT_TRUE(controller_.status().state_stale);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStaleHold);
  EXPECT_GT(controller_.status().stale_ticks, 0);
}

TEST_F(TrunkControllerTest, DampCommandGivesDamping) {
  controller_.Step(State(0), Command(base_command_t::GAIT_STAND, 0), 0);
  ExpectDamping(controller_.Step(State(4000), Command(base_command_t::GAIT_DAMP, 4000), 4000));
  EXPECT_EQ(controller_.status().mode, ControllerMode::kDampCommanded);
  controller_.Step(State(8000), Command(base_command_t::GAIT_STAND, 8000), 8000);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStand);
}

TEST_F(TrunkControllerTest, FallLatchesDampingUntilTheClockRestarts) {
  controller_.Step(State(0), Command(base_command_t::GAIT_STAND, 0), 0);
  robot_state_t s = State(4000);
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()));
  s.quat_WB[0] = tilted.w();
  s.quat_WB[1] = tilted.x();
  s.quat_WB[2] = tilted.y();
  s.quat_WB[3] = tilted.z();
  ExpectDamping(controller_.Step(s, Command(base_command_t::GAIT_STAND, 4000), 4000));
  EXPECT_TRUE(controller_.status().fallen);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kFallen);
  // Upright again: still latched.
  ExpectDamping(controller_.Step(State(8000), Command(base_command_t::GAIT_STAND, 8000), 8000));
  // The robot clock starts over (simulator reset): the latch clears.
  controller_.Step(State(0), Command(base_command_t::GAIT_STAND, 0), 0);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStand);
  EXPECT_EQ(controller_.status().clock_restarts, 1);
}

TEST_F(TrunkControllerTest, LowTrunkIsAFall) {
  controller_.Step(State(0), Command(base_command_t::GAIT_STAND, 0), 0);
  robot_state_t s = State(4000);
  s.p_WB[2] = 0.25;
  ExpectDamping(controller_.Step(s, Command(base_command_t::GAIT_STAND, 4000), 4000));
  EXPECT_EQ(controller_.status().mode, ControllerMode::kFallen);
}

// The home state with every leg's hip and knee folded further until the trunk stands `height`
// above the feet' ground (as after sagging in the driver's damping).
robot_state_t FoldedState(const model::RobotModel& model, int64_t utime, double height,
                          double foot_radius) {
  robot_state_t s = HomeState(model, utime, height);
  const model::LegJointVector home = model.home_leg_q();
  double lo = 1.0, hi = 2.0;
  for (int it = 0; it < 60; ++it) {  // bisect the fold factor: foot 'height' below the trunk
    const double k = 0.5 * (lo + hi);
    model::LegJointVector q = home;
    for (int leg = 0; leg < 4; ++leg)
      for (int j = 1; j < 3; ++j) q[3 * leg + j] = k * home[3 * leg + j];
    const double below = -model.FootPositionsInBase(q)[0].z() + foot_radius;
    (below > height ? lo : hi) = k;
    for (int i = 0; i < 12; ++i) s.leg_q[i] = q[i];
  }
  return s;
}

// Started (or restarted) with the trunk upright but sagged below fall_height: it stands up
// (no fall latched); once above fall_height again, a low trunk is a fall as before.
TEST_F(TrunkControllerTest, StartingLowAndUprightStandsUpInsteadOfFalling) {
  const double r = desc_.legs.foot_radius;
  robot_state_t low = FoldedState(controller_.model(), 0, 0.27, r);
  const leg_command_t first = controller_.Step(low, Command(base_command_t::GAIT_STAND, 0), 0);
  EXPECT_NEAR(controller_.status().height, 0.27, 0.01);
  EXPECT_FALSE(controller_.status().fallen);
  EXPECT_EQ(controller_.status().mode, ControllerMode::kStand);
  EXPECT_EQ(std::string(controller_.status().detail), "standing up from a low trunk");
  ExpectFinite(first);
  EXPECT_GT(first.kp[0], 0.0);  // controlling, not damping
  low.utime = 4000;
  controller_.Step(low, Command(base_command_t::GAIT_STAND, 4000), 4000);
  EXPECT_FALSE(controller_.status().fallen);
  // Up (home posture, feet on the same ground): the height check is back.
  robot_state_t up = State(8000);
  up.p_WB[2] = low.p_WB[2] + (desc_.trunk.nominal_height - 0.27);
  controller_.Step(up, Command(base_command_t::GAIT_STAND, 8000), 8000);
  EXPECT_EQ(std::string(controller_.status().detail), "");
  EXPECT_FALSE(controller_.status().fallen);
  low.utime = 12000;
  ExpectDamping(controller_.Step(low, Command(base_command_t::GAIT_STAND, 12000), 12000));
  EXPECT_EQ(controller_.status().mode, ControllerMode::kFallen);
}

TEST_F(TrunkControllerTest, StartingLowAndTiltedIsAFall) {
  robot_state_t s = FoldedState(controller_.model(), 0, 0.27, desc_.legs.foot_radius);
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()));
  s.quat_WB[0] = tilted.w();
  s.quat_WB[1] = tilted.x();
  s.quat_WB[2] = tilted.y();
  s.quat_WB[3] = tilted.z();
  ExpectDamping(controller_.Step(s, Command(base_command_t::GAIT_STAND, 0), 0));
  EXPECT_TRUE(controller_.status().fallen);
}

}  // namespace
}  // namespace quadsag::locomotion::testing
