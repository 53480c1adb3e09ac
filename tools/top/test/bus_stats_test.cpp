#include "bus_stats.hpp"

#include <gtest/gtest.h>

namespace quadsag::top {
namespace {

constexpr int64_t kStart = 1'000'000'000;  // arbitrary monitor clock origin, us

ProcessStatus MakeStatus(const std::string& process, const std::string& host, int32_t pid,
                         int state) {
  ProcessStatus status;
  status.process = process;
  status.host = host;
  status.pid = pid;
  status.state = state;
  return status;
}

TEST(ChannelStatisticsTest, SteadyRateOverAFullWindow) {
  ChannelStatistics stats(2.0, kStart);
  // 100 Hz for 5 s, 1000-byte messages.
  for (int i = 1; i <= 500; ++i)
    stats.OnMessage("STATE", "quadsag.robot_state_t", 1000, kStart + i * 10'000);
  const auto rows = stats.Snapshot(kStart + 5'000'000);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].channel, "STATE");
  EXPECT_EQ(rows[0].type_name, "quadsag.robot_state_t");
  EXPECT_DOUBLE_EQ(rows[0].rate_hz, 100.0);          // 200 samples in (3 s, 5 s]
  EXPECT_DOUBLE_EQ(rows[0].kilobytes_per_s, 100.0);  // 100 x 1000 B/s
  EXPECT_DOUBLE_EQ(rows[0].age_s, 0.0);
  EXPECT_EQ(rows[0].total_messages, 500);
}

TEST(ChannelStatisticsTest, YoungMonitorUsesTheTimeSinceStart) {
  ChannelStatistics stats(2.0, kStart);
  for (int i = 1; i <= 50; ++i) stats.OnMessage("A", "t", 10, kStart + i * 10'000);
  const auto rows = stats.Snapshot(kStart + 500'000);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].rate_hz, 100.0);  // 50 messages in 0.5 s, not 50 / 2 s
}

TEST(ChannelStatisticsTest, StoppedChannelDecaysToZeroAndAges) {
  ChannelStatistics stats(1.0, kStart);
  for (int i = 1; i <= 10; ++i) stats.OnMessage("B", "t", 100, kStart + i * 100'000);
  auto rows = stats.Snapshot(kStart + 1'500'000);  // window (0.5 s, 1.5 s]: 5 samples
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].rate_hz, 5.0);
  EXPECT_NEAR(rows[0].age_s, 0.5, 1e-12);
  rows = stats.Snapshot(kStart + 10'000'000);
  ASSERT_EQ(rows.size(), 1u);  // still listed, so a dead channel stays visible
  EXPECT_DOUBLE_EQ(rows[0].rate_hz, 0.0);
  EXPECT_DOUBLE_EQ(rows[0].kilobytes_per_s, 0.0);
  EXPECT_NEAR(rows[0].age_s, 9.0, 1e-12);
  EXPECT_EQ(rows[0].total_messages, 10);
}

TEST(ChannelStatisticsTest, ChannelsAreSortedAndIndependent) {
  ChannelStatistics stats(1.0, kStart);
  for (int i = 1; i <= 20; ++i) {
    stats.OnMessage("Z_FAST", "t", 1, kStart + i * 50'000);
    if (i % 10 == 0) stats.OnMessage("A_SLOW", "u", 1, kStart + i * 50'000);
  }
  const auto rows = stats.Snapshot(kStart + 1'000'000);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].channel, "A_SLOW");
  EXPECT_DOUBLE_EQ(rows[0].rate_hz, 2.0);
  EXPECT_EQ(rows[1].channel, "Z_FAST");
  EXPECT_DOUBLE_EQ(rows[1].rate_hz, 20.0);
}

TEST(ChannelStatisticsTest, NoTimeElapsedGivesZeroRate) {
  ChannelStatistics stats(1.0, kStart);
  stats.OnMessage("A", "t", 1, kStart);
  const auto rows = stats.Snapshot(kStart);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].rate_hz, 0.0);
}

TEST(ProcessTableTest, LatestHeartbeatPerProcessAndHost) {
  ProcessTable table;
  ProcessStatus a = MakeStatus("trunk_controller", "pc", 10, 1);
  a.received_us = 5;
  table.Update(a);
  ProcessStatus b = MakeStatus("detector", "jetson", 20, 2);
  table.Update(b);
  a.pid = 11;  // restarted
  a.received_us = 7;
  table.Update(a);
  const auto rows = table.Rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].process, "detector");
  EXPECT_EQ(rows[1].process, "trunk_controller");
  EXPECT_EQ(rows[1].pid, 11);
  EXPECT_EQ(rows[1].received_us, 7);
}

TEST(RenderTest, TablesShowRatesStatesAndCounters) {
  ChannelSnapshot channel{"ROBOT_STATE", "quadsag.robot_state_t", 999.5, 612.25, 0.001, 4000};
  ProcessStatus process = MakeStatus("sim", "pc", 42, 2);
  process.detail = "stale LEG_COMMAND";
  process.counters = {{"ROBOT_STATE.rejected", 3}};
  process.overruns = 7;
  process.compute_p99_us = 321;
  process.received_us = 1'000'000;
  const std::string text = RenderTables({channel}, {process}, 3'500'000, 1, {});
  EXPECT_NE(text.find("ROBOT_STATE"), std::string::npos) << text;
  EXPECT_NE(text.find("quadsag.robot_state_t"), std::string::npos);
  EXPECT_NE(text.find("999.5"), std::string::npos);
  EXPECT_NE(text.find("612.25"), std::string::npos);
  EXPECT_NE(text.find("DEGRADED"), std::string::npos);
  EXPECT_NE(text.find("2.50s"), std::string::npos);  // heartbeat age
  EXPECT_NE(text.find("ROBOT_STATE.rejected=3"), std::string::npos);
  EXPECT_NE(text.find("stale LEG_COMMAND"), std::string::npos);
  EXPECT_NE(text.find("321"), std::string::npos);
  EXPECT_NE(text.find("1 heartbeats could not be decoded"), std::string::npos);
  EXPECT_EQ(text.find("\x1b["), std::string::npos);  // no colour unless asked
  RenderOptions color;
  color.color = true;
  EXPECT_NE(RenderTables({channel}, {process}, 3'500'000, 0, color).find("\x1b[33m"),
            std::string::npos);
  EXPECT_NE(RenderTables({}, {}, 0, 0, {}).find("(no messages yet)"), std::string::npos);
}

TEST(RenderTest, UnknownStateIsNamedByNumber) {
  EXPECT_EQ(StateName(1), "RUNNING");
  EXPECT_EQ(StateName(3), "FAULT");
  EXPECT_EQ(StateName(9), "STATE9");
}

}  // namespace
}  // namespace quadsag::top
