// Render() and Scene::SetPose() must not touch the heap once set up: this binary counts every
// C++ allocation through a replaced global operator new.
#include <gtest/gtest.h>

#include "quadsag/testing/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "quadsag/render/renderer.hpp"
#include "test_helpers.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::render {
namespace {

using testing::AddOrDie;
using testing::MakePrimitive;
using testing::Pose;
using testing::Translation;

TEST(RenderAllocation, SteadyStateRenderingDoesNotAllocate) {
  RendererOptions options;
  options.noise.enabled = true;  // the noisy path too
  options.noise.std_per_z2 = 0.002;
  options.noise.random_dropout = 0.01;
  options.noise.edge_dropout = 0.5;
  auto renderer = testing::MakeRenderer(options);
  ASSERT_NE(renderer, nullptr);
  Images images = renderer->MakeImages();

  Scene scene;
  scene.Reserve(8);
  AddOrDie(&scene,
           MakePrimitive(Shape::GroundPlane(0.5, {60, 60, 60}), Eigen::Isometry3d::Identity(), 1));
  const int sphere = AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(1, 0, 0.1), 2));
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.1, 0.2, 0.1}), Translation(1.2, 0.3, 0.1), 3));
  AddOrDie(&scene, MakePrimitive(Shape::Cylinder(0.05, 0.3), Translation(0.9, -0.3, 0.15), 4));
  AddOrDie(&scene, MakePrimitive(Shape::Capsule(0.04, 0.2), Translation(0.8, 0.1, 0.3), 5));

  Camera wrist;
  wrist.model = testing::TestModel();
  wrist.X_WC = *LookAt({0, 0, 0.6}, {1, 0, 0}, {0, 0, 1});
  Camera video;
  video.model = ModelFromHorizontalFov(640, 480, 1.0);
  video.X_WC = *LookAt({-1, -1, 1.5}, {1, 0, 0}, {0, 0, 1});

  std::string error;
  ASSERT_TRUE(renderer->Render(scene, wrist, &images, &error)) << error;  // warm-up
  ASSERT_TRUE(renderer->Render(scene, video, &images, &error)) << error;

  const int64_t before = quadsag::testing::AllocationCount();
  for (int frame = 0; frame < 10; ++frame) {
    const Eigen::Isometry3d X_WP =
        Pose({1.0, 0.02 * frame, 0.1}, Eigen::AngleAxisd(0.1 * frame, Eigen::Vector3d::UnitZ()));
    ASSERT_TRUE(scene.SetPose(sphere, X_WP, &error));
    ASSERT_TRUE(
        scene.SetPose(sphere, X_WP.translation(), Eigen::Quaterniond(X_WP.linear()), &error));
    // Alternating cameras also re-expands the per-pixel rays.
    ASSERT_TRUE(renderer->Render(scene, frame % 2 == 0 ? wrist : video, &images, &error));
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
  EXPECT_GT(images.pixel_count(), 0u);
}

}  // namespace
}  // namespace quadsag::render
