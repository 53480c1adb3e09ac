// The robot clock: one jumped stamp never moves it; restarts at zero and a genuine, consistent
// jump do. Subscribers of ROBOT_STATE refuse and count what it refuses; loop statistics are not
// poisoned by a stamp of INT64_MAX.
#include "quadsag/bus/clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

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
  // RESET / LOAD_SCENARIO: the third state in a row from zero restarts the clock.
  EXPECT_FALSE(clock.Offer(0, &why));
  EXPECT_FALSE(clock.Offer(1000, &why));
  EXPECT_TRUE(clock.Offer(2000, &why));
  EXPECT_EQ(clock.restarts(), 1);
  EXPECT_EQ(clock.jumps(), 0);
  EXPECT_TRUE(clock.Offer(3000, &why));
  // This process was stopped for 3 s while the driver went on: three states in a row agree.
  EXPECT_FALSE(clock.Offer(3'001'000, &why));
  EXPECT_FALSE(clock.Offer(3'002'000, &why));
  EXPECT_TRUE(clock.Offer(3'003'000, &why));
  EXPECT_EQ(clock.now_us(), 3'003'000);
  EXPECT_EQ(clock.jumps(), 1);
  EXPECT_EQ(clock.restarts(), 1);
  // Stamps of zero among good ones (garbage at 100 Hz) are no restart.
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(clock.Offer(0, &why));
    EXPECT_FALSE(clock.Offer(1000 * i, &why));
    EXPECT_TRUE(clock.Offer(3'003'000 + 100 * i, &why));
  }
  EXPECT_EQ(clock.restarts(), 1);
  // Repeats of one stamp (garbage stamped 0 between camera frames) never add up to a restart.
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(clock.Offer(0, &why)) << i;
  EXPECT_TRUE(clock.Offer(3'003'950, &why));
  EXPECT_EQ(clock.restarts(), 1);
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

// Two subscribers of ROBOT_STATE in one process offer every stamp twice: a restart is still
// taken on the third state (the repeat broke the chain, and the restart was never taken).
TEST(RobotClock, EachStampOfferedTwiceStillRestarts) {
  RobotClock clock;
  std::string why;
  ASSERT_TRUE(clock.Offer(30'000'000, &why));
  for (int64_t t : {int64_t{0}, int64_t{1000}}) {
    EXPECT_FALSE(clock.Offer(t, &why));
    EXPECT_FALSE(clock.Offer(t, &why));
  }
  EXPECT_TRUE(clock.Offer(2000, &why));
  EXPECT_TRUE(clock.Offer(2000, &why));
  EXPECT_EQ(clock.restarts(), 1);
  EXPECT_EQ(clock.previous_us(), 30'000'000);
  EXPECT_EQ(clock.restarted_at_us(), 2000);
}

