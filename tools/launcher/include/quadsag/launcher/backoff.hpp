#pragma once
// When to restart a process that ended, per its restart policy.
#include <optional>
#include <string>

#include "quadsag/launcher/graph.hpp"

namespace quadsag::launcher {

// Exponential backoff: backoff_s, 2 backoff_s, 4 backoff_s, ... capped at max_backoff_s.
// A run that lasted reset_after_s or longer counts as healthy and resets the doubling.
class RestartSchedule {
 public:
  explicit RestartSchedule(RestartPolicy policy) : policy_(std::move(policy)) {}

  // Called when the process ended after `run_time_s`. `failed` is false for exit status 0.
  // Returns the delay before the restart, or nullopt when the process must stay down
  // (policy says so, or max_restarts is used up).
  std::optional<double> OnExit(bool failed, double run_time_s);

  // Delay before restart number `attempt` (0-based) of a streak of quick failures.
  double DelayS(int attempt) const;

  int restarts() const { return restarts_; }
  bool exhausted() const { return restarts_ >= policy_.max_restarts; }

 private:
  RestartPolicy policy_;
  int restarts_ = 0;  // over the whole run
  int streak_ = 0;    // consecutive quick failures
};

}  // namespace quadsag::launcher
