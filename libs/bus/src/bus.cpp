#include "quadsag/bus/bus.hpp"

#include <cstdlib>

namespace quadsag::bus {

std::string ResolveLcmUrl(const std::string& explicit_url, const std::string& config_url) {
  if (!explicit_url.empty()) return explicit_url;
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env != nullptr && env[0] != '\0')
    return env;
  if (!config_url.empty()) return config_url;
  return kDefaultLcmUrl;
}

std::unique_ptr<Bus> Bus::Open(const std::string& url, std::string* error) {
  std::unique_ptr<Bus> bus(new Bus(url));
  if (!bus->lcm_.good()) {
    if (error) *error = "cannot open the LCM bus at '" + url + "'";
    return nullptr;
  }
  return bus;
}

int Bus::Handle(int timeout_ms) {
  const int rc = lcm_.handleTimeout(timeout_ms);
  if (rc <= 0) return rc;
  return 1 + HandleAvailable();
}

int Bus::HandleAvailable(int max_messages) {
  int handled = 0;
  while (handled < max_messages) {
    const int rc = lcm_.handleTimeout(0);
    if (rc < 0) return -1;
    if (rc == 0) break;
    ++handled;
  }
  return handled;
}

}  // namespace quadsag::bus
