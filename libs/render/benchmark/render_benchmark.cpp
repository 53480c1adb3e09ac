// Time per frame of the wrist RGBD camera and a third-person video camera on one core, for a
// representative scene: checkered ground, a HyQ-sized quadruped with a 7-DoF arm (30 link
// primitives, the gripper partly in the wrist camera's view) and 5 objects in front of it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "quadsag/render/renderer.hpp"

namespace quadsag::render {
namespace {

using Vec3 = Eigen::Vector3d;

Eigen::Isometry3d At(const Vec3& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// Pose whose z axis runs from a to b, centred between them (for cylinders and capsules).
Eigen::Isometry3d Between(const Vec3& a, const Vec3& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), b - a).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return X;
}

struct BenchScene {
  Scene scene;
  std::vector<int> robot;  // indices the simulator would move every frame
  Camera wrist;
  Eigen::Isometry3d X_WC_wrist;
};

void Add(BenchScene* b, const Shape& shape, const Eigen::Isometry3d& X_WP, Rgb color, int id,
         bool robot) {
  Primitive primitive;
  primitive.shape = shape;
  primitive.X_WP = X_WP;
  primitive.color = color;
  primitive.id = id;
  const int index = b->scene.Add(primitive);
  if (robot) b->robot.push_back(index);
}

BenchScene MakeScene() {
  BenchScene b;
  b.scene.Reserve(40);
  const Rgb robot_grey{150, 150, 160};
  const Rgb arm_grey{90, 90, 100};
  Add(&b, Shape::GroundPlane(0.5, {90, 110, 90}), Eigen::Isometry3d::Identity(), {150, 170, 150}, 1,
      false);

  // Trunk and a sensor head.
  Add(&b, Shape::Box({0.5, 0.2, 0.1}), At({0, 0, 0.6}), robot_grey, 10, true);
  Add(&b, Shape::Box({0.05, 0.1, 0.04}), At({0.45, 0, 0.73}), robot_grey, 11, true);
  // Legs: hip, upper and lower leg, foot (HyQ-like: 0.35 m and 0.33 m segments).
  int id = 20;
  for (const double sx : {1.0, -1.0}) {
    for (const double sy : {1.0, -1.0}) {
      const Vec3 hip(0.37 * sx, 0.21 * sy, 0.6);
      const Vec3 knee = hip + Vec3(0.12 * sx, 0.05 * sy, -0.31);
      const Vec3 foot = Vec3(hip.x(), hip.y() + 0.05 * sy, 0.03);
      Add(&b, Shape::Cylinder(0.06, 0.12), Between(hip - Vec3(0.06, 0, 0), hip + Vec3(0.06, 0, 0)),
          robot_grey, id++, true);
      Add(&b, Shape::Capsule(0.04, (knee - hip).norm()), Between(hip, knee), robot_grey, id++,
          true);
      Add(&b, Shape::Capsule(0.03, (foot - knee).norm()), Between(knee, foot), robot_grey, id++,
          true);
      Add(&b, Shape::Sphere(0.03), At(foot), {40, 40, 40}, id++, true);
    }
  }
  // Arm on the front of the trunk, reaching forward; wrist camera looking forward and down.
  const Vec3 joints[] = {{0.35, 0, 0.7},  {0.38, 0, 0.85}, {0.45, 0, 0.98}, {0.58, 0, 1.02},
                         {0.72, 0, 0.99}, {0.84, 0, 0.93}, {0.92, 0, 0.88}, {0.97, 0, 0.84}};
  Add(&b, Shape::Cylinder(0.06, 0.06),
      Between(joints[0] - Vec3(0, 0, 0.03), joints[0] + Vec3(0, 0, 0.03)), arm_grey, 40, true);
  for (int i = 0; i + 1 < 8; ++i) {
    Add(&b, Shape::Capsule(0.045, (joints[i + 1] - joints[i]).norm()),
        Between(joints[i], joints[i + 1]), arm_grey, 41 + i, true);
  }
  // Camera just ahead of the last link (not inside it), looking 40 degrees down.
  b.X_WC_wrist = *LookAt({1.04, 0, 0.84}, {2.04, 0, 0.0}, {0, 0, 1});
  // Gripper palm, two fingers and the camera housing, placed in the camera frame.
  const auto in_camera = [&](const Vec3& p_C) {
    Eigen::Isometry3d X = b.X_WC_wrist;
    X.translation() = b.X_WC_wrist * p_C;
    return X;
  };
  Add(&b, Shape::Box({0.045, 0.02, 0.03}), in_camera({0, 0.06, 0.06}), arm_grey, 50, true);
  Add(&b, Shape::Box({0.008, 0.012, 0.04}), in_camera({-0.035, 0.045, 0.14}), {60, 60, 60}, 51,
      true);
  Add(&b, Shape::Box({0.008, 0.012, 0.04}), in_camera({0.035, 0.045, 0.14}), {60, 60, 60}, 52,
      true);
  Add(&b, Shape::Box({0.045, 0.015, 0.02}), in_camera({0, -0.03, -0.03}), {30, 30, 30}, 53, true);

  // Objects on the ground ahead.
  Add(&b, Shape::Box({0.05, 0.05, 0.05}), At({1.8, 0.1, 0.05}), {220, 30, 30}, 100, false);
  Add(&b, Shape::Sphere(0.04), At({1.6, -0.3, 0.04}), {30, 200, 30}, 101, false);
  Add(&b, Shape::Cylinder(0.035, 0.12), At({2.2, 0.4, 0.06}), {30, 60, 220}, 102, false);
  Add(&b, Shape::Capsule(0.03, 0.1), Between({2.5, -0.5, 0.03}, {2.6, -0.45, 0.03}), {230, 210, 40},
      103, false);
  Add(&b, Shape::Box({0.15, 0.1, 0.2}), At({3.0, 0.0, 0.2}), {200, 120, 40}, 104, false);
  return b;
}

// D435-like colour intrinsics (69 degrees horizontal field of view).
CameraModel WristModel(int width, int height) {
  CameraModel model = ModelFromHorizontalFov(width, height, 69.0 * std::numbers::pi / 180.0);
  model.depth_min = 0.18;
  model.depth_max = 5.0;
  return model;
}

void RunFrames(benchmark::State& state, const Camera& camera, const RendererOptions& options,
               BenchScene* b) {
  std::string error;
  auto renderer = Renderer::Create(options, &error);
  if (renderer == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  Images images = renderer->MakeImages();
  int frame = 0;
  for (auto _ : state) {
    // What the simulator does per frame: move every robot link, then render.
    for (const int index : b->robot) {
      Eigen::Isometry3d X_WP = b->scene.primitive(index).X_WP;
      X_WP.translation().z() += (frame % 2 == 0 ? 1e-4 : -1e-4);
      b->scene.SetPose(index, X_WP);
    }
    if (!renderer->Render(b->scene, camera, &images, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(images.rgb().data());
    ++frame;
  }
  state.counters["pixels"] = static_cast<double>(images.pixel_count());
  state.counters["primitives"] = b->scene.size();
  int visible = 0;
  for (const int32_t id : images.instance()) visible += id >= 10 && id < 100;
  state.counters["robot_pixel_fraction"] = visible / static_cast<double>(images.pixel_count());
}

void BM_WristCamera(benchmark::State& state) {
  BenchScene b = MakeScene();
  Camera camera;
  camera.model = WristModel(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  camera.X_WC = b.X_WC_wrist;
  RunFrames(state, camera, RendererOptions{}, &b);
}
BENCHMARK(BM_WristCamera)->Args({424, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_WristCameraWithDepthNoise(benchmark::State& state) {
  BenchScene b = MakeScene();
  Camera camera;
  camera.model = WristModel(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  camera.X_WC = b.X_WC_wrist;
  RendererOptions options;
  options.noise.enabled = true;
  options.noise.std_constant = 0.001;
  options.noise.std_per_z2 = 0.002;
  options.noise.random_dropout = 0.01;
  options.noise.edge_dropout = 0.3;
  RunFrames(state, camera, options, &b);
}
BENCHMARK(BM_WristCameraWithDepthNoise)
    ->Args({424, 240})
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond);

// Whole robot in view: the worst case for the per-primitive rectangles.
void BM_ThirdPersonVideo(benchmark::State& state) {
  BenchScene b = MakeScene();
  Camera camera;
  camera.model = ModelFromHorizontalFov(static_cast<int>(state.range(0)),
                                        static_cast<int>(state.range(1)), 1.0);
  camera.X_WC = *LookAt({-1.5, -2.2, 1.6}, {0.6, 0, 0.4}, {0, 0, 1});
  RendererOptions options;
  options.max_width = 1280;
  options.max_height = 720;
  RunFrames(state, camera, options, &b);
}
BENCHMARK(BM_ThirdPersonVideo)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsag::render

BENCHMARK_MAIN();
