#pragma once
// The LCM bus behind a small interface: processes open one Bus, create typed Publishers and
// Subscribers on it, and pump it from their main loop. Unit tests use "memq://", log replay feeds
// decoded messages straight into the same step functions.
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>

#include "quadsag/bus/auth.hpp"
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

// The environment variable that names the bus key file (quadsag/bus/auth.hpp); the launcher sets
// it for every process of a graph with `bus_key_file`.
inline constexpr const char* kBusKeyFileEnv = "QUADSAG_BUS_KEY_FILE";

struct BusOptions {
  // Key file of an authenticated bus; empty: the one kBusKeyFileEnv names, if any (never for a
  // memq:// bus: in-process tests and replays stay open unless given a key here).
  std::string key_file;
  // Ignore kBusKeyFileEnv: an open bus unless key_file is set (tests, and the fault injector,
  // which must not sign what it forges).
  bool ignore_environment = false;
  // Name the source id is made from; empty: QUADSAG_PROCESS_NAME, else the program's name.
  std::string process_name;
};

class Bus {
 public:
  // Returns nullptr and sets *error when LCM cannot be initialised for `url`.
  // With a key file (options or environment) that cannot be loaded, the reason is in *error.
  static std::unique_ptr<Bus> Open(const std::string& url, std::string* error);
  static std::unique_ptr<Bus> Open(const std::string& url, const BusOptions& options,
                                   std::string* error);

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
  // This process's sender identity and, on an authenticated bus, its key.
  BusAuth& auth() { return *auth_; }
  const BusAuth& auth() const { return *auth_; }

 private:
  Bus(const std::string& url, std::unique_ptr<BusAuth> auth)
      : lcm_(url), url_(url), auth_(std::move(auth)) {}
  lcm::LCM lcm_;
  std::string url_;
  RobotClock clock_;
  std::unique_ptr<BusAuth> auth_;
};

}  // namespace quadsag::bus
