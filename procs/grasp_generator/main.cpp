// quadsag_grasp_generator: GRASP_REQUEST (+ CAMERA, DETECTIONS) -> GRASP_CANDIDATES
// (see grasp_generator_node.hpp).
#include <signal.h>

#include <cstdio>
#include <string>

#include "grasp_generator_node.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadsag_grasp_generator [options]
  --config FILE    generator config (default configs/perception/grasp_generator.yaml)
  --lcm-url URL    LCM URL (default: LCM_DEFAULT_URL, else udpm on loopback with ttl=0)
)";

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/perception/grasp_generator.yaml";
  std::string lcm_url;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc || (arg != "--config" && arg != "--lcm-url")) {
      std::fprintf(stderr, "quadsag_grasp_generator: bad argument '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--config")
      config_path = value;
    else
      lcm_url = value;
  }

  quadsag::grasping::GraspGeneratorConfig config;
  quadsag::grasping::HandGeometry hand;
  std::string error;
  if (!quadsag::grasping::LoadGraspGeneratorConfig(config_path, &config, &hand, &error)) {
    std::fprintf(stderr, "quadsag_grasp_generator: %s\n", error.c_str());
    return 1;
  }
  auto generator = quadsag::grasping::GraspGenerator::Create(hand, &error);
  if (!generator) {
    std::fprintf(stderr, "quadsag_grasp_generator: %s\n", error.c_str());
    return 1;
  }
  const std::string url = quadsag::bus::ResolveLcmUrl(lcm_url);
  auto bus = quadsag::bus::Bus::Open(url, &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_grasp_generator: %s\n", error.c_str());
    return 1;
  }
  quadsag::grasp_generator::GraspGeneratorNode node(*bus, std::move(generator), config);
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "quadsag_grasp_generator: stroke %.3f m, bus %s\n", hand.stroke,
               url.c_str());
  while (!g_stop) {
    // A stop signal interrupts the wait; that is not an LCM error.
    if (bus->Handle(100) < 0 && !g_stop) {
      std::fprintf(stderr, "quadsag_grasp_generator: LCM error, exiting\n");
      return 1;
    }
    node.UpdateHeartbeat();
  }
  node.UpdateHeartbeat(/*force=*/true);
  std::fprintf(stderr, "quadsag_grasp_generator: %lld requests served, %lld failed\n",
               static_cast<long long>(node.requests_served()),
               static_cast<long long>(node.requests_failed()));
  return 0;
}
