#include "quadsag/bus/clock.hpp"

namespace quadsag::bus {
namespace {

// |a - b| without overflow (a and b may be anything, INT64_MAX included).
uint64_t Distance(int64_t a, int64_t b) {
  return a >= b ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b)
                : static_cast<uint64_t>(b) - static_cast<uint64_t>(a);
}

}  // namespace

bool RobotClock::Near(int64_t a, int64_t b) const {
  return Distance(a, b) <= static_cast<uint64_t>(tolerance_us_);
}

void RobotClock::Explain(int64_t utime, std::string* why) const {
  if (why == nullptr) return;
  const bool ahead = utime > now_us_;
  *why = "utime " + std::to_string(utime) + " is " + std::to_string(Distance(utime, now_us_)) +
         " us " + (ahead ? "ahead of" : "behind") + " the robot clock (" + std::to_string(now_us_) +
         "), beyond the tolerance of " + std::to_string(tolerance_us_) + " us";
}

bool RobotClock::Offer(int64_t utime, std::string* why) {
  if (!established_) {
    established_ = true;
    now_us_ = utime;
    return true;
  }
  if (Near(utime, now_us_)) {
    // The clock never moves back: garbage stamped 0 taken while the clock was at 1.0 s moved it
    // to 0, so the real 1.001 s was "ahead beyond the tolerance", and more zeros kept resetting
    // the chain that would have taken it back (a lockstep mission froze at 1 s). Only a stamp
    // that moves the clock ends a chain of candidates.
    if (utime >= now_us_) {
      now_us_ = utime;
      candidate_count_ = 0;
    }
    return true;
  }
  // The same stamp again neither continues a chain nor breaks it: a second subscriber of the
  // channel in the process offers each stamp once more (a restart was never taken then).
  if (candidate_count_ > 0 && utime == candidate_us_) {
    ++rejected_;
    Explain(utime, why);
    return false;
  }
  if (candidate_count_ > 0 && utime > candidate_us_ && Near(utime, candidate_us_)) {
    ++candidate_count_;
  } else {
    candidate_count_ = 1;
  }
  candidate_us_ = utime;
  if (candidate_count_ >= kClockRestartStamps) {
    // Back to near zero: the driver restarted its clock (RESET, LOAD_SCENARIO); else a jump.
    ++(utime < now_us_ && utime <= kClockRestartStamps * tolerance_us_ ? restarts_ : jumps_);
    previous_us_ = now_us_;
    restarted_at_us_ = utime;
    now_us_ = utime;
    candidate_count_ = 0;
    return true;
  }
  ++rejected_;
  Explain(utime, why);
  return false;
}

bool RobotClock::Check(int64_t utime, std::string* why) const {
  if (!established_ || Near(utime, now_us_)) return true;
  Explain(utime, why);
  return false;
}

}  // namespace quadsag::bus
