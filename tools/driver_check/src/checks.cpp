#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quadsag/bus/validate.hpp"

namespace quadsag::driver_check {

namespace {

constexpr std::size_t kMaxExamples = 3;

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c, d);
  return text;
}

std::string JoinExamples(const std::vector<std::string>& list, int64_t count) {
  std::string text;
  for (const std::string& s : list) text += (text.empty() ? "" : "; ") + s;
  if (count > static_cast<int64_t>(list.size())) {
    text += "; ... (" + std::to_string(count) + " in all)";
  }
  return text;
}

double Median(std::vector<int64_t> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return static_cast<double>(v[v.size() / 2]);
}

}  // namespace

bool CheckOptions::IsValid(std::string* error) const {
  if (!(state_rate_hz > 0) || camera_fps.empty() || !(rate_tolerance > 0 && rate_tolerance < 1) ||
      !(watchdog_timeout_s > 0) || !(watchdog_margin_s >= 0) || !(intrinsics_tolerance >= 0)) {
    *error = "rates and timeouts must be positive, the rate tolerance in (0, 1)";
    return false;
  }
  for (double fps : camera_fps) {
    if (!(fps > 0)) {
      *error = "camera rates must be positive";
      return false;
    }
  }
  return true;
}

void ContractObserver::Stream::Add(int64_t utime, int64_t wall_us) {
  if (count == 0) {
    first_wall_us = wall_us;
    first_utime = utime;
  } else {
    if (utime <= last_utime) {
      if (non_increasing++ == 0) {
        first_non_increasing = std::to_string(last_utime) + " -> " + std::to_string(utime) + " us";
      }
    } else {
      deltas_us.push_back(utime - last_utime);
    }
  }
  last_wall_us = wall_us;
  last_utime = utime;
  ++count;
}

ContractObserver::ContractObserver(const model::RobotDescription& robot,
                                   const CheckOptions& options)
    : robot_(robot), options_(options) {}

void ContractObserver::Bad(std::vector<std::string>* list, int64_t* count,
                           const std::string& what) {
  if (list->size() < kMaxExamples) list->push_back(what);
  ++*count;
}

void ContractObserver::OnState(const robot_state_t& s, int64_t wall_us) {
  state_.Add(s.utime, wall_us);
  std::string why;
  const std::string at = "t = " + Format("%.3f", 1e-6 * static_cast<double>(s.utime)) + " s: ";
  if (!bus::Validate(s, &why)) {
    Bad(&state_problems_, &bad_states_, at + why);
    return;
  }
  // Joint positions inside the description's limits (a little slack for contact softness).
  constexpr double kSlack = 0.05;
  const auto& legs = robot_.legs.legs;
  for (std::size_t leg = 0; leg < legs.size() && leg < 4; ++leg) {
    const model::JointLimitDescription* limits[3] = {&legs[leg].haa_limit, &legs[leg].hfe_limit,
                                                     &legs[leg].kfe_limit};
    for (int j = 0; j < 3; ++j) {
      const double q = s.leg_q[3 * leg + j];
      if (q < limits[j]->lower - kSlack || q > limits[j]->upper + kSlack) {
        Bad(&state_problems_, &bad_states_,
            at + "leg_q[" + std::to_string(3 * leg + j) + "] = " + Format("%.3f", q) +
                " rad outside [" + Format("%.3f, %.3f", limits[j]->lower, limits[j]->upper) + "]");
        return;
      }
    }
  }
  for (std::size_t j = 0; j < robot_.arm.joints.size() && j < 7; ++j) {
    const auto& limit = robot_.arm.joints[j].limit;
    if (limit && (s.arm_q[j] < limit->lower - kSlack || s.arm_q[j] > limit->upper + kSlack)) {
      Bad(&state_problems_, &bad_states_,
          at + "arm_q[" + std::to_string(j) + "] = " + Format("%.3f", s.arm_q[j]) +
              " rad outside its limits");
      return;
    }
  }
  if (s.gripper_opening < -1e-3 || s.gripper_opening > 0.086) {
    Bad(&state_problems_, &bad_states_,
        at + "gripper_opening = " + Format("%.4f", s.gripper_opening) + " m outside [0, 0.085]");
  }
}

