// quadsag_arm_controller: ROBOT_STATE, DETECTIONS, SAG_COMMAND -> ARM_COMMAND (every state),
// BASE_COMMAND, ARM_STATUS, HEARTBEAT (see arm_controller_node.hpp).
#include <signal.h>

#include <cstdio>
#include <string>

#include "arm_controller_node.hpp"
#include "quadsag/model/description.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadsag_arm_controller [options]
  --config FILE    controller config (default configs/controllers/arm_controller.yaml)
  --robot FILE     robot description (default configs/robot/robot.yaml)
  --lcm-url URL    LCM URL (default: LCM_DEFAULT_URL, else udpm on loopback with ttl=0)
)";

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/controllers/arm_controller.yaml";
  std::string robot_path = "configs/robot/robot.yaml";
  std::string lcm_url;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc || (arg != "--config" && arg != "--robot" && arg != "--lcm-url")) {
      std::fprintf(stderr, "quadsag_arm_controller: bad argument '%s'\n%s", arg.c_str(), kUsage);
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
  quadsag::model::RobotDescription desc;
  if (!quadsag::model::LoadRobotDescription(robot_path, &desc, &error)) {
    std::fprintf(stderr, "quadsag_arm_controller: %s\n", error.c_str());
    return 1;
  }
  quadsag::arm_control::ArmControlConfig config;
  if (!quadsag::arm_control::LoadArmControlConfig(config_path, &config, &error)) {
    std::fprintf(stderr, "quadsag_arm_controller: %s\n", error.c_str());
    return 1;
  }
  const std::string url = quadsag::bus::ResolveLcmUrl(lcm_url);
  auto bus = quadsag::bus::Bus::Open(url, &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_arm_controller: %s\n", error.c_str());
    return 1;
  }
  const quadsag::model::ArmModel arm(desc);
  quadsag::arm_controller::ArmControllerNode node(*bus, arm, config, {});

  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "quadsag_arm_controller: bus %s\n", url.c_str());
  while (!g_stop) {
    if (bus->Handle(5) < 0) {
      if (g_stop) break;
      std::fprintf(stderr, "quadsag_arm_controller: LCM error, exiting\n");
      return 1;
    }
    node.Poll(quadsag::bus::WallClockRate::NowMonotonicUs());
  }
  std::fprintf(stderr, "quadsag_arm_controller: %lld states, %lld publish failures\n",
               static_cast<long long>(node.states()),
               static_cast<long long>(node.publish_failures()));
  return 0;
}
