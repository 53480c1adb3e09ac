#pragma once
// Trot gait schedule. Diagonal pairs: A = {LF, RH} with phase offset 0, B = {RF, LH} with 0.5.
// A leg is in stance while its phase is below the duty factor. With a duty factor above 0.5
// both pairs stand for a short while around phase 0 and 0.5, which is where the scheduler starts
// and stops trotting, so a transition never lifts a foot that is carrying the robot alone nor
// drops one mid-swing.
#include <array>

#include "quadsag/locomotion/config.hpp"

namespace quadsag::locomotion {

inline constexpr int kLegs = 4;

class GaitScheduler {
 public:
  explicit GaitScheduler(const GaitConfig& config) : config_(config) {}

  void Reset();
  // Advances the schedule by dt seconds. `want_trot` false asks for a stop: the trot goes on
  // until the next touch-down of a pair (all four feet down), then stands.
  void Update(double dt, bool want_trot);

  bool trotting() const { return trotting_; }
  bool stopping() const { return trotting_ && stop_requested_; }
  double phase() const { return phase_; }  // [0, 1) of the cycle, 0 while standing
  bool InStance(int leg) const;
  // Fraction [0, 1] of the current swing (0 in stance).
  double SwingProgress(int leg) const;
  // Seconds until the leg touches down (0 in stance).
  double SwingTimeLeft(int leg) const;
  double swing_duration() const { return (1.0 - config_.duty_factor) * config_.period; }
  double stance_duration() const { return config_.duty_factor * config_.period; }
  static double LegOffset(int leg) { return (leg == 0 || leg == 3) ? 0.0 : 0.5; }

 private:
  double LegPhase(int leg) const;

  GaitConfig config_;
  bool trotting_ = false;
  bool stop_requested_ = false;
  double phase_ = 0;
};

}  // namespace quadsag::locomotion