void ContractObserver::OnCamera(const camera_frame_t& f, int64_t wall_us) {
  camera_.Add(f.utime, wall_us);
  std::string why;
  const std::string at = "frame " + std::to_string(f.frame_id) + ": ";
  if (!bus::Validate(f, &why)) {
    Bad(&frame_problems_, &bad_frames_, at + why);
    return;
  }
  if (static_cast<int64_t>(f.color.size()) != f.color_size ||
      static_cast<int64_t>(f.depth.size()) != f.depth_size) {
    Bad(&frame_problems_, &bad_frames_, at + "image byte counts differ from color_size/depth_size");
    return;
  }
  // A compressed frame must decode to its intrinsics' images, not only carry valid headers.
  if (!camera_codec::IsRaw(f) && decoder_.Raw(f, &why) == nullptr) {
    Bad(&frame_problems_, &bad_frames_, at + "does not decode: " + why);
    return;
  }
  const camera_intrinsics_t& k = f.color_intrinsics;
  if (k.fx <= 0 || k.fy <= 0 || k.width <= 0 || k.height <= 0) {
    Bad(&intrinsics_problems_, &bad_intrinsics_, at + "no colour intrinsics (zero fx/fy/size)");
    return;
  }
  ++frames_with_intrinsics_;
  const model::CameraIntrinsics* mode = robot_.camera.FindMode(k.width, k.height);
  const double tol = options_.intrinsics_tolerance;
  if (mode == nullptr) {
    Bad(&intrinsics_problems_, &bad_intrinsics_,
        at + std::to_string(k.width) + "x" + std::to_string(k.height) +
            " is not a mode of the robot description's camera");
  } else if (std::fabs(mode->fx - k.fx) > tol || std::fabs(mode->fy - k.fy) > tol ||
             std::fabs(mode->cx - k.cx) > tol || std::fabs(mode->cy - k.cy) > tol) {
    Bad(&intrinsics_problems_, &bad_intrinsics_,
        at + "intrinsics " + Format("fx %.3f fy %.3f cx %.3f cy %.3f", k.fx, k.fy, k.cx, k.cy) +
            " differ from the description's " +
            Format("fx %.3f fy %.3f cx %.3f cy %.3f", mode->fx, mode->fy, mode->cx, mode->cy));
  }
}

void ContractObserver::OnHeartbeat(const heartbeat_t& h, int64_t wall_us) {
  if (h.process == options_.driver_name) heartbeat_.Add(h.wall_utime, wall_us);
}

void ContractObserver::OnUndecodable(const std::string& channel, const std::string& why) {
  Bad(&decode_problems_, &undecodable_, channel + ": " + why);
}

CheckResult ContractObserver::Rate(const std::string& name, const Stream& s,
                                   const std::vector<double>& rates_hz) const {
  CheckResult r{name + " rate", false, ""};
  if (s.count < 3) {
    r.detail = std::to_string(s.count) + " messages received: no " + name + " from the driver";
    return r;
  }
  const double wall_s = 1e-6 * static_cast<double>(s.last_wall_us - s.first_wall_us);
  const double wall_hz = wall_s > 0 ? static_cast<double>(s.count - 1) / wall_s : 0;
  const double period_us = Median(s.deltas_us);
  const double clock_hz = period_us > 0 ? 1e6 / period_us : 0;
  std::string expected;
  for (double hz : rates_hz) {
    expected += (expected.empty() ? "" : " or ") + Format("%g", hz);
    const bool wall_ok = std::fabs(wall_hz - hz) <= options_.rate_tolerance * hz;
    // The robot clock is exact in a simulator; a hardware clock jitters by a few percent.
    const bool clock_ok = std::fabs(clock_hz - hz) <= 0.05 * hz;
    r.passed |= wall_ok && clock_ok;
  }
  r.detail = Format("%.1f Hz (wall clock), median period %.3f ms (robot clock), %.0f messages",
                    wall_hz, period_us * 1e-3, static_cast<double>(s.count)) +
             "; expected " + expected + " Hz +- " + Format("%.0f%%", 100 * options_.rate_tolerance);
  return r;
}

