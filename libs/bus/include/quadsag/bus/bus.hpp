#pragma once
// The LCM bus behind a small interface: processes open one Bus, create typed Publishers and
// Subscribers on it, and pump it from their main loop. Unit tests use "memq://", log replay feeds
// decoded messages straight into the same step functions.
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>

#include "quadsag/bus/clock.hpp"

namespace quadsag::bus {

// Loopback-only by default: ttl=0 keeps multicast on this host. The 4 MB receive buffer
// (clamped by the kernel to net.core.rmem_max) holds several camera frames, so a process busy
// for a few milliseconds does not lose fragments of one.
inline constexpr const char* kDefaultLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

// The URL a process should use: `explicit_url` (command line) if non-empty, else the
// LCM_DEFAULT_URL environment variable, else `config_url`, else kDefaultLcmUrl.
std::string ResolveLcmUrl(const std::string& explicit_url = "", const std::string& config_url = "");

class Bus {
 public:
  // Returns nullptr and sets *error when LCM cannot be initialised for `url`.
  static std::unique_ptr<Bus> Open(const std::string& url, std::string* error);

  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Dispatches pending messages to the subscribers, waiting at most `timeout_ms` for the first.
  // Returns the number of messages handled (0 on timeout), or -1 on an LCM error.
  int Handle(int timeout_ms);
  // Handles everything already queued without blocking; returns the count, -1 on error.
  int HandleAvailable(int max_messages = 1 << 20);
  // File descriptor that becomes readable when messages are pending (for poll/select).
  int fileno() { return lcm_.getFileno(); }

  const std::string& url() const { return url_; }
  lcm::LCM& lcm() { return lcm_; }
  // The robot clock of this process, kept from ROBOT_STATE and CAMERA (quadsag/bus/clock.hpp).
  RobotClock& clock() { return clock_; }
  const RobotClock& clock() const { return clock_; }

 private:
  explicit Bus(const std::string& url) : lcm_(url), url_(url) {}
  lcm::LCM lcm_;
  std::string url_;
  RobotClock clock_;
};

}  // namespace quadsag::bus
