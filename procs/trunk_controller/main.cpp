// quadsag_trunk_controller: ROBOT_STATE + BASE_COMMAND -> LEG_COMMAND at 250 Hz on the robot
// clock (see trunk_controller_node.hpp and libs/locomotion).
#include <cstdio>
#include <string>

#include "quadsag/bus/process.hpp"
#include "quadsag/bus/realtime.hpp"
#include "quadsag/model/description.hpp"
#include "trunk_controller_node.hpp"

int main(int argc, char** argv) {
  std::string config_path = "configs/controllers/trunk_controller.yaml";
  std::string robot_path = "configs/robot/robot.yaml";
  std::string lcm_url;
  quadsag::bus::CommandLine command_line(
      "quadsag_trunk_controller",
      "ROBOT_STATE + BASE_COMMAND -> LEG_COMMAND at 250 Hz on the robot clock.");
  command_line.Option("--config", &config_path, "controller config")
      .Option("--robot", &robot_path, "robot description")
      .Option("--lcm-url", &lcm_url,
              "LCM URL (else LCM_DEFAULT_URL, else udpm on loopback, ttl=0)");
  if (int code = 0; !command_line.Parse(argc, argv, &code)) return code;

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
  quadsag::bus::TryRealtime("quadsag_trunk_controller", 80);
  quadsag::trunk_controller::TrunkControllerNode node(*bus, robot, config);

  quadsag::bus::InstallStopHandlers();
  std::fprintf(stderr, "quadsag_trunk_controller: %.0f Hz on the robot clock, bus %s\n",
               config.rate_hz, url.c_str());
  while (!quadsag::bus::StopRequested()) {
    if (bus->Handle(100) < 0 &&
        !quadsag::bus::StopRequested()) {  // a signal interrupting the wait is no error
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
