// quadsag_estop: the operator's E-stop on the bus (sim/DRIVER_CONTRACT.md, "E-stop").
//   quadsag_estop [--reason TEXT]   ENGAGE, confirmed by the driver's repeat
//   quadsag_estop --reset           RESET until the driver answers RELEASED
// This is a software stop on a best-effort bus: it adds to, and never replaces, the robot's
// hardware E-stop.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace {

constexpr char kUsage[] =
    R"(usage: quadsag_estop [--reset] [--reason TEXT] [--driver-name NAME] [--timeout S]
                     [--lcm-url URL] [--key FILE]

Without --reset: sends ESTOP ENGAGE (three times, 10 ms apart) and waits up to --timeout s
(default 1) for the driver (--driver-name, default sim) to repeat it, which says it latched:
the robot is in joint damping until a reset. With --reset: sends RESET every 100 ms until the
driver answers RELEASED; the processes then start over (a fresh search, a stand).
On an authenticated bus (--key, default $QUADSAG_BUS_KEY_FILE) the RESET is signed; an unsigned
one is refused, while an ENGAGE is obeyed signed or not.
Exit status: 0 confirmed by the driver, 3 sent but no driver answered within the timeout,
2 bad usage or no bus.
)";

int Usage(const std::string& why) {
  std::fprintf(stderr, "quadsag_estop: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int64_t Now() { return quadsag::bus::WallClockRate::NowMonotonicUs(); }

}  // namespace

int main(int argc, char** argv) {
  namespace bus = quadsag::bus;
  using quadsag::estop_t;
  bool reset = false;
  std::string reason, url, driver = "sim", key_file;
  double timeout_s = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--reset") {
      reset = true;
      continue;
    }
    if (a != "--reason" && a != "--lcm-url" && a != "--driver-name" && a != "--timeout" &&
        a != "--key")
      return Usage("unknown argument '" + a + "'");
    if (i + 1 >= argc) return Usage(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--reason") {
      if (v.size() > 256) return Usage("--reason is longer than 256 bytes");
      reason = v;
    } else if (a == "--lcm-url") {
      url = v;
    } else if (a == "--key") {
      key_file = v;
    } else if (a == "--driver-name") {
      if (v.empty() || v.size() > 64) return Usage("--driver-name must be 1..64 bytes");
      driver = v;
    } else {
      char* end = nullptr;
      timeout_s = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !std::isfinite(timeout_s) || timeout_s <= 0 || timeout_s > 3600)
        return Usage("--timeout needs a number of seconds in (0, 3600]");
    }
  }
  std::string error;
  bus::BusOptions options;
  options.key_file = key_file;
  auto b = bus::Bus::Open(bus::ResolveLcmUrl(url), options, &error);
  if (!b) {
    std::fprintf(stderr, "quadsag_estop: %s\n", error.c_str());
    return 2;
  }
  char host[64] = "?";
  gethostname(host, sizeof(host) - 1);
  const std::string source = ("sag estop@" + std::string(host)).substr(0, 64);
  bus::Estop estop(*b, bus::EstopRole::kNode, source);
  bool engaged_by_driver = false, released = false;
  bus::Subscriber<estop_t> answers(*b, bus::channels::kEstop, 64, [&](const estop_t& m) {
    if (m.source != driver) return;
    engaged_by_driver |= m.command == estop_t::ENGAGE;
    released |= m.command == estop_t::RELEASED;
  });
  const int64_t deadline = Now() + static_cast<int64_t>(timeout_s * 1e6);
  int64_t next_send = 0;
  int sent = 0;
  while (Now() < deadline && !(reset ? released : engaged_by_driver)) {
    if (Now() >= next_send && (reset || sent < 3)) {
      if (!estop.Send(reset ? estop_t::RESET : estop_t::ENGAGE, reason)) {
        std::fprintf(stderr, "quadsag_estop: could not send on %s\n", b->url().c_str());
        return 2;
      }
      ++sent;
      next_send = Now() + (reset ? 100'000 : 10'000);
    }
    b->Handle(5);
  }
  if (reset) {
    if (released) {
      std::printf("E-stop released by '%s'\n", driver.c_str());
      return 0;
    }
    std::printf("E-stop RESET sent %d times; no RELEASED from '%s' within %.1f s\n", sent,
                driver.c_str(), timeout_s);
    return 3;
  }
  if (engaged_by_driver) {
    std::printf("E-stop engaged: '%s' latched it (damping until tools/sag estop --reset)\n",
                driver.c_str());
    return 0;
  }
  std::printf("E-stop ENGAGE sent %d times; '%s' did not confirm within %.1f s\n", sent,
              driver.c_str(), timeout_s);
  return 3;
}
