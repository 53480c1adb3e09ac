#include "quadsag/locomotion/gait.hpp"

#include <cmath>

namespace quadsag::locomotion {

void GaitScheduler::Reset() {
  trotting_ = false;
  stop_requested_ = false;
  phase_ = 0;
}

void GaitScheduler::Update(double dt, bool want_trot) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) dt = 0.0;
  if (!trotting_) {
    if (want_trot) {
      // Phase 0: pair A touches down while pair B is mid-stance; B lifts off at duty - 0.5.
      trotting_ = true;
      stop_requested_ = false;
      phase_ = 0;
    }
    return;
  }
  stop_requested_ = !want_trot;
  const double previous = phase_;
  double next = previous + dt / config_.period;
  const bool wrapped = next >= 1.0;
  next -= std::floor(next);
  // A pair touches down when the cycle crosses 0 (pair A) or 0.5 (pair B): all four feet stand.
  const bool touchdown = wrapped || (previous < 0.5 && next >= 0.5);
  if (stop_requested_ && touchdown) {
    trotting_ = false;
    stop_requested_ = false;
    phase_ = 0;
    return;
  }
  phase_ = next;
}

double GaitScheduler::LegPhase(int leg) const {
  double p = phase_ + LegOffset(leg);
  return p - std::floor(p);
}

bool GaitScheduler::InStance(int leg) const {
  if (!trotting_) return true;
  return LegPhase(leg) < config_.duty_factor;
}

double GaitScheduler::SwingProgress(int leg) const {
  if (InStance(leg)) return 0.0;
  return (LegPhase(leg) - config_.duty_factor) / (1.0 - config_.duty_factor);
}

double GaitScheduler::SwingTimeLeft(int leg) const {
  if (InStance(leg)) return 0.0;
  return (1.0 - SwingProgress(leg)) * swing_duration();
}

}  // namespace quadsag::locomotion
