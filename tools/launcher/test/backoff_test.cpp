#include "quadsag/launcher/backoff.hpp"

#include <gtest/gtest.h>

namespace quadsag::launcher {
namespace {

RestartPolicy Policy(const std::string& name) {
  RestartPolicy p;
  p.policy = name;
  p.backoff_s = 0.5;
  p.max_backoff_s = 3.0;
  p.max_restarts = 6;
  p.reset_after_s = 10.0;
  return p;
}

TEST(RestartScheduleTest, DoublesUpToTheCap) {
  RestartSchedule s(Policy("always"));
  EXPECT_EQ(s.DelayS(0), 0.5);
  EXPECT_EQ(s.DelayS(1), 1.0);
  EXPECT_EQ(s.DelayS(2), 2.0);
  EXPECT_EQ(s.DelayS(3), 3.0);
  EXPECT_EQ(s.DelayS(1000), 3.0);  // no overflow far out
  EXPECT_EQ(s.DelayS(-1), 0.5);
}

TEST(RestartScheduleTest, QuickFailuresFollowTheScheduleUntilMaxRestarts) {
  RestartSchedule s(Policy("on-failure"));
  const double expected[] = {0.5, 1.0, 2.0, 3.0, 3.0, 3.0};
  for (double e : expected) EXPECT_EQ(s.OnExit(/*failed=*/true, 0.1), e);
  EXPECT_TRUE(s.exhausted());
  EXPECT_EQ(s.OnExit(true, 0.1), std::nullopt);
  EXPECT_EQ(s.restarts(), 6);
}

TEST(RestartScheduleTest, ALongRunResetsTheDoubling) {
  RestartSchedule s(Policy("on-failure"));
  EXPECT_EQ(s.OnExit(true, 0.1), 0.5);
  EXPECT_EQ(s.OnExit(true, 0.1), 1.0);
  EXPECT_EQ(s.OnExit(true, 10.0), 0.5);  // healthy for reset_after_s: back to the start
  EXPECT_EQ(s.OnExit(true, 0.1), 1.0);
}

TEST(RestartScheduleTest, PolicyDecidesWhichExitsRestart) {
  RestartSchedule never(Policy("never"));
  EXPECT_EQ(never.OnExit(true, 1), std::nullopt);
  RestartSchedule on_failure(Policy("on-failure"));
  EXPECT_EQ(on_failure.OnExit(false, 1), std::nullopt);  // exit 0 is not a failure
  EXPECT_EQ(on_failure.OnExit(true, 1), 0.5);
  RestartSchedule always(Policy("always"));
  EXPECT_EQ(always.OnExit(false, 1), 0.5);
}

TEST(RestartScheduleTest, ZeroMaxRestartsNeverRestarts) {
  RestartPolicy p = Policy("always");
  p.max_restarts = 0;
  RestartSchedule s(p);
  EXPECT_EQ(s.OnExit(true, 1), std::nullopt);
}

}  // namespace
}  // namespace quadsag::launcher
