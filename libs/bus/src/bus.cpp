#include "quadsag/bus/bus.hpp"

#include <errno.h>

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
  return Open(url, BusOptions{}, error);
}

std::unique_ptr<Bus> Bus::Open(const std::string& url, const BusOptions& options,
                               std::string* error) {
  std::string key_file = options.key_file;
  // An in-process memq bus (tests, replay) is never keyed from the environment.
  if (key_file.empty() && !options.ignore_environment && url.rfind("memq://", 0) != 0) {
    if (const char* env = std::getenv(kBusKeyFileEnv); env != nullptr) key_file = env;
  }
  std::optional<BusKey> key;
  if (!key_file.empty()) {
    BusKey k{};
    std::string why;
    if (!LoadBusKey(key_file, &k, &why)) {
      if (error) *error = "authenticated bus: " + why;
      return nullptr;
    }
    key = k;
  }
  std::string name = options.process_name;
  if (name.empty()) {
    const char* env = std::getenv("QUADSAG_PROCESS_NAME");
    name = env != nullptr && env[0] != '\0' ? env : program_invocation_short_name;
  }
  std::unique_ptr<Bus> bus(new Bus(url, std::make_unique<BusAuth>(MakeSourceId(name), key)));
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
