#include "quadsag/launcher/backoff.hpp"

#include <algorithm>
#include <cmath>

namespace quadsag::launcher {

double RestartSchedule::DelayS(int attempt) const {
  // Past 2^60 every double overflows any cap; clamp the exponent to stay finite.
  const double factor = std::ldexp(1.0, std::clamp(attempt, 0, 60));
  return std::min(policy_.backoff_s * factor, policy_.max_backoff_s);
}

std::optional<double> RestartSchedule::OnExit(bool failed, double run_time_s) {
  if (policy_.policy == "never") return std::nullopt;
  if (policy_.policy == "on-failure" && !failed) return std::nullopt;
  if (restarts_ >= policy_.max_restarts) return std::nullopt;
  if (run_time_s >= policy_.reset_after_s) streak_ = 0;
  const double delay = DelayS(streak_);
  ++streak_;
  ++restarts_;
  return delay;
}

}  // namespace quadsag::launcher
