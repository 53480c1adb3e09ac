#include "quadsag/bus/heartbeat.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace quadsag::bus {
namespace {

TEST(Heartbeat, CarriesStateLoopStatisticsAndDropCounters) {
  std::string error;
  auto bus = Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr);
  Subscriber<robot_state_t> state(*bus, "ROBOT_STATE");
  Subscriber<heartbeat_t> beats(*bus, kHeartbeatChannel);
  LoopStats loop(4000);
  loop.Record(0, 10);
  loop.Record(4000, 30);
  int64_t lockstep_timeouts = 7;

  HeartbeatPublisher hb(*bus, "trunk_controller", 2.0);
  hb.Track(state);
  hb.TrackCounter("lockstep_timeouts", &lockstep_timeouts);
  hb.TrackLoop(&loop);
  hb.SetState(heartbeat_t::DEGRADED, "ROBOT_STATE stale");

  robot_state_t bad = samples::RobotState();
  bad.leg_q[0] = std::nan("");
  std::vector<uint8_t> bytes(bad.getEncodedSize());
  bad.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bus->lcm().publish("ROBOT_STATE", bytes.data(), static_cast<unsigned>(bytes.size()));
  bus->HandleAvailable();

  ASSERT_TRUE(hb.Update(123456));
  EXPECT_FALSE(hb.Update(123457));  // rate-limited on the wall clock
  bus->HandleAvailable();
  ASSERT_TRUE(beats.has_message());
  const heartbeat_t& m = beats.latest();
  EXPECT_EQ(m.process, "trunk_controller");
  EXPECT_EQ(m.utime, 123456);
  EXPECT_EQ(m.state, int8_t{heartbeat_t::DEGRADED});  // LCM constants have no definition to bind to
  EXPECT_EQ(m.detail, "ROBOT_STATE stale");
  EXPECT_EQ(m.ticks, 2);
  EXPECT_DOUBLE_EQ(m.period_mean_us, 4000);
  EXPECT_DOUBLE_EQ(m.compute_max_us, 30);
  ASSERT_EQ(m.num_counters, 10);
  // First, the process's sender id (what a second-publisher warning names).
  EXPECT_EQ(m.counter_names[0], "bus.source_id");
  EXPECT_EQ(m.counter_values[0], int64_t{bus->auth().source()});
  EXPECT_EQ(m.counter_names[2], "ROBOT_STATE.rejected");
  EXPECT_EQ(m.counter_values[2], 1);
  // The authenticated bus's drops and the number of senders heard (none: the test's raw
  // datagram has no trailer, so no sender id).
  EXPECT_EQ(m.counter_names[5], "ROBOT_STATE.unauthenticated");
  EXPECT_EQ(m.counter_names[6], "ROBOT_STATE.replayed");
  EXPECT_EQ(m.counter_names[7], "ROBOT_STATE.publishers");
  EXPECT_EQ(m.counter_values[7], 0);
  EXPECT_EQ(m.counter_names[8], "ROBOT_STATE.restart_drops");
  EXPECT_EQ(m.counter_names[9], "lockstep_timeouts");
  EXPECT_EQ(m.counter_values[9], 7);
  EXPECT_TRUE(hb.Update(2, /*force=*/true));
}

}  // namespace
}  // namespace quadsag::bus
