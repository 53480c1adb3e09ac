// quadsag_arm_controller: ROBOT_STATE, DETECTIONS, SAG_COMMAND -> ARM_COMMAND (every state),
// BASE_COMMAND, ARM_STATUS, HEARTBEAT (see arm_controller_node.hpp).
#include <cstdio>
#include <string>

#include "arm_controller_node.hpp"
#include "quadsag/bus/process.hpp"
#include "quadsag/model/description.hpp"

int main(int argc, char** argv) {
  std::string config_path = "configs/controllers/arm_controller.yaml";
  std::string robot_path = "configs/robot/robot.yaml";
  std::string lcm_url;
  quadsag::bus::CommandLine command_line(
      "quadsag_arm_controller",
      "ROBOT_STATE + DETECTIONS + SAG_COMMAND -> ARM_COMMAND, BASE_COMMAND, ARM_STATUS at 1 kHz.");
  command_line.Option("--config", &config_path, "controller config")
      .Option("--robot", &robot_path, "robot description")
      .Option("--lcm-url", &lcm_url,
              "LCM URL (else LCM_DEFAULT_URL, else udpm on loopback, ttl=0)");
  if (int code = 0; !command_line.Parse(argc, argv, &code)) return code;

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

  quadsag::bus::InstallStopHandlers();
  std::fprintf(stderr, "quadsag_arm_controller: bus %s\n", url.c_str());
  while (!quadsag::bus::StopRequested()) {
    if (bus->Handle(5) < 0) {
      if (quadsag::bus::StopRequested()) break;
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
