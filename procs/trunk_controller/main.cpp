// quadsag_trunk_controller: ROBOT_STATE + BASE_COMMAND -> LEG_COMMAND at 250 Hz on the robot
// clock (see trunk_controller_node.hpp and libs/locomotion).
#include <signal.h>

#include <cstdio>
#include <string>

#include "quadsag/bus/realtime.hpp"
#include "quadsag/model/description.hpp"
#include "trunk_controller_node.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadsag_trunk_controller [options]
  --config FILE    controller config (default configs/controllers/trunk_controller.yaml)
  --robot FILE     robot description (default configs/robot/robot.yaml)
  --lcm-url URL    LCM URL (default: LCM_DEFAULT_URL, else udpm on loopback with ttl=0)
)";

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/controllers/trunk_controller.yaml";
  std::string robot_path = "configs/robot/robot.yaml";
  std::string lcm_url;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc || (arg != "--config" && arg != "--robot" && arg != "--lcm-url")) {
      std::fprintf(stderr, "quadsag_trunk_controller: bad argument '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--config")
      config_path = value;
    else if (arg == "--robot")
      robot_path = value;
    else
      lcm_url = value;
  }

  std::string error;
  quadsag::locomotion::TrunkControllerConfig config;
  if (!quadsag::locomotion::LoadTrunkControllerConfig(config_path, &config, &error)) {
    std::fprintf(stderr, "quadsag_trunk_controller: %s\n", error.c_str());
    return 1;
  }
  quadsag::model::RobotDescription robot;
  if (!quadsag::model::LoadRobotDescription(robot_path, &robot, &error)) {
    std::fprintf(stderr, "quadsag_trunk_controller: %s\n", error.c_str());
    return 1;
  }
  const std::string url = quadsag::bus::ResolveLcmUrl(lcm_url);
  auto bus = quadsag::bus::Bus::Open(url, &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_trunk_controller: %s\n", error.c_str());
    return 1;
  }
  // Best effort: a development machine runs on without real-time privileges.
  if (!quadsag::bus::LockMemory(&error)) {
    std::fprintf(stderr, "quadsag_trunk_controller: warning: %s\n", error.c_str());
  }
  if (!quadsag::bus::SetRealtimePriority(80, &error)) {
    std::fprintf(stderr, "quadsag_trunk_controller: warning: %s\n", error.c_str());
  }
  quadsag::trunk_controller::TrunkControllerNode node(*bus, robot, config);

  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "quadsag_trunk_controller: %.0f Hz on the robot clock, bus %s\n",
               config.rate_hz, url.c_str());
  while (!g_stop) {
    if (bus->Handle(100) < 0 && !g_stop) {  // a signal interrupting the wait is no error
      std::fprintf(stderr, "quadsag_trunk_controller: LCM error, exiting\n");
      return 1;
    }
    node.UpdateHeartbeat();
  }
  node.UpdateHeartbeat(/*force=*/true);
  const quadsag::bus::LoopStatsSnapshot s = node.loop_stats().Snapshot();
  std::fprintf(stderr, "quadsag_trunk_controller: %lld ticks, compute mean %.1f us, p99 %.1f us\n",
               static_cast<long long>(s.ticks), s.compute_mean_us, s.compute_p99_us);
  return 0;
}
