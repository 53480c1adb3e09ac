// quadsag_top: what is on the LCM bus right now. Subscribes to every channel and shows, per
// channel, rate, bandwidth, age and type, and per process the latest HEARTBEAT.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bus_stats.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/lcmreflect/decoder.hpp"
#include "types_dir.hpp"

namespace quadsag::top {
namespace {

constexpr char kUsage[] =
    R"(usage: quadsag_top [--once] [--interval S] [--window S] [--types DIR] [--url URL]

Live view of the LCM bus (as `sag top`): per channel the message rate (Hz) and bandwidth (kB/s)
over a sliding window, the age of the last message and the type (from the fingerprint and the
.lcm definitions); per process the latest HEARTBEAT: state, loop period mean/max, compute
mean/p99/max, overruns, drop counters, detail and age.

  --once          listen for one interval, print one table and exit (scripts, tests)
  --interval S    refresh period in seconds (default 1)
  --window S      rate window in seconds (default 2; rates use less until that much has passed)
  --types DIR     folder of .lcm files (default: the installed or source lcmtypes/)
  --url URL       LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)

Press Ctrl-C to quit. Exit status: 0 done, 1 error, 2 bad usage.
)";

std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop = true;
}

int64_t MonotonicMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Options {
  bool once = false;
  double interval_s = 1.0;
  double window_s = 2.0;
  std::string types_dir;
  std::string url;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

double ParseSeconds(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(value > 0.0) || value > 3600.0) {
    throw UsageError(flag + " needs seconds in (0, 3600], got '" + text + "'");
  }
  return value;
}

Options ParseArguments(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      throw UsageError("");
    } else if (arg == "--once") {
      options.once = true;
    } else if (arg == "--interval") {
      options.interval_s = ParseSeconds(arg, value());
    } else if (arg == "--window") {
      options.window_s = ParseSeconds(arg, value());
    } else if (arg == "--types") {
      options.types_dir = value();
    } else if (arg == "--url") {
      options.url = value();
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  return options;
}

class BusMonitor {
 public:
  BusMonitor(const lcmreflect::TypeRegistry& registry, const Options& options, int64_t start_us)
      : registry_(registry), channels_(options.window_s, start_us) {}

  // Through the C API: the C++ wrapper's untyped-subscription template trips UBSan's vptr
  // check (-fsanitize=undefined) on LCM 1.3.1.
  static void OnRawMessage(const lcm_recv_buf_t* buffer, const char* channel, void* user) {
    static_cast<BusMonitor*>(user)->Handle(buffer->data, buffer->data_size, channel);
  }

  void Handle(const void* data, size_t size, const char* channel) {
    const int64_t now_us = MonotonicMicros();
    uint64_t fingerprint = 0;
    std::string type_name = "(too short)";
    if (lcmreflect::PeekFingerprint(data, size, &fingerprint)) {
      type_name = TypeName(fingerprint);
      if (fingerprint == static_cast<uint64_t>(heartbeat_t::getHash())) {
        OnHeartbeat(data, size, now_us);
      }
    }
    channels_.OnMessage(channel, type_name, size, now_us);
  }

  std::string Render(int64_t now_us, const RenderOptions& options) {
    return RenderTables(channels_.Snapshot(now_us), processes_.Rows(), now_us,
                        processes_.rejected(), options);
  }

 private:
  const std::string& TypeName(uint64_t fingerprint) {
    auto found = type_names_.find(fingerprint);
    if (found == type_names_.end()) {
      const lcmreflect::StructDef* type = registry_.FindByFingerprint(fingerprint);
      char unknown[40];
      std::snprintf(unknown, sizeof(unknown), "? 0x%016llx",
                    static_cast<unsigned long long>(fingerprint));
      found = type_names_.emplace(fingerprint, type ? type->full_name : unknown).first;
    }
    return found->second;
  }

