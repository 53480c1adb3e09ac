// What compressing CAMERA costs: encoding in the driver, decoding in each consumer, at the
// simulator's 424x240 and at 640x480, and the bytes on the wire.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "quadsag/camera_codec/codec.hpp"

namespace quadsag::camera_codec {
namespace {

// A textured frame: gradients, blocks and sensor-like noise (harder to compress than a clean
// render, so an upper bound of the simulator's sizes and times).
camera_frame_t Frame(int w, int h) {
  camera_frame_t f{};
  camera_intrinsics_t k{};
  k.width = w, k.height = h, k.fx = k.fy = 300, k.cx = w / 2.0, k.cy = h / 2.0;
  f.color_intrinsics = f.depth_intrinsics = k;
  f.color.resize(static_cast<std::size_t>(w) * h * 3);
  f.depth.resize(static_cast<std::size_t>(w) * h * 2);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const bool block = ((x / 40) + (y / 30)) % 3 == 0;
      for (int c = 0; c < 3; ++c)
        f.color[i * 3 + c] = static_cast<uint8_t>(
            std::clamp(60.0 + (block ? 90 : 0) + c * 20 + y * 0.3 + noise(rng), 0.0, 255.0));
      const auto mm = static_cast<uint16_t>(block ? 900 + x : 3000 - 8 * y + noise(rng));
      f.depth[i * 2] = static_cast<uint8_t>(mm & 0xFF);
      f.depth[i * 2 + 1] = static_cast<uint8_t>(mm >> 8);
    }
  f.color_size = static_cast<int32_t>(f.color.size());
  f.depth_size = static_cast<int32_t>(f.depth.size());
  f.depth_min = 0.1, f.depth_max = 6.0;
  return f;
}

void BM_Encode(benchmark::State& state) {
  const camera_frame_t raw =
      Frame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const EncodeOptions o = EncodeOptions::JpegAndPng();
  camera_frame_t wire;
  std::string why;
  for (auto _ : state) {
    if (!EncodeFrame(raw, o, &wire, &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
  state.counters["raw_kB"] = static_cast<double>(raw.color.size() + raw.depth.size()) / 1e3;
  state.counters["color_kB"] = static_cast<double>(wire.color.size()) / 1e3;
  state.counters["depth_kB"] = static_cast<double>(wire.depth.size()) / 1e3;
}
BENCHMARK(BM_Encode)->Args({424, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_Decode(benchmark::State& state) {
  const camera_frame_t raw =
      Frame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  camera_frame_t wire;
  std::string why;
  if (!EncodeFrame(raw, EncodeOptions::JpegAndPng(), &wire, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  FrameDecoder decoder;
  for (auto _ : state) {
    if (decoder.Raw(wire, &why) == nullptr) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
}
BENCHMARK(BM_Decode)->Args({424, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsag::camera_codec

BENCHMARK_MAIN();