std::vector<CheckResult> ContractObserver::Results() const {
  std::vector<CheckResult> out;
  out.push_back(Rate("ROBOT_STATE", state_, {options_.state_rate_hz}));
  out.push_back(Rate("CAMERA", camera_, options_.camera_fps));
  {
    CheckResult r{"HEARTBEAT rate", false, ""};
    const double span_s =
        1e-6 * static_cast<double>(heartbeat_.last_wall_us - heartbeat_.first_wall_us);
    const double hz =
        heartbeat_.count > 1 && span_s > 0 ? static_cast<double>(heartbeat_.count - 1) / span_s : 0;
    r.passed = heartbeat_.count >= 2 && hz >= 0.9 && hz <= 11;
    r.detail = std::to_string(heartbeat_.count) + " heartbeats from '" + options_.driver_name +
               "', " + Format("%.2f Hz", hz) + "; expected 1-10 Hz";
    out.push_back(r);
  }
  for (const auto* pair : {&state_, &camera_}) {
    const bool is_state = pair == &state_;
    CheckResult r{std::string(is_state ? "ROBOT_STATE" : "CAMERA") + " utime monotonic", false, ""};
    r.passed = pair->count > 0 && pair->non_increasing == 0;
    r.detail = pair->count == 0 ? "no messages"
               : pair->non_increasing == 0
                   ? "strictly increasing over " + std::to_string(pair->count) + " messages"
                   : std::to_string(pair->non_increasing) + " steps back or repeated, first " +
                         pair->first_non_increasing;
    out.push_back(r);
  }
  out.push_back({"ROBOT_STATE sizes and ranges", state_.count > 0 && bad_states_ == 0,
                 state_.count == 0 ? "no messages"
                 : bad_states_ == 0
                     ? "all " + std::to_string(state_.count) +
                           " valid (finite, unit quaternions, joint limits, modes, forces)"
                     : JoinExamples(state_problems_, bad_states_)});
  out.push_back({"CAMERA sizes and ranges", camera_.count > 0 && bad_frames_ == 0,
                 camera_.count == 0 ? "no frames"
                 : bad_frames_ == 0 ? "all " + std::to_string(camera_.count) +
                                          " valid (image sizes, encodings, depth range, poses)"
                                    : JoinExamples(frame_problems_, bad_frames_)});
  out.push_back({"CAMERA intrinsics", frames_with_intrinsics_ > 0 && bad_intrinsics_ == 0,
                 frames_with_intrinsics_ == 0 && bad_intrinsics_ == 0 ? "no frame with intrinsics"
                 : bad_intrinsics_ == 0
                     ? "present and equal to the robot description's mode in all " +
                           std::to_string(frames_with_intrinsics_) + " frames"
                     : JoinExamples(intrinsics_problems_, bad_intrinsics_)});
  if (undecodable_ > 0) {
    out.push_back({"decoding", false, JoinExamples(decode_problems_, undecodable_)});
  }
  return out;
}

void WatchdogObserver::OnCommandSent(int64_t utime) {
  if (first_command_utime_ < 0) first_command_utime_ = utime;
  last_command_utime_ = utime;
}

void WatchdogObserver::OnMode(int64_t utime, int8_t mode) {
  last_state_utime_ = utime;
  if (first_command_utime_ < 0 || utime <= first_command_utime_) return;
  if (!stopped_ || utime <= last_command_utime_) {
    if (mode == robot_state_t::MODE_COMMANDED && first_commanded_utime_ < 0) {
      first_commanded_utime_ = utime;
    }
    // Once commanded, damping while commands keep coming is a false trip.
    if (mode != robot_state_t::MODE_COMMANDED && first_commanded_utime_ >= 0) {
      ++damping_while_commanded_;
    }
    return;
  }
  if (mode == robot_state_t::MODE_DAMPING && damping_utime_ < 0) damping_utime_ = utime;
}

bool WatchdogObserver::Done() const {
  if (damping_utime_ >= 0) return true;
  const auto limit_us = static_cast<int64_t>(1e6 * (10 * options_.watchdog_timeout_s + 0.2));
  return stopped_ && last_state_utime_ - last_command_utime_ > limit_us;
}

CheckResult WatchdogObserver::Result() const {
  CheckResult r{subsystem_ + " watchdog", false, ""};
  const std::string mode_field = subsystem_ == "legs" ? "leg_mode" : "arm_mode";
  const double timeout = options_.watchdog_timeout_s;
  if (first_command_utime_ < 0) {
    r.detail = "no state was answered with a command (no ROBOT_STATE?)";
  } else if (first_commanded_utime_ < 0) {
    r.detail = mode_field + " never reported MODE_COMMANDED while commands were sent";
  } else if (damping_while_commanded_ > 0) {
    r.detail = mode_field + " left MODE_COMMANDED " + std::to_string(damping_while_commanded_) +
               " times while fresh commands arrived";
  } else if (damping_utime_ < 0) {
    r.detail = "no MODE_DAMPING " +
               Format("%.3f", 1e-6 * static_cast<double>(last_state_utime_ - last_command_utime_)) +
               " s after the last command: the driver does not go to damping when commands stop "
               "(contract: after " +
               Format("%.3f", timeout) + " s)";
  } else {
    const double delay = 1e-6 * static_cast<double>(damping_utime_ - last_command_utime_);
    r.passed = delay >= timeout - options_.watchdog_margin_s &&
               delay <= timeout + options_.watchdog_margin_s;
    r.detail = "MODE_DAMPING " + Format("%.3f", delay) + " s after the last command (contract: " +
               Format("%.3f s +- %.3f s", timeout, options_.watchdog_margin_s) + ")";
  }
  return r;
}

