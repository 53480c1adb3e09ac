// The soak's judgement: memory flat within the bound from the end of the warm-up, no restart,
// no error counter growing after it (unless allowed per mission).
#include "soak.hpp"

#include <gtest/gtest.h>

namespace quadsag::run {
namespace {

SoakSample At(double t, int mission, int64_t rss, int64_t rejected, int pid = 10) {
  SoakSample s;
  s.wall_s = t;
  s.mission = mission;
  s.process = "trunk_controller";
  s.pid = pid;
  s.rss_kb = rss;
  s.errors["ROBOT_STATE.rejected"] = rejected;
  return s;
}

TEST(Soak, ErrorCountersAreTheDropsRejectsTimeoutsAndOverruns) {
  EXPECT_TRUE(IsErrorCounter("ROBOT_STATE.rejected"));
  EXPECT_TRUE(IsErrorCounter("CAMERA.decode_errors"));
  EXPECT_TRUE(IsErrorCounter("LEG_COMMAND.unauthenticated"));
  EXPECT_TRUE(IsErrorCounter("HEARTBEAT.replayed"));
  EXPECT_TRUE(IsErrorCounter("lockstep_timeouts"));
  EXPECT_FALSE(IsErrorCounter("loop.overruns"));
  EXPECT_FALSE(IsErrorCounter("ROBOT_STATE.messages"));
  EXPECT_FALSE(IsErrorCounter("ROBOT_STATE.publishers"));
  EXPECT_FALSE(IsErrorCounter("estop_restarts"));
}

TEST(Soak, FlatMemoryAndQuietCountersPass) {
  // The start-up's rejects and memory happen before the warm-up ends (t = 30 s).
  const std::vector<SoakSample> s = {At(10, 0, 50'000, 9), At(30, 1, 100'000, 9),
                                     At(600, 20, 104'000, 9), At(1800, 60, 103'000, 9)};
  const auto v = JudgeSoak(s, 30, 0.05, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(v[0].ok);
  EXPECT_EQ(v[0].rss_start_kb, 100'000);
  EXPECT_EQ(v[0].rss_end_kb, 103'000);
  EXPECT_EQ(v[0].rss_max_kb, 104'000);
  EXPECT_NEAR(v[0].rss_growth, 0.03, 1e-9);
}

TEST(Soak, GrowingMemoryARestartOrAGrowingCounterFail) {
  auto v = JudgeSoak({At(30, 1, 100'000, 9), At(1800, 60, 106'000, 9)}, 30, 0.05, {});
  EXPECT_FALSE(v[0].ok);  // 6 %
  v = JudgeSoak({At(30, 1, 100'000, 9), At(1800, 60, 100'000, 9, /*pid=*/11)}, 30, 0.05, {});
  EXPECT_FALSE(v[0].ok);
  EXPECT_TRUE(v[0].pid_changed);
  v = JudgeSoak({At(30, 1, 100'000, 9), At(1800, 60, 100'000, 12)}, 30, 0.05, {});
  EXPECT_FALSE(v[0].ok);
  ASSERT_EQ(v[0].grown.size(), 1u);
  EXPECT_EQ(v[0].grown[0], "ROBOT_STATE.rejected +3");
}

TEST(Soak, AnAllowancePerMissionCoversAStartUpCostPaidEachMission) {
  // 59 missions after the warm-up, 3 rejects at each clock restart: 177, allowed at 3 each.
  const std::vector<SoakSample> s = {At(30, 1, 100'000, 9), At(1800, 60, 100'000, 9 + 177)};
  EXPECT_TRUE(JudgeSoak(s, 30, 0.05, {{"ROBOT_STATE.rejected", 3}})[0].ok);
  EXPECT_FALSE(JudgeSoak(s, 30, 0.05, {{"ROBOT_STATE.rejected", 2}})[0].ok);
}

TEST(Soak, AProcessNeverSampledAfterTheWarmUpFails) {
  const auto v = JudgeSoak({At(10, 0, 100'000, 0)}, 30, 0.05, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_FALSE(v[0].ok);
}

}  // namespace
}  // namespace quadsag::run
