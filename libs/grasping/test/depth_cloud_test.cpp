// Back-projection, crop and depth band of the depth image (src/depth_cloud.hpp).
#include "../src/depth_cloud.hpp"

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace quadsag::grasping {
namespace {

using testing::Shape;
using testing::SyntheticCamera;

TEST(DepthCropper, BackProjectsLikeDepthImageProcAndTransformsToTheWorld) {
  // A wall 0.6 m in front of a camera looking along world +x from (0, 0, 0.5).
  SyntheticCamera cam;
  cam.noise_std = 0;
  cam.LookAt({0, 0, 0.5}, {1, 0, 0.5});
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.6 + 0.05, 0, 0.5);
  const auto scene = testing::Render(cam, {Shape::Box(X_WS, {0.1, 2, 2})});
  Box box{100, 50, 110, 60};
  GraspParams params;
  params.ground.enabled = false;
  internal::DepthCropper cropper;
  internal::FrameCloud cloud;
  GraspStats stats;
  std::string why;
  ASSERT_TRUE(cropper.Extract(scene.frame, box, params.crop, params.ground, &cloud, &stats, &why))
      << why;
  EXPECT_EQ(stats.pixels_in_box, 11 * 11);
  EXPECT_EQ(cloud.object_W.size(), 121u);
  EXPECT_NEAR(stats.robust_depth, 0.6, 1e-3);
  // First point: pixel (100, 50) at z = 0.6: optical (x, y, z) = world (z, -x, -y) + eye.
  const double x_C = (100 - cam.cx) / cam.fx * 0.6, y_C = (50 - cam.cy) / cam.fy * 0.6;
  const Eigen::Vector3f& p = cloud.object_W.front();
  EXPECT_NEAR(p.x(), 0.6, 1e-3);
  EXPECT_NEAR(p.y(), -x_C, 1e-3);
  EXPECT_NEAR(p.z(), 0.5 - y_C, 1e-3);
  // The robot base comes from p_BC / quat_BC.
  EXPECT_TRUE(cloud.p_W_robot.isApprox(cam.p_WB, 1e-9));
  // The wall around the box is in the band: obstacles.
  EXPECT_GT(cloud.obstacles_W.size(), 1000u);
}

TEST(DepthCropper, KeepsOnlyTheDepthBandAndExplainsEmptyInput) {
  SyntheticCamera cam;
  cam.noise_std = 0;
  cam.LookAt({0, 0, 0.5}, {1, 0, 0.5});
  const auto scene = testing::Render(cam, {Shape::Sphere({0.6, 0, 0.5}, 0.04)});
  GraspParams params;
  params.ground.enabled = false;
  internal::DepthCropper cropper;
  internal::FrameCloud cloud;
  GraspStats stats;
  std::string why;
  ASSERT_TRUE(
      cropper.Extract(scene.frame, scene.box, params.crop, params.ground, &cloud, &stats, &why))
      << why;
  for (const Eigen::Vector3f& p : cloud.object_W)
    EXPECT_LT((p - Eigen::Vector3f(0.6f, 0, 0.5f)).norm(), 0.045f);

  camera_frame_t empty = scene.frame;
  std::fill(empty.depth.begin(), empty.depth.end(), 0);
  EXPECT_FALSE(cropper.Extract(empty, scene.box, params.crop, params.ground, &cloud, &stats, &why));
  EXPECT_EQ(why, "no valid depth in the box");

  EXPECT_FALSE(cropper.Extract(scene.frame, Box{500, 300, 600, 400}, params.crop, params.ground,
                               &cloud, &stats, &why));
  EXPECT_NE(why.find("outside the 424x240 image"), std::string::npos) << why;

  camera_frame_t truncated = scene.frame;
  truncated.depth.resize(10);
  EXPECT_FALSE(
      cropper.Extract(truncated, scene.box, params.crop, params.ground, &cloud, &stats, &why));
  EXPECT_NE(why.find("depth buffer size"), std::string::npos) << why;
}

}  // namespace
}  // namespace quadsag::grasping
