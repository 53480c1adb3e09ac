// quadsag_detector: CAMERA -> DETECTIONS (see detector_node.hpp).
#include <signal.h>

#include <cstdio>
#include <string>

#include "detector_node.hpp"
#include "quadsag/perception/config.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadsag_detector [options]
  --config FILE    detector config (default configs/perception/detector.yaml)
  --target CLASS   class to track at start (default: the config's default_target)
  --lcm-url URL    LCM URL (default: LCM_DEFAULT_URL, else udpm on loopback with ttl=0)
)";

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/perception/detector.yaml";
  std::string target;
  std::string lcm_url;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc || (arg != "--config" && arg != "--target" && arg != "--lcm-url")) {
      std::fprintf(stderr, "quadsag_detector: bad argument '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--config")
      config_path = value;
    else if (arg == "--target")
      target = value;
    else
      lcm_url = value;
  }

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

  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);
  std::fprintf(stderr, "quadsag_detector: %s backend, target '%s', bus %s\n",
               config.backend.c_str(), node.target_class().c_str(), url.c_str());
  while (!g_stop) {
    // A stop signal interrupts the wait; that is not an LCM error.
    if (bus->Handle(100) < 0 && !g_stop) {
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
