// Time per grasp request by stage, on synthetic single views (camera 0.6 m from the object,
// 1.5 mm depth noise), at the wrist camera's 424x240 and 640x480 modes.
//   build/bin/grasping_benchmark --benchmark_counters_tabular=true
// Counters are ms per request: cloud, filter, normals, candidates, scoring, refine, total.
#include <benchmark/benchmark.h>

#include <string>

#include "../test/synthetic_scene.hpp"
#include "quadsag/grasping/grasp_generator.hpp"
#include "quadsag/grasping/params.hpp"

namespace quadsag::grasping {
namespace {

using testing::Shape;

enum Scene { kBottle = 0, kBox = 1, kBall = 2, kLyingBottle = 3 };
const char* const kSceneNames[] = {"bottle", "box", "ball", "lying_bottle"};

std::vector<Shape> MakeScene(int scene) {
  std::vector<Shape> shapes;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (scene) {
    case kBottle:
      X.translation() = Eigen::Vector3d(0.75, 0, 0.10);
      shapes.push_back(Shape::Cylinder(X, 0.035, 0.20));
      break;
    case kBox:
      X.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      X.translation() = Eigen::Vector3d(0.75, 0, 0.06);
      shapes.push_back(Shape::Box(X, {0.05, 0.07, 0.12}));
      break;
    case kBall:
      shapes.push_back(Shape::Sphere({0.75, 0, 0.03}, 0.03));
      break;
    default:
      X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
      X.translation() = Eigen::Vector3d(0.75, 0, 0.03);
      shapes.push_back(Shape::Cylinder(X, 0.03, 0.18));
      break;
  }
  shapes.push_back(Shape::Ground());
  return shapes;
}

void BM_GraspRequest(benchmark::State& state) {
  const int scene = static_cast<int>(state.range(0));
  const bool vga = state.range(1) != 0;
  const int threads = static_cast<int>(state.range(2));
  GraspGeneratorConfig config;
  HandGeometry hand;
  std::string error;
  if (!LoadGraspGeneratorConfig(
          std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/grasp_generator.yaml", &config,
          &hand, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  config.params.normals.threads = threads;
  auto generator = GraspGenerator::Create(hand, &error);
  testing::SyntheticCamera camera;
  if (vga) {  // configs/robot/camera.yaml's 640x480 mode
    camera.width = 640, camera.height = 480;
    camera.fx = 653.68, camera.fy = 651.86, camera.cx = 311.75, camera.cy = 232.40;
  }
  camera.LookAt({0.22, 0.05, 0.38}, {0.75, 0, 0.08});
  const auto frame = testing::Render(camera, MakeScene(scene));
  GraspResult result;
  GraspTimings sum;
  int64_t failures = 0;
  for (auto _ : state) {
    generator->Generate(frame.frame, frame.box, config.params, &result);
    benchmark::DoNotOptimize(result.grasps.data());
    failures += result.success ? 0 : 1;
    sum.cloud_ms += result.timings.cloud_ms;
    sum.filter_ms += result.timings.filter_ms;
    sum.normals_ms += result.timings.normals_ms;
    sum.candidates_ms += result.timings.candidates_ms;
    sum.scoring_ms += result.timings.scoring_ms;
    sum.refine_ms += result.timings.refine_ms;
    sum.total_ms += result.timings.total_ms;
  }
  using C = benchmark::Counter;
  state.counters["cloud"] = C(sum.cloud_ms, C::kAvgIterations);
  state.counters["filter"] = C(sum.filter_ms, C::kAvgIterations);
  state.counters["normals"] = C(sum.normals_ms, C::kAvgIterations);
  state.counters["candidates"] = C(sum.candidates_ms, C::kAvgIterations);
  state.counters["scoring"] = C(sum.scoring_ms, C::kAvgIterations);
  state.counters["refine"] = C(sum.refine_ms, C::kAvgIterations);
  state.counters["total"] = C(sum.total_ms, C::kAvgIterations);
  state.counters["points"] = result.stats.filtered_points;
  state.counters["hands"] = result.stats.hands_evaluated;
  state.counters["grasps"] = static_cast<double>(result.grasps.size());
  state.counters["failures"] = static_cast<double>(failures);
  state.SetLabel(std::string(kSceneNames[scene]) + (vga ? " 640x480" : " 424x240") +
                 " threads=" + std::to_string(threads));
}

BENCHMARK(BM_GraspRequest)
    ->ArgsProduct({{kBottle, kBox, kBall, kLyingBottle}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

}  // namespace
}  // namespace quadsag::grasping

BENCHMARK_MAIN();
