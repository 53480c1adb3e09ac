// quadsag_detector: CAMERA -> DETECTIONS (see detector_node.hpp).
#include <cstdio>
#include <string>

#include "detector_node.hpp"
#include "quadsag/bus/process.hpp"
#include "quadsag/perception/config.hpp"

int main(int argc, char** argv) {
  std::string config_path = "configs/perception/detector.yaml";
  std::string target;
  std::string lcm_url;
  quadsag::bus::CommandLine command_line(
      "quadsag_detector", "CAMERA -> DETECTIONS, per frame; DETECTOR_TARGET switches the class.");
  command_line.Option("--config", &config_path, "detector config")
      .Option("--target", &target, "class to track (default: the config's)")
      .Option("--lcm-url", &lcm_url,
              "LCM URL (else LCM_DEFAULT_URL, else udpm on loopback, ttl=0)");
  if (int code = 0; !command_line.Parse(argc, argv, &code)) return code;

  quadsag::perception::DetectorConfig config;
  std::string error;
  if (!quadsag::perception::LoadDetectorConfig(config_path, &config, &error)) {
    std::fprintf(stderr, "quadsag_detector: %s\n", error.c_str());
    return 1;
  }
  auto pipeline = quadsag::perception::DetectionPipeline::Create(config, &error);
  if (!pipeline) {
    std::fprintf(stderr, "quadsag_detector: %s\n", error.c_str());
    return 1;
  }
  if (!target.empty() && !pipeline->KnowsClass(target)) {
    std::fprintf(stderr, "quadsag_detector: --target '%s' is not a class of the %s backend\n",
                 target.c_str(), config.backend.c_str());
    return 2;
  }
  const std::string url = quadsag::bus::ResolveLcmUrl(lcm_url);
  auto bus = quadsag::bus::Bus::Open(url, &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_detector: %s\n", error.c_str());
    return 1;
  }
  quadsag::detector::DetectorNodeOptions options;
  options.target_class = target;
  options.min_image_side = config.min_image_side;
  quadsag::detector::DetectorNode node(*bus, std::move(pipeline), options);

  quadsag::bus::InstallStopHandlers();
  std::fprintf(stderr, "quadsag_detector: %s backend, target '%s', bus %s\n",
               config.backend.c_str(), node.target_class().c_str(), url.c_str());
  while (!quadsag::bus::StopRequested()) {
    // A stop signal interrupts the wait; that is not an LCM error.
    if (bus->Handle(100) < 0 && !quadsag::bus::StopRequested()) {
      std::fprintf(stderr, "quadsag_detector: LCM error, exiting\n");
      return 1;
    }
    node.UpdateHeartbeat();
  }
  node.UpdateHeartbeat(/*force=*/true);
  std::fprintf(stderr, "quadsag_detector: %lld frames, %lld rejected\n",
               static_cast<long long>(node.frames_processed()),
               static_cast<long long>(node.frames_rejected()));
  return 0;
}
