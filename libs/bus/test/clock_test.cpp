// The robot clock: one jumped stamp never moves it; restarts at zero and a genuine, consistent
// jump do. Subscribers of ROBOT_STATE refuse and count what it refuses; loop statistics are not
// poisoned by a stamp of INT64_MAX.
#include "quadsag/bus/clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace quadsag::bus {
namespace {

constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
constexpr int64_t kMin = std::numeric_limits<int64_t>::min();

TEST(RobotClock, OneJumpedStampIsRejectedAndDoesNotMoveTheClock) {
  RobotClock clock;
  std::string why;
  EXPECT_TRUE(clock.Offer(5'000'000, &why));
  EXPECT_TRUE(clock.Offer(5'001'000, &why));
  EXPECT_FALSE(clock.Offer(kMax, &why));
  EXPECT_EQ(why,
            "utime 9223372036854775807 is 9223372036849774807 us ahead of the robot clock "
            "(5001000), beyond the tolerance of 1000000 us");
  EXPECT_FALSE(clock.Offer(1'000'000'000, &why));  // the issue's ~1000 s
  EXPECT_FALSE(clock.Offer(kMin, &why));
  EXPECT_EQ(clock.now_us(), 5'001'000);
  EXPECT_TRUE(clock.Offer(5'002'000, &why));
  EXPECT_EQ(clock.rejected(), 3);
  // Checks of other inputs do not move it.
  EXPECT_TRUE(clock.Check(5'500'000, &why));
  EXPECT_FALSE(clock.Check(7'000'000, &why));
  EXPECT_EQ(clock.now_us(), 5'002'000);
}

TEST(RobotClock, RestartAtZeroAndAConsistentJumpAreAccepted) {
  RobotClock clock;
  std::string why;
  ASSERT_TRUE(clock.Offer(30'000'000, &why));
  EXPECT_TRUE(clock.Offer(0, &why));  // RESET / LOAD_SCENARIO
  EXPECT_EQ(clock.restarts(), 1);
  EXPECT_TRUE(clock.Offer(1000, &why));
  // This process was stopped for 3 s while the driver went on: three states in a row agree.
  EXPECT_FALSE(clock.Offer(3'001'000, &why));
  EXPECT_FALSE(clock.Offer(3'002'000, &why));
  EXPECT_TRUE(clock.Offer(3'003'000, &why));
  EXPECT_EQ(clock.now_us(), 3'003'000);
  EXPECT_EQ(clock.jumps(), 1);
  // Forged stamps interleaved with good ones never add up to a jump.
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(clock.Offer(900'000'000 + i, &why));
    EXPECT_TRUE(clock.Offer(3'004'000 + 1000 * i, &why));
  }
  EXPECT_EQ(clock.now_us(), 3'013'000);
  // A clock established by a forged first stamp heals with the first three good ones.
  RobotClock forged;
  ASSERT_TRUE(forged.Offer(kMax, &why));
  EXPECT_FALSE(forged.Offer(2'000'000, &why));
  EXPECT_FALSE(forged.Offer(2'001'000, &why));
  EXPECT_TRUE(forged.Offer(2'002'000, &why));
  EXPECT_EQ(forged.now_us(), 2'002'000);
}

TEST(RobotClock, StateSubscribersRefuseAndCountJumpedStamps) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  std::vector<int64_t> seen;
  Subscriber<robot_state_t> sub(*bus, "ROBOT_STATE", 200,
                                [&](const robot_state_t& m) { seen.push_back(m.utime); });
  Publisher<robot_state_t> pub(*bus, "ROBOT_STATE");
  for (int64_t t :
       {int64_t{2'000'000}, int64_t{2'001'000}, kMax, int64_t{1'000'000'000}, int64_t{2'002'000}}) {
    robot_state_t m = samples::RobotState();
    m.utime = t;
    ASSERT_TRUE(pub.Publish(m));
    bus->HandleAvailable();
  }
  EXPECT_EQ(seen, (std::vector<int64_t>{2'000'000, 2'001'000, 2'002'000}));
  EXPECT_EQ(sub.counters().rejected, 2u);
  EXPECT_EQ(sub.latest().utime, 2'002'000);
  EXPECT_EQ(bus->clock().now_us(), 2'002'000);
  EXPECT_EQ(sub.last_error(),
            "robot_state_t: utime 1000000000 is 997999000 us ahead of the robot clock (2001000), "
            "beyond the tolerance of 1000000 us");
}

TEST(RobotClock, SubscriberStampWindowForInputsAnsweringOwnClock) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  int64_t now = 10'000;
  int delivered = 0;
  Subscriber<leg_command_t> sub(*bus, "LEG_COMMAND", 200,
                                [&](const leg_command_t&) { ++delivered; });
  sub.RejectStampsOutside([&] { return now; }, 1'000'000, 0);
  Publisher<leg_command_t> pub(*bus, "LEG_COMMAND");
  for (int64_t t : {int64_t{10'000}, int64_t{9'000}, kMax, int64_t{10'001}, kMin}) {
    leg_command_t m = samples::LegCommand();
    m.utime = t;
    ASSERT_TRUE(pub.Publish(m));
    bus->HandleAvailable();
  }
  EXPECT_EQ(delivered, 2);
  EXPECT_EQ(sub.counters().rejected, 3u);
  EXPECT_EQ(sub.last_error(),
            "leg_command_t: utime -9223372036854775808 is 9223372036854785808 us behind the "
            "clock (10000), outside the window of -1000000/+0 us");
}

TEST(LoopStats, AJumpedStampIsADiscontinuityNotAPeriod) {
  LoopStats stats(4000);
  stats.Record(0, 10);
  stats.Record(4000, 10);
  stats.Record(kMax, 10);
  stats.Record(8000, 10);
  stats.Record(12000, 10);
  const LoopStatsSnapshot s = stats.Snapshot();
  EXPECT_EQ(s.period_max_us, 4000);
  EXPECT_EQ(s.period_min_us, 4000);
  EXPECT_EQ(s.discontinuities, 2);
  EXPECT_EQ(s.ticks, 5);
}

}  // namespace
}  // namespace quadsag::bus
