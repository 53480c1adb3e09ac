#pragma once
// The robot clock a process keeps from the messages stamped by the driver (ROBOT_STATE, CAMERA),
// and the check that keeps one bad stamp from moving it. Issue 17: one ROBOT_STATE with a future
// utime moved the supervisor's clock to ~1000 s; one LEG_COMMAND stamped INT64_MAX made lockstep
// stop waiting; loop statistics showed a period of 9.2e18 us.
//
// Offer(utime) accepts and moves the clock when
//   - it is the first stamp (the clock is established by it),
//   - it is within the tolerance (default 1 s) of the clock, ahead or behind (one behind is
//     accepted but never moves the clock back),
//   - or it is the third of consecutive rejected stamps that advance consistently (each after,
//     and within the tolerance of, the one before): the driver's clock really jumped (this
//     process was stopped for a while) or restarted at 0 (the simulator on RESET and
//     LOAD_SCENARIO, sim/DRIVER_CONTRACT.md, "Clock"), and three messages in a row agree on it.
//     A single stamp near zero is not a restart, nor are repeats of one stamp: garbage stamped 0
//     at 100 Hz, between camera frames at 15 Hz, reset the detector's clock.
// Anything else is rejected with a reason and counted, and the clock does not move.
// Every bus::Bus has one (Bus::clock()); Subscriber<robot_state_t> and Subscriber<camera_frame_t>
// offer every stamp to it, so a process's controllers, schedulers and loop statistics never see
// a rejected stamp.
#include <cstdint>
#include <string>

namespace quadsag::bus {

inline constexpr int64_t kDefaultClockToleranceUs = 1'000'000;
// Consecutive consistent stamps a clock needs to take a restart or a jump: the first
// kClockRestartStamps - 1 stamps of a restarted driver are refused by every process.
inline constexpr int kClockRestartStamps = 3;

class RobotClock {
 public:
  explicit RobotClock(int64_t tolerance_us = kDefaultClockToleranceUs)
      : tolerance_us_(tolerance_us) {}

  // True when `utime` is accepted (the clock moves to it); false with *why (if not null).
  bool Offer(int64_t utime, std::string* why);
  // True when `utime` of some other input is within the tolerance of the clock (always before
  // the clock is established); false with *why. Does not move the clock.
  bool Check(int64_t utime, std::string* why) const;
  // True when `utime` is within the tolerance of stamps the clock refused but may take on the
  // next ones (a restart or jump it is part way through taking).
  bool Pending(int64_t utime) const { return candidate_count_ > 0 && Near(utime, candidate_us_); }

  bool established() const { return established_; }
  int64_t now_us() const { return now_us_; }
  int64_t tolerance_us() const { return tolerance_us_; }
  void set_tolerance_us(int64_t tolerance_us) { tolerance_us_ = tolerance_us; }
  int64_t rejected() const { return rejected_; }
  int64_t restarts() const { return restarts_; }
  int64_t jumps() const { return jumps_; }  // re-established after a consistent jump
  // Around the latest restart or jump: the clock before it, and the stamp it was taken at.
  int64_t previous_us() const { return previous_us_; }
  int64_t restarted_at_us() const { return restarted_at_us_; }

 private:
  bool Near(int64_t a, int64_t b) const;
  void Explain(int64_t utime, std::string* why) const;

  int64_t tolerance_us_;
  bool established_ = false;
  int64_t now_us_ = 0;
  int64_t candidate_us_ = 0;  // the last rejected stamp, while they advance consistently
  int candidate_count_ = 0;
  int64_t rejected_ = 0;
  int64_t restarts_ = 0;
  int64_t jumps_ = 0;
  int64_t previous_us_ = 0;
  int64_t restarted_at_us_ = 0;
};

}  // namespace quadsag::bus
