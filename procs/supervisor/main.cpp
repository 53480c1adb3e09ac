// quadsag_supervisor: ticks the SAG behavior tree at 50 Hz on the robot clock.
//   quadsag_supervisor [--config sag.yaml] [--tree configs/trees/sag.xml] [--target CLASS]
//              [--grasp-class CLASS] [--robot robot.yaml] [--arm-config arm_controller.yaml]
//              [--no-reach-check] [--lcm-url URL] [--max-ticks N]
// Grasp candidates the arm cannot execute from the grasp stance (IK with the robot description
// and the arm controller's stance settings) are dropped before the tree tries them.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "grasp_reach_filter.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "supervisor_node.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

int Usage(const char* why) {
  std::fprintf(
      stderr,
      "supervisor: %s\nusage: quadsag_supervisor [--config FILE.yaml] [--tree FILE.xml] "
      "[--target CLASS] [--grasp-class CLASS] [--robot FILE.yaml] [--arm-config FILE.yaml] "
      "[--no-reach-check] [--lcm-url URL] [--max-ticks N]\n",
      why);
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  using quadsag::behavior::sag::SagOptions;
  std::string config_file,
      tree_file = QUADSAG_SOURCE_DIR "/configs/trees/sag.xml", target, grasp_class, url,
      robot_file = QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml",
      arm_config_file = QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml";
  bool reach_check = true;
  long max_ticks = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--help" || a == "-h") {
      Usage("help");
      return 0;
    }
    if (a == "--no-reach-check") {
      reach_check = false;
      continue;
    }
    if (a != "--config" && a != "--tree" && a != "--target" && a != "--grasp-class" &&
        a != "--robot" && a != "--arm-config" && a != "--lcm-url" && a != "--max-ticks") {
      return Usage(("unknown argument '" + a + "'").c_str());
    }
    if ((v = value()) == nullptr) return Usage((a + " needs a value").c_str());
    if (a == "--config")
      config_file = v;
    else if (a == "--tree")
      tree_file = v;
    else if (a == "--target")
      target = v;
    else if (a == "--grasp-class")
      grasp_class = v;
    else if (a == "--robot")
      robot_file = v;
    else if (a == "--arm-config")
      arm_config_file = v;
    else if (a == "--lcm-url")
      url = v;
    else {
      char* end = nullptr;
      max_ticks = std::strtol(v, &end, 10);
      if (*end != '\0' || max_ticks <= 0) return Usage("--max-ticks needs a positive integer");
    }
  }
  SagOptions options;
  std::string error;
  if (!config_file.empty() && !quadsag::config::LoadYamlFile(config_file, &options, &error)) {
    std::fprintf(stderr, "supervisor: %s\n", error.c_str());
    return 1;
  }
  if (!target.empty()) options.target_class = target;
  if (!grasp_class.empty()) options.grasp_class = grasp_class;
  auto sag = quadsag::behavior::sag::SagSupervisor::CreateFromFile(options, tree_file, &error);
  if (!sag) {
    std::fprintf(stderr, "supervisor: %s\n", error.c_str());
    return 1;
  }
  auto bus = quadsag::bus::Bus::Open(quadsag::bus::ResolveLcmUrl(url), &error);
  if (!bus) {
    std::fprintf(stderr, "supervisor: %s\n", error.c_str());
    return 1;
  }
  quadsag::supervisor::GraspFilter reach_filter;
  if (reach_check && !quadsag::supervisor::LoadGraspReachFilter(
                         robot_file, arm_config_file, options.lift_height, &reach_filter, &error)) {
    std::fprintf(stderr, "supervisor: %s\n", error.c_str());
    return 1;
  }
  quadsag::supervisor::SupervisorNode node(*bus, std::move(sag));
  if (reach_filter) node.SetGraspFilter(std::move(reach_filter));
  // After an E-stop the mission starts over from a fresh search (the file loaded once already).
  node.SetRestartFactory([options, tree_file] {
    std::string why;
    auto fresh = quadsag::behavior::sag::SagSupervisor::CreateFromFile(options, tree_file, &why);
    if (!fresh) std::fprintf(stderr, "supervisor: restart after the E-stop failed: %s\n", why.c_str());
    return fresh;
  });
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "supervisor: target '%s', tree %s, bus %s\n", options.target_class.c_str(),
               tree_file.c_str(), bus->url().c_str());
  while (!g_stop && (max_ticks < 0 || node.ticks() < max_ticks)) {
    // A signal interrupts the wait (EINTR): that is a stop, not an error.
    if (bus->Handle(100) < 0 && !g_stop) {
      std::fprintf(stderr, "supervisor: LCM error\n");
      return 1;
    }
  }
  return 0;
}
