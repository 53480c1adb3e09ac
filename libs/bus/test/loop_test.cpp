#include "quadsag/bus/loop.hpp"

#include <gtest/gtest.h>

namespace quadsag::bus {
namespace {

TEST(LoopStats, PeriodAndComputeStatisticsOnASyntheticClock) {
  LoopStats stats(4000.0);  // 250 Hz
  // Ticks at 0, 4000, 8000, 15000 (late: 7000 > 1.5 * 4000), 19000 us.
  const int64_t times[] = {0, 4000, 8000, 15000, 19000};
  const double compute[] = {100, 200, 300, 5000 /* overrun */, 400};
  for (int i = 0; i < 5; ++i) stats.Record(times[i], compute[i]);
  const LoopStatsSnapshot s = stats.Snapshot();
  EXPECT_EQ(s.ticks, 5);
  EXPECT_DOUBLE_EQ(s.period_mean_us, 19000.0 / 4);
  EXPECT_DOUBLE_EQ(s.period_min_us, 4000);
  EXPECT_DOUBLE_EQ(s.period_max_us, 7000);
  EXPECT_EQ(s.late_ticks, 1);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_DOUBLE_EQ(s.compute_mean_us, (100 + 200 + 300 + 5000 + 400) / 5.0);
  EXPECT_DOUBLE_EQ(s.compute_max_us, 5000);
}

TEST(LoopStats, P99FromHistogram) {
  LoopStats stats(1000.0);
  // 990 ticks of 10 us and 10 ticks of 500 us: p99 is the 990th value, 10 us (bin edge 11).
  for (int i = 0; i < 990; ++i) stats.Record(i * 1000, 10.2);
  for (int i = 990; i < 1000; ++i) stats.Record(i * 1000, 500.0);
  EXPECT_DOUBLE_EQ(stats.Snapshot().compute_p99_us, 11.0);
  // One more slow tick moves the 99th percentile into the slow group.
  for (int i = 1000; i < 1002; ++i) stats.Record(i * 1000, 500.0);
  EXPECT_DOUBLE_EQ(stats.Snapshot().compute_p99_us, 500.0);
  stats.Reset();
  EXPECT_EQ(stats.Snapshot().ticks, 0);
  EXPECT_DOUBLE_EQ(stats.Snapshot().compute_p99_us, 0.0);
}

TEST(RobotClockScheduler, FiresOncePerPeriodOnMessageTime) {
  RobotClockScheduler sched(250.0);  // every 4 ms on a 1 kHz state stream
  int fired = 0;
  for (int64_t t = 0; t < 100000; t += 1000) fired += sched.Due(t) ? 1 : 0;
  EXPECT_EQ(fired, 25);
  EXPECT_EQ(sched.skipped_periods(), 0);
}

TEST(RobotClockScheduler, SkipsMissedPeriodsAndRestartsWhenTimeGoesBack) {
  RobotClockScheduler sched(100.0);
  EXPECT_TRUE(sched.Due(0));
  EXPECT_FALSE(sched.Due(5000));
  EXPECT_TRUE(sched.Due(10000));
  EXPECT_TRUE(sched.Due(45000));  // 3.5 periods late: fires once, skips 2
  EXPECT_EQ(sched.skipped_periods(), 2);
  EXPECT_FALSE(sched.Due(49000));
  EXPECT_TRUE(sched.Due(50000));
  EXPECT_TRUE(sched.Due(1000));  // simulator reset
  EXPECT_EQ(sched.restarts(), 1);
  EXPECT_FALSE(sched.Due(2000));
  EXPECT_TRUE(sched.Due(10000));  // aligned to multiples of the period again
}

TEST(RobotClockScheduler, AlignsToMultiplesOfThePeriod) {
  RobotClockScheduler sched(250.0);
  EXPECT_TRUE(sched.Due(1000));  // first message
  EXPECT_FALSE(sched.Due(3000));
  EXPECT_TRUE(sched.Due(4000));
  EXPECT_FALSE(sched.Due(7000));
  EXPECT_TRUE(sched.Due(8000));
}

TEST(WallClockRate, PacesToTheRate) {
  WallClockRate rate(1000.0);
  const int64_t start = WallClockRate::NowMonotonicUs();
  for (int i = 0; i < 20; ++i) rate.Wait();
  const int64_t elapsed = WallClockRate::NowMonotonicUs() - start;
  EXPECT_GE(elapsed, 19000);  // never early; lateness is not asserted (noisy machine)
}

}  // namespace
}  // namespace quadsag::bus