TEST(RobotClock, AStampBehindTheClockNeverMovesItBack) {
  RobotClock clock;
  std::string why;
  ASSERT_TRUE(clock.Offer(999'000, &why));
  // Within the tolerance behind: accepted, but the clock stays where it is.
  EXPECT_TRUE(clock.Offer(0, &why));
  EXPECT_EQ(clock.now_us(), 999'000);
  // The CI failure: the clock at exactly 1 s and garbage stamped 0 between the real states.
  // Had the zeros moved the clock to 0, no real state after 1 s would ever be taken again.
  ASSERT_TRUE(clock.Offer(1'000'000, &why));
  for (int i = 1; i <= 20; ++i) {
    clock.Offer(0, &why);  // taken (not moving the clock) within 1 s; a lone candidate after
    EXPECT_TRUE(clock.Offer(1'000'000 + 1000 * i, &why)) << i << ": " << why;
  }
  EXPECT_EQ(clock.now_us(), 1'020'000);
  EXPECT_EQ(clock.restarts() + clock.jumps(), 0);
  // A stamp behind the clock does not break a chain of candidates of a real jump either.
  EXPECT_FALSE(clock.Offer(5'000'000, &why));
  EXPECT_FALSE(clock.Offer(5'001'000, &why));
  EXPECT_TRUE(clock.Offer(900'000, &why));
  EXPECT_TRUE(clock.Offer(5'002'000, &why));
  EXPECT_EQ(clock.jumps(), 1);
  EXPECT_EQ(clock.now_us(), 5'002'000);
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

// Inputs from other processes are held to this process's robot clock once it is established:
// a flood of DETECTIONS garbage stamped 0 (or ahead) never replaces the real latest one.
TEST(RobotClock, OtherInputsOutsideTheClockWindowAreRefused) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  Subscriber<robot_state_t> states(*bus, "ROBOT_STATE");
  Subscriber<detections_t> detections(*bus, "DETECTIONS");
  Subscriber<grasp_candidates_t> replies(*bus, "GRASP_CANDIDATES");
  replies.SetClockWindow(60'000'000, -1);  // a reply is stamped with its request's time
  Publisher<robot_state_t> state_pub(*bus, "ROBOT_STATE");
  Publisher<detections_t> det_pub(*bus, "DETECTIONS");
  Publisher<grasp_candidates_t> reply_pub(*bus, "GRASP_CANDIDATES");
  const auto publish_detections = [&](int64_t t) {
    detections_t d = samples::Detections();
    d.utime = t;
    ASSERT_TRUE(det_pub.Publish(d));
    bus->HandleAvailable();
  };
  // Before the clock is established anything in range goes.
  publish_detections(0);
  EXPECT_EQ(detections.counters().messages, 1u);
  robot_state_t s = samples::RobotState();
  s.utime = 20'000'000;
  ASSERT_TRUE(state_pub.Publish(s));
  bus->HandleAvailable();
  publish_detections(19'950'000);  // a frame 50 ms old: fine
  publish_detections(0);
  publish_detections(21'500'000);
  publish_detections(kMax);
  EXPECT_EQ(detections.counters().messages, 2u);
  EXPECT_EQ(detections.counters().rejected, 3u);
  EXPECT_EQ(detections.latest().utime, 19'950'000);
  EXPECT_EQ(detections.last_error(),
            "detections_t: utime 9223372036854775807 is 9223372036834775807 us ahead of the robot "
            "clock (20000000), outside the window of -1000000/+1000000 us");
  grasp_candidates_t g = samples::GraspCandidates();
  g.utime = 12'000'000;  // requested 8 s ago
  ASSERT_TRUE(reply_pub.Publish(g));
  g.utime = 21'500'000;
  ASSERT_TRUE(reply_pub.Publish(g));
  bus->HandleAvailable();
  EXPECT_EQ(replies.counters().messages, 1u);
  EXPECT_EQ(replies.counters().rejected, 1u);
}

// A clock restart (the simulator's RESET) explains some refused stamps: messages stamped on the
// old clock still in flight, and messages on the new clock that arrive before this process has
// taken the restart. They are dropped as restart_drops, not rejected (a soak counted them as
// errors at every reset); outside the restart they are rejects again.
TEST(RobotClock, StampsARestartExplainsAreRestartDropsNotRejects) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  Subscriber<robot_state_t> states(*bus, "ROBOT_STATE");
  Subscriber<detections_t> detections(*bus, "DETECTIONS");
  Publisher<robot_state_t> state_pub(*bus, "ROBOT_STATE");
  Publisher<detections_t> det_pub(*bus, "DETECTIONS");
  const auto publish = [&](auto& pub, auto m, int64_t t) {
    m.utime = t;
    ASSERT_TRUE(pub.Publish(m));
    bus->HandleAvailable();
  };
  publish(state_pub, samples::RobotState(), 20'000'000);
  // A state of the new clock: refused (the clock takes the third), so a detection of the new
  // clock is one this process is part way through taking.
  publish(state_pub, samples::RobotState(), 0);
  publish(det_pub, samples::Detections(), 500);
  EXPECT_EQ(detections.counters().restart_drops, 1u);
  EXPECT_EQ(detections.counters().rejected, 0u);
  publish(state_pub, samples::RobotState(), 1000);
  publish(state_pub, samples::RobotState(), 2000);
  ASSERT_EQ(bus->clock().restarts(), 1);
  // Stamped on the old clock, still in flight: a restart drop; far from both clocks: a reject.
  publish(det_pub, samples::Detections(), 19'990'000);
  publish(det_pub, samples::Detections(), 500'000'000);
  EXPECT_EQ(detections.counters().restart_drops, 2u);
  EXPECT_EQ(detections.counters().rejected, 1u);
  // A second after the restart the old clock's stamps are rejects again.
  publish(state_pub, samples::RobotState(), 600'000);
  publish(state_pub, samples::RobotState(), 1'100'000);
  ASSERT_EQ(bus->clock().now_us(), 1'100'000);
  publish(det_pub, samples::Detections(), 19'990'000);
  EXPECT_EQ(detections.counters().restart_drops, 2u);
  EXPECT_EQ(detections.counters().rejected, 2u);
  EXPECT_EQ(detections.counters().messages, 0u);
}

// The simulator restarts its own clock on RESET and says so: commands stamped on the old
// clock are restart drops for the clock's next tolerance.
TEST(RobotClock, ANotedRestartOfTheOwnClockMakesOldCommandsRestartDrops) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  int64_t now = 20'000'000;
  Subscriber<leg_command_t> sub(*bus, "LEG_COMMAND");
  sub.RejectStampsOutside([&] { return now; }, kDefaultClockToleranceUs, 0);
  Publisher<leg_command_t> pub(*bus, "LEG_COMMAND");
  const auto publish = [&](int64_t t) {
    leg_command_t m = samples::LegCommand();
    m.utime = t;
    ASSERT_TRUE(pub.Publish(m));
    bus->HandleAvailable();
  };
  now = 0;
  sub.NoteClockRestart(20'000'000, 0, kDefaultClockToleranceUs);
  publish(19'999'000);
  publish(400'000'000);
  EXPECT_EQ(sub.counters().restart_drops, 1u);
  EXPECT_EQ(sub.counters().rejected, 1u);
  now = 1'500'000;
  publish(19'999'000);
  EXPECT_EQ(sub.counters().restart_drops, 1u);
  EXPECT_EQ(sub.counters().rejected, 2u);
  publish(1'500'000);
  EXPECT_EQ(sub.counters().messages, 1u);
}

// A memq bus with a ROBOT_STATE publisher and a subscriber recording the stamps it takes.
struct StateStream {
  std::unique_ptr<Bus> bus = Bus::Open("memq://", nullptr);
  std::vector<int64_t> seen;
  Subscriber<robot_state_t> sub{*bus, "ROBOT_STATE", 200,
                                [this](const robot_state_t& m) { seen.push_back(m.utime); }};
  Publisher<robot_state_t> pub{*bus, "ROBOT_STATE"};
};

// Garbage ROBOT_STATE stamped 0 among the driver's 1 kHz stream, and one stamped a little
// back: none reaches the controller, and the clock never restarts.
TEST(RobotClock, StateStampsOnlyMoveForward) {
  StateStream s;
  robot_state_t m = samples::RobotState();
  std::vector<int64_t> expected;
  for (int i = 0; i < 30; ++i) {
    m.utime = 5'000'000 + 1000 * i;
    expected.push_back(m.utime);
    ASSERT_TRUE(s.pub.Publish(m));
    s.bus->HandleAvailable();
    if (i % 3 == 0) {
      robot_state_t junk = samples::RobotState(7);
      junk.utime = i % 2 == 0 ? 0 : m.utime - 500;
      ASSERT_TRUE(s.pub.Publish(junk));
      s.bus->HandleAvailable();
    }
  }
  EXPECT_EQ(s.seen, expected);
  EXPECT_EQ(s.bus->clock().restarts(), 0);
  EXPECT_EQ(s.sub.counters().rejected, 10u);
  // A real restart (RESET): the third state from zero is taken.
  for (int64_t t : {int64_t{0}, int64_t{1000}, int64_t{2000}, int64_t{3000}}) {
    m.utime = t;
    ASSERT_TRUE(s.pub.Publish(m));
    s.bus->HandleAvailable();
  }
  EXPECT_EQ(s.seen.back(), 3000);
  EXPECT_EQ(s.bus->clock().restarts(), 1);
}

// Across the clock's first second, with a state stamped 0 after every real one (garbage at
// 100 Hz while a lockstep simulator waits; CI's faults_garbage_robot_state): every real state
// is still taken.
TEST(RobotClock, StatesStampedZeroAcrossTheFirstSecondKeepNoRealStateOut) {
  StateStream s;
  robot_state_t m = samples::RobotState();
  robot_state_t zero = samples::RobotState();
  zero.utime = 0;
  for (int i = 1; i <= 1200; ++i) {
    m.utime = 1000 * i;
    ASSERT_TRUE(s.pub.Publish(m));
    ASSERT_TRUE(s.pub.Publish(zero));
    s.bus->HandleAvailable();
  }
  ASSERT_EQ(s.seen.size(), 1200u);
  EXPECT_EQ(s.seen.back(), 1'200'000);
  EXPECT_EQ(s.bus->clock().now_us(), 1'200'000);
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
