#include "quadsag/render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "test_helpers.hpp"

namespace quadsag::render {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(CameraModel, DefaultAndTestModelsAreValid) {
  std::string error;
  EXPECT_TRUE(CameraModel{}.IsValid(&error)) << error;
  EXPECT_TRUE(testing::TestModel().IsValid(&error)) << error;
}

TEST(CameraModel, InvalidFieldsGiveExactMessages) {
  std::string error;
  CameraModel model;
  model.width = 0;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera image size must be positive, got 0x240");
  model = {};
  model.fy = -1.0;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera focal lengths must be positive and finite, got fx 212, fy -1");
  model = {};
  model.cx = kNan;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera principal point must be finite, got cx nan, cy 119.5");
  model = {};
  model.near_clip = 0.0;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera near clip must be positive and finite, got 0");
  model = {};
  model.far_clip = 0.01;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera far clip must be finite and greater than the near clip 0.02, got 0.01");
  model = {};
  model.depth_min = -0.1;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera depth_min must be non-negative and finite, got -0.1");
  model = {};
  model.depth_max = 0.1;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error, "camera depth_max must be finite and greater than depth_min 0.18, got 0.1");
  model = {};
  model.far_clip = 100.0;
  model.depth_max = 70.0;
  EXPECT_FALSE(model.IsValid(&error));
  EXPECT_EQ(error,
            "camera depth_max 70 m does not fit the uint16 millimetre depth image (at most "
            "65.535)");
}

TEST(LookAt, FollowsTheOpticalConvention) {
  // Looking along world +x with z up: image right is world -y, image down is world -z.
  const auto X_WC = LookAt({1, 2, 3}, {5, 2, 3}, {0, 0, 1});
  ASSERT_TRUE(X_WC.has_value());
  EXPECT_TRUE(X_WC->linear().col(0).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(X_WC->linear().col(1).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(X_WC->linear().col(2).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_EQ(X_WC->translation(), Eigen::Vector3d(1, 2, 3));
  // The target projects onto the principal point; a point above it onto a smaller v.
  const CameraModel model = testing::TestModel();
  const Eigen::Isometry3d X_CW = X_WC->inverse();
  const auto centre = Project(model, X_CW * Eigen::Vector3d(5, 2, 3));
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), model.cx, 1e-9);
  EXPECT_NEAR(centre->y(), model.cy, 1e-9);
  const auto above = Project(model, X_CW * Eigen::Vector3d(5, 2, 4));
  ASSERT_TRUE(above.has_value());
  EXPECT_LT(above->y(), model.cy);
}

TEST(LookAt, DegenerateInputsAreRejected) {
  std::string error;
  EXPECT_FALSE(LookAt({1, 1, 1}, {1, 1, 1}, {0, 0, 1}, &error).has_value());
  EXPECT_EQ(error, "LookAt: eye and target coincide");
  EXPECT_FALSE(LookAt({0, 0, 1}, {0, 0, 0}, {0, 0, 1}, &error).has_value());
  EXPECT_EQ(error, "LookAt: up is zero, huge or parallel to the view direction");
  EXPECT_FALSE(LookAt({0, 0, kNan}, {0, 0, 0}, {0, 0, 1}, &error).has_value());
  EXPECT_EQ(error, "LookAt: eye, target and up must be finite");
  EXPECT_FALSE(LookAt({0, 0, 1e300}, {0, 0, -1e300}, {1, 0, 0}, &error).has_value());
  EXPECT_EQ(error, "LookAt: eye and target are too far apart");
  EXPECT_FALSE(LookAt({0, 0, 1}, {0, 0, 0}, {1e200, 0, 0}, &error).has_value());
  EXPECT_EQ(error, "LookAt: up is zero, huge or parallel to the view direction");
}

TEST(Project, PinholeFormulaAndBehindTheCamera) {
  const CameraModel model = testing::TestModel();
  const auto uv = Project(model, {0.2, -0.1, 2.0});
  ASSERT_TRUE(uv.has_value());
  EXPECT_DOUBLE_EQ(uv->x(), 300.0 * 0.1 + 212.0);
  EXPECT_DOUBLE_EQ(uv->y(), 310.0 * -0.05 + 120.0);
  EXPECT_FALSE(Project(model, {0, 0, -1}).has_value());
  EXPECT_FALSE(Project(model, {0, 0, 0}).has_value());
}

TEST(PixelRays, ExpandsRaysOnceAndUpdatesOnNewIntrinsics) {
  PixelRays rays(640, 480);
  CameraModel model = testing::TestModel();
  ASSERT_TRUE(rays.Update(model));
  EXPECT_DOUBLE_EQ(rays.x(212), 0.0);
  EXPECT_DOUBLE_EQ(rays.x(512 - 200), 100.0 / 300.0);
  EXPECT_DOUBLE_EQ(rays.y(0), -120.0 / 310.0);
  EXPECT_NEAR(rays.UnitDirection(212, 120).z(), 1.0, 1e-15);
  EXPECT_NEAR(rays.UnitDirection(17, 3).norm(), 1.0, 1e-15);
  model.fx = 150.0;
  ASSERT_TRUE(rays.Update(model));
  EXPECT_DOUBLE_EQ(rays.x(512 - 200), 100.0 / 150.0);
  model.width = 641;
  EXPECT_FALSE(rays.Update(model));
}

TEST(ModelFromHorizontalFov, CentredSquarePixels) {
  const CameraModel model = ModelFromHorizontalFov(640, 480, std::numbers::pi / 2);
  EXPECT_NEAR(model.fx, 320.0, 1e-9);
  EXPECT_EQ(model.fx, model.fy);
  EXPECT_EQ(model.cx, 319.5);
  EXPECT_EQ(model.cy, 239.5);
  std::string error;
  EXPECT_TRUE(model.IsValid(&error)) << error;
}

}  // namespace
}  // namespace quadsag::render
