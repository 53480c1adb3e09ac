// Colour detector throughput on one core, on a shaded synthetic scene with one object of each
// simulation class. Aim: >= 500 frames/s at 424 x 240.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "quadsag/perception/color_detector.hpp"

namespace {

using quadsag::perception::ColorDetector;
using quadsag::perception::Detection;
using quadsag::perception::DetectorConfig;

cv::Mat Scene(int w, int h) {
  cv::Mat rgb(h, w, CV_8UC3);
  cv::randu(rgb, cv::Scalar(80, 80, 70), cv::Scalar(130, 130, 120));  // grey clutter
  const auto s = [&](double f) { return static_cast<int>(f * w); };
  const std::array<cv::Scalar, 4> colours = {cv::Scalar(200, 30, 30), cv::Scalar(30, 60, 200),
                                             cv::Scalar(40, 180, 60), cv::Scalar(220, 200, 40)};
  for (int i = 0; i < 4; ++i) {
    const cv::Point c(s(0.15 + 0.22 * i), h / 2);
    cv::circle(rgb, c, s(0.06), colours[i], cv::FILLED);
    cv::circle(rgb, c + cv::Point(s(0.02), s(0.02)), s(0.04), colours[i] * 0.6, cv::FILLED);
  }
  return rgb;
}

void BM_ColorDetector(benchmark::State& state) {
  cv::setNumThreads(1);
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  DetectorConfig config;
  std::string error;
  if (!quadsag::perception::LoadDetectorConfig(
          std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/detector.yaml", &config, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  auto detector = ColorDetector::Create(config.color, &error);
  const cv::Mat rgb = Scene(w, h);
  std::vector<Detection> detections;
  for (auto _ : state) {
    detector->Detect({rgb.data, w, h}, &detections, &error);
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["detections"] = static_cast<double>(detections.size());
}
BENCHMARK(BM_ColorDetector)->Args({424, 240})->Args({640, 480})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