  void OnHeartbeat(const void* data, size_t size, int64_t now_us) {
    heartbeat_t heartbeat;
    // Schema-checked and guarded (quadsag/bus/wire.hpp): a malformed heartbeat is counted.
    if (!quadsag::bus::SafeDecode(data, size, &heartbeat, nullptr)) {
      processes_.CountRejected();
      return;
    }
    ProcessStatus status;
    status.process = heartbeat.process;
    status.host = heartbeat.host;
    status.pid = heartbeat.pid;
    status.state = heartbeat.state;
    status.detail = heartbeat.detail;
    status.ticks = heartbeat.ticks;
    status.overruns = heartbeat.overruns;
    status.period_mean_us = heartbeat.period_mean_us;
    status.period_max_us = heartbeat.period_max_us;
    status.compute_mean_us = heartbeat.compute_mean_us;
    status.compute_p99_us = heartbeat.compute_p99_us;
    status.compute_max_us = heartbeat.compute_max_us;
    for (size_t i = 0; i < heartbeat.counter_names.size() && i < heartbeat.counter_values.size();
         ++i) {
      status.counters.emplace_back(heartbeat.counter_names[i], heartbeat.counter_values[i]);
    }
    status.received_us = now_us;
    processes_.Update(std::move(status));
  }

  const lcmreflect::TypeRegistry& registry_;
  ChannelStatistics channels_;
  ProcessTable processes_;
  std::map<uint64_t, std::string> type_names_;
};

int Run(const Options& options) {
  const lcmreflect::TypeRegistry registry = logtools::LoadTypes(options.types_dir, nullptr);
  lcm::LCM lcm(options.url);
  if (!lcm.good()) {
    throw std::runtime_error("cannot start LCM" +
                             (options.url.empty() ? std::string() : " on " + options.url));
  }
  const int64_t start_us = MonotonicMicros();
  BusMonitor monitor(registry, options, start_us);
  lcm_subscription_t* subscription =
      lcm_subscribe(lcm.getUnderlyingLCM(), ".*", &BusMonitor::OnRawMessage, &monitor);
  if (subscription == nullptr) throw std::runtime_error("cannot subscribe to all channels");
  // A kHz channel between two refreshes must not overflow LCM's default 30-message queue.
  lcm_subscription_set_queue_capacity(subscription, 10000);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  RenderOptions render;
  const bool terminal = !options.once && isatty(STDOUT_FILENO);
  render.color = terminal;
  const auto interval_us = static_cast<int64_t>(options.interval_s * 1e6);
  int64_t next_frame_us = start_us + interval_us;
  while (!g_stop) {
    const int64_t now_us = MonotonicMicros();
    if (now_us >= next_frame_us) {
      const std::string frame = monitor.Render(now_us, render);
      // Home + clear-to-end instead of clearing first, so the table does not flicker.
      if (terminal) std::fputs("\x1b[H", stdout);
      std::fputs(frame.c_str(), stdout);
      if (terminal) std::fputs("\x1b[J", stdout);
      if (!terminal && !options.once) std::fputs("\n", stdout);
      std::fflush(stdout);
      if (options.once) return 0;
      next_frame_us += interval_us;
      if (next_frame_us <= now_us) next_frame_us = now_us + interval_us;
      continue;
    }
    const int wait_ms =
        static_cast<int>(std::min<int64_t>((next_frame_us - now_us) / 1000 + 1, 100));
    if (lcm.handleTimeout(wait_ms) < 0) throw std::runtime_error("LCM receive failed");
  }
  return 0;
}

}  // namespace
}  // namespace quadsag::top

int main(int argc, char** argv) {
  using namespace quadsag::top;
  Options options;
  try {
    options = ParseArguments(argc, argv);
  } catch (const UsageError& error) {
    const bool help = error.what()[0] == '\0';
    if (!help) std::fprintf(stderr, "quadsag_top: %s\n\n", error.what());
    std::fputs(kUsage, help ? stdout : stderr);
    return help ? 0 : 2;
  }
  try {
    return Run(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "quadsag_top: %s\n", error.what());
    return 1;
  }
}
