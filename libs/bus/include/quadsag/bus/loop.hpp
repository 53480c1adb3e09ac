#pragma once
// Periodic-loop helpers. A loop is driven either by the robot clock (message utime: the same code
// then runs on logs, in simulation and on hardware) or by the wall clock (the real-time simulator).
// LoopStats records period and compute-time statistics and overruns without allocating.
#include <array>
#include <chrono>
#include <cstdint>

namespace quadsag::bus {

struct LoopStatsSnapshot {
  int64_t ticks = 0;
  int64_t overruns = 0;    // compute time longer than the nominal period
  int64_t late_ticks = 0;  // period longer than late_factor * nominal (missed deadlines)
  double period_mean_us = 0;
  double period_min_us = 0;
  double period_max_us = 0;
  double compute_mean_us = 0;
  double compute_p99_us = 0;  // from a 1-us-bin histogram up to 20 ms, saturating
  double compute_max_us = 0;
  int64_t discontinuities = 0;  // ticks whose clock went backwards or jumped beyond a minute
};

class LoopStats {
 public:
  explicit LoopStats(double nominal_period_us, double late_factor = 1.5)
      : nominal_period_us_(nominal_period_us), late_factor_(late_factor) {}

  // One tick at time `tick_utime` (of whatever clock drives the loop) that computed for
  // `compute_us`. The first tick has no period.
  void Record(int64_t tick_utime, double compute_us);
  LoopStatsSnapshot Snapshot() const;
  void Reset();
  double nominal_period_us() const { return nominal_period_us_; }

 private:
  static constexpr int kHistogramBins = 20000;
  static constexpr double kMaxPeriodUs = 60e6;
  double Percentile(double p) const;

  double nominal_period_us_;
  double late_factor_;
  int64_t ticks_ = 0;
  int64_t periods_ = 0;
  int64_t overruns_ = 0;
  int64_t late_ticks_ = 0;
  int64_t discontinuities_ = 0;
  int64_t last_tick_utime_ = 0;
  double period_sum_us_ = 0;
  double period_min_us_ = 0;
  double period_max_us_ = 0;
  double compute_sum_us_ = 0;
  double compute_max_us_ = 0;
  std::array<uint32_t, kHistogramBins> histogram_{};
};

// Decides on message time when a loop of `rate_hz` is due: call Due(utime) for every ROBOT_STATE;
// it returns true at the first message and then once per period, on multiples of the period
// (a 250 Hz loop ticks at utime 0, 4000, 8000, ... us). Time running backwards (a simulator reset,
// a log that starts over) restarts the schedule. Missed periods are skipped, not caught up, and
// counted.
class RobotClockScheduler {
 public:
  explicit RobotClockScheduler(double rate_hz);
  bool Due(int64_t utime);
  int64_t period_us() const { return period_us_; }
  int64_t skipped_periods() const { return skipped_; }
  int64_t restarts() const { return restarts_; }

 private:
  int64_t period_us_;
  int64_t next_us_ = 0;
  int64_t last_us_ = 0;
  bool started_ = false;
  int64_t skipped_ = 0;
  int64_t restarts_ = 0;
};

// Paces a loop to the wall clock with absolute deadlines (CLOCK_MONOTONIC), so jitter does not
// accumulate. Wait() sleeps until the next deadline; if the loop is already late it returns at
// once and skips the missed deadlines (counted).
class WallClockRate {
 public:
  explicit WallClockRate(double rate_hz);
  void Wait();
  int64_t missed() const { return missed_; }
  static int64_t NowMonotonicUs();

 private:
  int64_t period_ns_;
  int64_t next_ns_ = 0;
  int64_t missed_ = 0;
};

// Measures the compute time of one tick on the monotonic clock.
class ComputeTimer {
 public:
  ComputeTimer() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedUs() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace quadsag::bus
