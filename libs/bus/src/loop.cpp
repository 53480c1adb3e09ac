#include "quadsag/bus/loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace quadsag::bus {

void LoopStats::Record(int64_t tick_utime, double compute_us) {
  // In double: a stamp of INT64_MAX after 0 must not overflow (issue 17: period_max 9.2e18).
  const double period = static_cast<double>(tick_utime) - static_cast<double>(last_tick_utime_);
  if (ticks_ > 0 && (period < 0 || period > kMaxPeriodUs)) {
    ++discontinuities_;  // the clock restarted or jumped: not a period of this loop
  } else if (ticks_ > 0) {
    if (periods_ == 0) {
      period_min_us_ = period_max_us_ = period;
    } else {
      period_min_us_ = std::min(period_min_us_, period);
      period_max_us_ = std::max(period_max_us_, period);
    }
    period_sum_us_ += period;
    ++periods_;
    if (period > late_factor_ * nominal_period_us_) ++late_ticks_;
  }
  last_tick_utime_ = tick_utime;
  ++ticks_;
  compute_us = std::max(0.0, compute_us);
  compute_sum_us_ += compute_us;
  compute_max_us_ = std::max(compute_max_us_, compute_us);
  if (compute_us > nominal_period_us_) ++overruns_;
  const int bin = std::min(kHistogramBins - 1, static_cast<int>(compute_us));
  ++histogram_[bin];
}

double LoopStats::Percentile(double p) const {
  if (ticks_ == 0) return 0;
  // Smallest bin whose cumulative count reaches p of the ticks; report its upper edge.
  const double target = std::ceil(p * static_cast<double>(ticks_));
  int64_t cumulative = 0;
  for (int i = 0; i < kHistogramBins; ++i) {
    cumulative += histogram_[i];
    if (static_cast<double>(cumulative) >= target)
      return std::min(static_cast<double>(i + 1), compute_max_us_);
  }
  return compute_max_us_;
}

LoopStatsSnapshot LoopStats::Snapshot() const {
  LoopStatsSnapshot s;
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.late_ticks = late_ticks_;
  s.discontinuities = discontinuities_;
  if (periods_ > 0) {
    s.period_mean_us = period_sum_us_ / static_cast<double>(periods_);
    s.period_min_us = period_min_us_;
    s.period_max_us = period_max_us_;
  }
  if (ticks_ > 0) {
    s.compute_mean_us = compute_sum_us_ / static_cast<double>(ticks_);
    s.compute_max_us = compute_max_us_;
    s.compute_p99_us = Percentile(0.99);
  }
  return s;
}

void LoopStats::Reset() {
  *this = LoopStats(nominal_period_us_, late_factor_);
}

RobotClockScheduler::RobotClockScheduler(double rate_hz)
    : period_us_(std::max<int64_t>(1, std::llround(1e6 / rate_hz))) {}

bool RobotClockScheduler::Due(int64_t utime) {
  if (started_ && utime < last_us_) {  // clock went backwards: start over
    started_ = false;
    ++restarts_;
  }
  last_us_ = utime;
  // Ticks fall on multiples of the period (after an immediate first one), so a simulator in
  // lockstep knows which states a controller answers.
  const int64_t next_multiple = (utime / period_us_ + 1) * period_us_;
  if (!started_) {
    started_ = true;
    next_us_ = next_multiple;
    return true;
  }
  if (utime < next_us_) return false;
  skipped_ += (utime - next_us_) / period_us_;
  next_us_ = next_multiple;
  return true;
}

int64_t WallClockRate::NowMonotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1000000 + ts.tv_nsec / 1000;
}

WallClockRate::WallClockRate(double rate_hz)
    : period_ns_(std::max<int64_t>(1, std::llround(1e9 / rate_hz))) {}

void WallClockRate::Wait() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const int64_t now_ns = int64_t{now.tv_sec} * 1000000000 + now.tv_nsec;
  if (next_ns_ == 0) next_ns_ = now_ns;
  next_ns_ += period_ns_;
  if (next_ns_ <= now_ns) {
    const int64_t behind = (now_ns - next_ns_) / period_ns_ + 1;
    missed_ += behind;
    next_ns_ += behind * period_ns_;
    return;
  }
  timespec deadline{};
  deadline.tv_sec = next_ns_ / 1000000000;
  deadline.tv_nsec = next_ns_ % 1000000000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

}  // namespace quadsag::bus
