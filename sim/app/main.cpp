// quadsag_simulator: the ODE simulator as a driver on the bus.
//   quadsag_simulator --scenario configs/scenarios/bottle_ground.yaml [--seed N] [--realtime|--lockstep]
//               [--config configs/sim/sim.yaml] [--robot configs/robot/robot.yaml]
//               [--duration S] [--lcm-url URL] [--no-camera] [--camera-fps F]
//               [--state-decimation N] [--no-watchdog] [--no-estop]
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/simnode/sim_node.hpp"

namespace {

quadsag::simnode::SimNode* g_node = nullptr;
void OnSignal(int) {
  if (g_node) g_node->Stop();
}

void Usage() {
  std::fprintf(stderr,
               "usage: quadsag_simulator --scenario FILE [--seed N] [--realtime|--lockstep]\n"
               "                         [--config FILE] [--robot FILE] [--duration S] [--lcm-url URL]\n"
               "                         [--no-camera] [--camera-fps F] [--state-decimation N]\n"
               "                         [--no-watchdog] [--no-estop]\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string source = QUADSAG_SOURCE_DIR;
  std::string config = source + "/configs/sim/sim.yaml";
  std::string robot_path = source + "/configs/robot/robot.yaml";
  std::string scenario_path, url, mode;
  std::optional<uint64_t> seed;
  double duration = 0, camera_fps = 0;
  int decimation = 0;
  bool no_camera = false, no_watchdog = false, no_estop = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "quadsag_simulator: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--scenario") scenario_path = next();
      else if (a == "--seed") seed = std::stoull(next());
      else if (a == "--config") config = next();
      else if (a == "--robot") robot_path = next();
      else if (a == "--duration") duration = std::stod(next());
      else if (a == "--lcm-url") url = next();
      else if (a == "--realtime") mode = "realtime";
      else if (a == "--lockstep") mode = "lockstep";
      else if (a == "--no-camera") no_camera = true;
      else if (a == "--camera-fps") camera_fps = std::stod(next());
      else if (a == "--state-decimation") decimation = std::stoi(next());
      else if (a == "--no-watchdog") no_watchdog = true;
      else if (a == "--no-estop") no_estop = true;
      else if (a == "--help" || a == "-h") {
        Usage();
        return 0;
      } else {
        std::fprintf(stderr, "quadsag_simulator: unknown argument '%s'\n", a.c_str());
        Usage();
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "quadsag_simulator: bad value for %s\n", a.c_str());
      return 2;
    }
  }
  if (scenario_path.empty()) {
    Usage();
    return 2;
  }
  // A bare name ("bottle_ground") means one of the project's scenarios.
  if (scenario_path.find('/') == std::string::npos) {
    std::string name = scenario_path;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".yaml") name += ".yaml";
    if (FILE* f = std::fopen(scenario_path.c_str(), "r")) {
      std::fclose(f);
    } else {
      scenario_path = source + "/configs/scenarios/" + name;
    }
  }

  std::string error;
  quadsag::simnode::SimNodeOptions options;
  if (!quadsag::simnode::LoadSimNodeOptions(config, &options, &error)) {
    std::fprintf(stderr, "quadsag_simulator: %s\n", error.c_str());
    return 1;
  }
  if (!mode.empty()) options.mode = mode;
  if (no_camera) options.camera.enabled = false;
  if (camera_fps > 0) options.camera.fps = camera_fps;
  if (decimation > 0) options.state_decimation = decimation;
  if (no_watchdog) options.watchdog_enabled = false;
  if (no_estop) options.estop_enabled = false;

  quadsag::model::RobotDescription robot;
  if (!quadsag::model::LoadRobotDescription(robot_path, &robot, &error)) {
    std::fprintf(stderr, "quadsag_simulator: %s\n", error.c_str());
    return 1;
  }
  auto bus = quadsag::bus::Bus::Open(quadsag::bus::ResolveLcmUrl(url), &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_simulator: %s\n", error.c_str());
    return 1;
  }
  auto node = quadsag::simnode::SimNode::Create(*bus, robot, options, &error);
  if (!node) {
    std::fprintf(stderr, "quadsag_simulator: %s\n", error.c_str());
    return 1;
  }
  if (!node->LoadScenarioFile(scenario_path, seed, &error)) {
    std::fprintf(stderr, "quadsag_simulator: %s\n", error.c_str());
    return 1;
  }
  g_node = node.get();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "quadsag_simulator: %s, %s mode, camera %s\n", scenario_path.c_str(),
               options.mode.c_str(), options.camera.enabled ? "on" : "off");
  node->Run(duration);
  const auto& c = node->counters();
  std::fprintf(stderr,
               "quadsag_simulator: stopped at %.3f s sim time: %lld steps, %lld frames, %lld lockstep "
               "timeouts\n",
               1e-6 * static_cast<double>(node->world().time_us()),
               static_cast<long long>(c.steps), static_cast<long long>(c.frames),
               static_cast<long long>(c.lockstep_timeouts));
  if (!node->world().failure().empty()) return 1;  // "sim: physics engine failed: ..."
  return 0;
}
