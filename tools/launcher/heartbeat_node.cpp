// quadsag_heartbeat_node: publishes HEARTBEAT at a fixed rate under a given name. A stand-in
// process for launcher tests and the pre-simulator demo; its flags fake the misbehaviours a
// launcher must handle (late start, crash, ignoring SIGINT).
#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/heartbeat_t.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadsag_heartbeat_node --name NAME [options]
  --rate HZ          heartbeats per second (default 5, at most 1000)
  --delay-s S        wait S seconds before the first heartbeat (a slow start)
  --exit-after S     exit after S seconds (a crash, with --exit-code)
  --exit-code C      exit status for --exit-after (default 1)
  --ignore-sigint    ignore SIGINT (tests the launcher's SIGKILL escalation)
The bus comes from LCM_DEFAULT_URL.
)";

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

double MonoS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int64_t WallUs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

bool ParseSeconds(const char* text, double lo, double hi, double* out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
    return false;
  *out = v;
  return true;
}

// Sleeps until `until` (monotonic seconds) or a stop signal.
void SleepUntil(double until) {
  while (!g_stop) {
    const double left = until - MonoS();
    if (left <= 0) return;
    timespec ts{static_cast<time_t>(left), static_cast<long>((left - std::floor(left)) * 1e9)};
    nanosleep(&ts, nullptr);  // a signal interrupts it
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string name;
  double rate = 5, delay = 0, exit_after = -1, exit_code = 1;
  bool ignore_sigint = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    bool ok = true;
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--ignore-sigint") {
      ignore_sigint = true;
      continue;
    } else if (!v) {
      ok = false;
    } else if (arg == "--name") {
      name = v;
    } else if (arg == "--rate") {
      ok = ParseSeconds(v, 0.01, 1000, &rate);
    } else if (arg == "--delay-s") {
      ok = ParseSeconds(v, 0, 3600, &delay);
    } else if (arg == "--exit-after") {
      ok = ParseSeconds(v, 0, 1e6, &exit_after);
    } else if (arg == "--exit-code") {
      ok = ParseSeconds(v, 0, 255, &exit_code) && exit_code == std::floor(exit_code);
    } else {
      std::fprintf(stderr, "quadsag_heartbeat_node: unknown option '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
    if (!ok) {
      std::fprintf(stderr, "quadsag_heartbeat_node: bad or missing value for %s\n%s", arg.c_str(),
                   kUsage);
      return 2;
    }
    ++i;
  }
  if (name.empty()) {
    std::fprintf(stderr, "quadsag_heartbeat_node: --name is required\n%s", kUsage);
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = OnSignal;  // no SA_RESTART: the sleep must wake up
  sigaction(SIGTERM, &sa, nullptr);
  if (ignore_sigint) {
    signal(SIGINT, SIG_IGN);
  } else {
    sigaction(SIGINT, &sa, nullptr);
  }

  // Through the project's bus: on a keyed graph ($QUADSAG_BUS_KEY_FILE) it signs like any node.
  std::string error;
  auto bus = quadsag::bus::Bus::Open(quadsag::bus::ResolveLcmUrl(), &error);
  if (bus == nullptr) {
    std::fprintf(stderr, "%s: %s (LCM_DEFAULT_URL=%s)\n", name.c_str(), error.c_str(),
                 std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : "");
    return 3;
  }
  quadsag::bus::Publisher<quadsag::heartbeat_t> heartbeats(*bus, "HEARTBEAT", 1024);
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);

  const double t0 = MonoS();
  std::printf("%s: pid %d started at mono %.6f%s\n", name.c_str(), getpid(), t0,
              ignore_sigint ? " (ignoring SIGINT)" : "");
  std::fflush(stdout);
  SleepUntil(t0 + delay);

  quadsag::heartbeat_t hb{};
  hb.process = name;
  hb.host = host;
  hb.pid = getpid();
  hb.state = quadsag::heartbeat_t::RUNNING;
  hb.num_counters = 0;
  const double period = 1.0 / rate;
  double next = MonoS();
  while (!g_stop) {
    const double now = MonoS();
    if (exit_after >= 0 && now - t0 >= exit_after) {
      std::printf("%s: exiting with status %d as asked\n", name.c_str(),
                  static_cast<int>(exit_code));
      std::fflush(stdout);
      return static_cast<int>(exit_code);
    }
    hb.wall_utime = WallUs();
    if (!heartbeats.Publish(hb)) {
      std::fprintf(stderr, "%s: publish failed: %s\n", name.c_str(),
                   heartbeats.last_error().c_str());
    }
    if (hb.ticks == 0) {
      std::printf("%s: first heartbeat at mono %.6f\n", name.c_str(), now);
      std::fflush(stdout);
    }
    ++hb.ticks;
    next += period;
    double until = next;
    if (exit_after >= 0) until = std::min(until, t0 + exit_after);
    SleepUntil(until);
  }
  hb.state = quadsag::heartbeat_t::STOPPING;
  hb.wall_utime = WallUs();
  heartbeats.Publish(hb);
  std::printf("%s: stopping after %lld heartbeats\n", name.c_str(),
              static_cast<long long>(hb.ticks));
  return 0;
}
