// The driver contract's checks (sim/DRIVER_CONTRACT.md) as accumulators without I/O: feed them
// what a driver publishes (with the wall-clock receive time) and read a report per check.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quadsag/camera_codec/codec.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/robot_state_t.hpp"

namespace quadsag::driver_check {

struct CheckOptions {
  double state_rate_hz = 1000;  // ROBOT_STATE, wall clock and robot clock
  std::vector<double> camera_fps = {15, 30};
  double rate_tolerance = 0.10;        // relative, on the wall-clock rates
  double watchdog_timeout_s = 0.05;    // commands older than this: damping
  double watchdog_margin_s = 0.01;     // allowed lateness of the switch to damping
  double intrinsics_tolerance = 0.05;  // pixels, against the robot description's modes
  std::string driver_name = "sim";     // its HEARTBEAT process name
  double estop_latency_s = 0.010;      // ENGAGE -> both subsystems in damping, robot time
  bool IsValid(std::string* error) const;
};

struct CheckResult {
  std::string name;
  bool passed = false;
  std::string detail;
};

// Accumulates the passive part: rates, clocks, sizes, ranges, intrinsics, heartbeat.
class ContractObserver {
 public:
  ContractObserver(const model::RobotDescription& robot, const CheckOptions& options);

  void OnState(const robot_state_t& state, int64_t wall_us);
  void OnCamera(const camera_frame_t& frame, int64_t wall_us);
  void OnHeartbeat(const heartbeat_t& heartbeat, int64_t wall_us);
  void OnUndecodable(const std::string& channel, const std::string& why);

  std::vector<CheckResult> Results() const;

 private:
  struct Stream {
    int64_t count = 0;
    int64_t first_wall_us = 0, last_wall_us = 0;
    int64_t first_utime = 0, last_utime = 0;
    int64_t non_increasing = 0;
    std::string first_non_increasing;
    std::vector<int64_t> deltas_us;  // robot clock
    void Add(int64_t utime, int64_t wall_us);
  };
  CheckResult Rate(const std::string& name, const Stream& s,
                   const std::vector<double>& rates_hz) const;
  void Bad(std::vector<std::string>* list, int64_t* count, const std::string& what);

  const model::RobotDescription& robot_;
  CheckOptions options_;
  Stream state_, camera_, heartbeat_;
  int64_t bad_states_ = 0, bad_frames_ = 0, bad_intrinsics_ = 0, undecodable_ = 0;
  camera_codec::FrameDecoder decoder_;  // a compressed frame must decode
  std::vector<std::string> state_problems_, frame_problems_, intrinsics_problems_, decode_problems_;
  int64_t frames_with_intrinsics_ = 0;
};

// The active part: while commands flow the subsystem must be COMMANDED; after the last one it
// must switch to DAMPING within watchdog_timeout_s (+ margin) of robot time.
class WatchdogObserver {
 public:
  WatchdogObserver(std::string subsystem, const CheckOptions& options)
      : subsystem_(std::move(subsystem)), options_(options) {}
  void OnCommandSent(int64_t utime);  // stamped with the state it answers
  void OnStopped() { stopped_ = true; }
  void OnMode(int64_t utime, int8_t mode);
  bool Done() const;  // damping seen after the stop, or long enough to tell
  CheckResult Result() const;

 private:
  std::string subsystem_;
  CheckOptions options_;
  int64_t first_command_utime_ = -1, last_command_utime_ = -1;
  int64_t first_commanded_utime_ = -1;
  int64_t damping_while_commanded_ = 0;
  int64_t damping_utime_ = -1;
  int64_t last_state_utime_ = -1;
  bool stopped_ = false;
};

// The E-stop (contract, "E-stop"): with commands flowing, an ENGAGE must put both subsystems in
// MODE_DAMPING within estop_latency_s of robot time and keep them there however many commands
// arrive; the driver repeats ENGAGE while latched; a RESET is answered with RELEASED, after
// which commands are obeyed again (MODE_COMMANDED).
class EstopObserver {
 public:
  explicit EstopObserver(const CheckOptions& options) : options_(options) {}
  // Robot time of the latest state when the check sent ENGAGE / RESET.
  void OnEngageSent(int64_t utime) { engage_utime_ = utime; }
  void OnResetSent(int64_t utime) { reset_utime_ = utime; }
  void OnMode(int64_t utime, int8_t leg_mode, int8_t arm_mode);
  void OnEstop(const estop_t& m);  // every ESTOP message seen
  bool engaged_seen() const { return damping_utime_ >= 0; }
  bool released_seen() const { return released_ && commanded_again_utime_ >= 0; }
  std::vector<CheckResult> Results() const;

 private:
  CheckOptions options_;
  int64_t engage_utime_ = -1, reset_utime_ = -1;
  int64_t damping_utime_ = -1;          // first state with both subsystems damping after ENGAGE
  int64_t commanded_while_latched_ = 0;  // states in MODE_COMMANDED between damping and RESET
  int64_t latched_until_utime_ = -1;     // the latest damping state before the RESET
  int64_t commanded_again_utime_ = -1;   // first MODE_COMMANDED state after RESET
  int64_t repeats_ = 0;                  // ENGAGE from the driver
  bool released_ = false;                // RELEASED from the driver
};

}  // namespace quadsag::driver_check
