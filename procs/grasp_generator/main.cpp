// quadsag_grasp_generator: GRASP_REQUEST (+ CAMERA, DETECTIONS) -> GRASP_CANDIDATES
// (see grasp_generator_node.hpp).
#include <cstdio>
#include <string>

#include "grasp_generator_node.hpp"
#include "quadsag/bus/process.hpp"

int main(int argc, char** argv) {
  std::string config_path = "configs/perception/grasp_generator.yaml";
  std::string lcm_url;
  quadsag::bus::CommandLine command_line(
      "quadsag_grasp_generator", "GRASP_REQUEST + CAMERA (+ DETECTIONS) -> GRASP_CANDIDATES.");
  command_line.Option("--config", &config_path, "generator config")
      .Option("--lcm-url", &lcm_url,
              "LCM URL (else LCM_DEFAULT_URL, else udpm on loopback, ttl=0)");
  if (int code = 0; !command_line.Parse(argc, argv, &code)) return code;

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
  quadsag::bus::InstallStopHandlers();
  std::fprintf(stderr, "quadsag_grasp_generator: stroke %.3f m, bus %s\n", hand.stroke,
               url.c_str());
  while (!quadsag::bus::StopRequested()) {
    // A stop signal interrupts the wait; that is not an LCM error.
    if (bus->Handle(100) < 0 && !quadsag::bus::StopRequested()) {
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
