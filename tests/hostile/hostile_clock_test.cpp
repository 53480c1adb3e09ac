// Issue 17, clocks: a ROBOT_STATE stamped INT64_MAX into the real trunk controller node, and a
// LEG_COMMAND stamped INT64_MAX into the real simulator in lockstep. Before: the controller
// answered at INT64_MAX with a period of 9.2e18 in its statistics, and lockstep stopped waiting
// for the trunk for good. After: both stamps are rejected and counted, nothing else changes.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <vector>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/simnode/sim_node.hpp"
#include "trunk_controller_node.hpp"

namespace quadsag {
namespace {

constexpr int64_t kMax = std::numeric_limits<int64_t>::max();

model::RobotDescription Robot() {
  model::RobotDescription d;
  std::string error;
  EXPECT_TRUE(
      model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &d, &error))
      << error;
  return d;
}

TEST(HostileClock, AStateStampedInt64MaxNeverReachesTheTrunkController) {
  const model::RobotDescription robot = Robot();
  locomotion::TrunkControllerConfig config;
  std::string error;
  ASSERT_TRUE(locomotion::LoadTrunkControllerConfig(
      QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml", &config, &error))
      << error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  trunk_controller::TrunkControllerNode node(*bus, robot, config);
  bus::Publisher<robot_state_t> states(*bus, bus::channels::kRobotState);
  std::vector<int64_t> commands;
  bus::Subscriber<leg_command_t> legs(*bus, bus::channels::kLegCommand, 2000,
                                      [&](const leg_command_t& c) { commands.push_back(c.utime); });
  const model::RobotModel& model = node.controller().model();
  const auto state = [&](int64_t utime) {
    robot_state_t s{};
    s.utime = utime;
    s.p_WB[2] = robot.trunk.nominal_height;
    s.quat_WB[0] = 1;
    for (int i = 0; i < 12; ++i) s.leg_q[i] = model.home_leg_q()[i];
    for (int i = 0; i < 7; ++i) s.arm_q[i] = model.arm().home_q()[i];
    return s;
  };
  for (int64_t t = 1'000'000; t < 1'040'000; t += 1000) {
    ASSERT_TRUE(states.Publish(state(t)));
    if (t == 1'020'000) {  // a forged one in between
      ASSERT_TRUE(states.Publish(state(kMax)));
    }
    bus->HandleAvailable();
  }
  ASSERT_EQ(commands.size(), 10u);
  for (size_t i = 0; i < commands.size(); ++i)
    EXPECT_EQ(commands[i], 1'000'000 + 4000 * static_cast<int64_t>(i));
  const auto stats = node.loop_stats().Snapshot();
  EXPECT_EQ(stats.period_max_us, 4000);
  EXPECT_EQ(bus->clock().rejected(), 1);
  EXPECT_EQ(bus->clock().now_us(), 1'039'000);
}

TEST(HostileClock, ALegCommandStampedInt64MaxDoesNotStopLockstepWaiting) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  simnode::SimNodeOptions o;
  ASSERT_TRUE(simnode::LoadSimNodeOptions(QUADSAG_SOURCE_DIR "/configs/sim/sim.yaml", &o, &error))
      << error;
  o.participants = {{"trunk_controller", "LEG_COMMAND", "period", 4}};
  o.camera.enabled = false;
  o.lockstep_start_timeout_s = 0;
  o.lockstep_timeout_s = 0.002;
  o.lockstep_drop_after = 1000000;  // never drop it: every silent period is a timeout
  auto node = simnode::SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/empty.yaml",
                                     std::nullopt, &error))
      << error;
  // Answers every 4 ms period, but sends one LEG_COMMAND stamped INT64_MAX at 40 ms and then
  // stays silent from 100 to 140 ms (ten periods the simulator must wait for, and time out).
  bus::Publisher<leg_command_t> legs(*bus, bus::channels::kLegCommand);
  bus::Subscriber<robot_state_t> state(*bus, bus::channels::kRobotState, 200,
                                       [&](const robot_state_t& s) {
                                         if (s.utime % 4000 != 0) return;
                                         leg_command_t c{};
                                         if (s.utime == 40000) {
                                           c.utime = kMax;
                                           legs.Publish(c);
                                         }
                                         if (s.utime >= 100000 && s.utime < 140000) return;
                                         c.utime = s.utime;
                                         legs.Publish(c);
                                       });
  node->Run(0.2);
  EXPECT_EQ(node->counters().lockstep_timeouts, 10);
}

}  // namespace
}  // namespace quadsag