void EstopObserver::OnMode(int64_t utime, int8_t leg_mode, int8_t arm_mode) {
  if (engage_utime_ < 0 || utime <= engage_utime_) return;
  const bool damping =
      leg_mode == robot_state_t::MODE_DAMPING && arm_mode == robot_state_t::MODE_DAMPING;
  if (reset_utime_ < 0 || utime <= reset_utime_) {
    if (damping && damping_utime_ < 0) damping_utime_ = utime;
    if (damping_utime_ >= 0) {
      if (damping) latched_until_utime_ = utime;
      if (leg_mode == robot_state_t::MODE_COMMANDED || arm_mode == robot_state_t::MODE_COMMANDED)
        ++commanded_while_latched_;
    }
    return;
  }
  if (commanded_again_utime_ < 0 && leg_mode == robot_state_t::MODE_COMMANDED &&
      arm_mode == robot_state_t::MODE_COMMANDED)
    commanded_again_utime_ = utime;
}

void EstopObserver::OnEstop(const estop_t& m) {
  if (m.source != options_.driver_name) return;
  if (m.command == estop_t::ENGAGE && engage_utime_ >= 0) ++repeats_;
  if (m.command == estop_t::RELEASED && reset_utime_ >= 0) released_ = true;
}

std::vector<CheckResult> EstopObserver::Results() const {
  std::vector<CheckResult> out;
  const double limit = options_.estop_latency_s;
  CheckResult engage{"E-stop engage", false, ""};
  if (engage_utime_ < 0) {
    engage.detail = "the check sent no ENGAGE (no ROBOT_STATE?)";
  } else if (damping_utime_ < 0) {
    engage.detail = "no state with leg_mode and arm_mode MODE_DAMPING after ENGAGE: the driver "
                    "does not obey ESTOP";
  } else {
    const double delay = 1e-6 * static_cast<double>(damping_utime_ - engage_utime_);
    engage.passed = delay <= limit + 1e-9 && commanded_while_latched_ == 0;
    engage.detail = "MODE_DAMPING " + Format("%.3f", delay) + " s after ENGAGE (contract: within " +
                    Format("%.3f", limit) + " s)";
    if (commanded_while_latched_ > 0)
      engage.detail += "; but " + std::to_string(commanded_while_latched_) +
                       " states in MODE_COMMANDED before the RESET: not latched";
    else if (latched_until_utime_ > damping_utime_)
      engage.detail += ", latched " +
                       Format("%.3f", 1e-6 * static_cast<double>(latched_until_utime_ -
                                                                 damping_utime_)) +
                       " s while commands kept coming";
  }
  out.push_back(engage);
  out.push_back({"E-stop repeated", repeats_ > 0,
                 repeats_ > 0 ? std::to_string(repeats_) + " ENGAGE from '" +
                                    options_.driver_name + "' while latched"
                              : "no ENGAGE repeat from '" + options_.driver_name +
                                    "' while latched (contract: 10 Hz)"});
  CheckResult reset{"E-stop reset", false, ""};
  if (reset_utime_ < 0) {
    reset.detail = "the check sent no RESET (the E-stop never engaged)";
  } else if (!released_) {
    reset.detail = "no RELEASED from '" + options_.driver_name + "' after RESET";
  } else if (commanded_again_utime_ < 0) {
    reset.detail = "RELEASED, but commands were not obeyed again (no MODE_COMMANDED)";
  } else {
    reset.passed = true;
    reset.detail = "RELEASED; MODE_COMMANDED " +
                   Format("%.3f", 1e-6 * static_cast<double>(commanded_again_utime_ -
                                                             reset_utime_)) +
                   " s after RESET";
  }
  out.push_back(reset);
  return out;
}

}  // namespace quadsag::driver_check
