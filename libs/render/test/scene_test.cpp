#include "quadsag/render/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_helpers.hpp"

namespace quadsag::render {
namespace {

using testing::MakePrimitive;
using testing::Translation;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Shape, ValidShapesPass) {
  std::string error;
  EXPECT_TRUE(Shape::Sphere(0.1).IsValid(&error)) << error;
  EXPECT_TRUE(Shape::Box({0.1, 0.2, 0.3}).IsValid(&error)) << error;
  EXPECT_TRUE(Shape::Cylinder(0.1, 0.5).IsValid(&error)) << error;
  EXPECT_TRUE(Shape::Capsule(0.1, 0.0).IsValid(&error)) << error;
  EXPECT_TRUE(Shape::GroundPlane().IsValid(&error)) << error;
  EXPECT_TRUE(Shape::GroundPlane(0.5, {10, 10, 10}).IsValid(&error)) << error;
}

TEST(Shape, InvalidShapesGiveExactMessages) {
  std::string error;
  EXPECT_FALSE(Shape::Sphere(-1.0).IsValid(&error));
  EXPECT_EQ(error, "sphere radius must be positive and finite, got -1");
  EXPECT_FALSE(Shape::Sphere(kNan).IsValid(&error));
  EXPECT_EQ(error, "sphere radius must be positive and finite, got nan");
  EXPECT_FALSE(Shape::Box({0.1, 0.0, 0.1}).IsValid(&error));
  EXPECT_EQ(error, "box half size y must be positive and finite, got 0");
  EXPECT_FALSE(Shape::Cylinder(0.1, 0.0).IsValid(&error));
  EXPECT_EQ(error, "cylinder length must be positive and finite, got 0");
  EXPECT_FALSE(Shape::Capsule(0.0, 0.2).IsValid(&error));
  EXPECT_EQ(error, "capsule radius must be positive and finite, got 0");
  EXPECT_FALSE(Shape::Capsule(0.1, -0.2).IsValid(&error));
  EXPECT_EQ(error, "capsule length must be non-negative and finite, got -0.2");
  EXPECT_FALSE(Shape::GroundPlane(-0.5).IsValid(&error));
  EXPECT_EQ(error, "ground plane checker size must be non-negative and finite, got -0.5");
}

TEST(Shape, BoundingRadiusHoldsTheShape) {
  EXPECT_DOUBLE_EQ(Shape::Sphere(0.3).BoundingRadius(), 0.3);
  EXPECT_DOUBLE_EQ(Shape::Box({0.3, 0.4, 1.2}).BoundingRadius(), 1.3);
  EXPECT_DOUBLE_EQ(Shape::Cylinder(0.3, 0.8).BoundingRadius(), 0.5);
  EXPECT_DOUBLE_EQ(Shape::Capsule(0.1, 0.4).BoundingRadius(), 0.3);
  EXPECT_TRUE(std::isinf(Shape::GroundPlane().BoundingRadius()));
}

TEST(Pose, RejectsNonFiniteNonOrthonormalAndReflections) {
  std::string error;
  EXPECT_TRUE(IsValidPose(Eigen::Isometry3d::Identity(), &error)) << error;
  Eigen::Isometry3d X = Translation(kNan, 0, 0);
  EXPECT_FALSE(IsValidPose(X, &error));
  EXPECT_EQ(error, "pose has a non-finite entry");
  X = Eigen::Isometry3d::Identity();
  X.linear()(0, 0) = 2.0;
  EXPECT_FALSE(IsValidPose(X, &error));
  EXPECT_EQ(error, "pose rotation is not orthonormal (|R^T R - I| = 3)");
  X = Eigen::Isometry3d::Identity();
  X.linear()(2, 2) = -1.0;
  EXPECT_FALSE(IsValidPose(X, &error));
  EXPECT_EQ(error, "pose rotation is a reflection (det R < 0)");
}

TEST(Scene, AddReturnsStableIndicesAndRejectsBadPrimitives) {
  Scene scene;
  std::string error;
  EXPECT_EQ(scene.Add(MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1), &error), 0);
  EXPECT_EQ(scene.Add(MakePrimitive(Shape::Box({1, 1, 1}), Translation(0, 0, 3), 2), &error), 1);
  EXPECT_EQ(scene.Add(MakePrimitive(Shape::Sphere(-1.0), Translation(0, 0, 1), 3), &error), -1);
  EXPECT_EQ(error, "primitive 2: sphere radius must be positive and finite, got -1");
  EXPECT_EQ(scene.Add(MakePrimitive(Shape::Sphere(1.0), Translation(0, kNan, 1), 3), &error), -1);
  EXPECT_EQ(error, "primitive 2: pose has a non-finite entry");
  EXPECT_EQ(scene.Add(MakePrimitive(Shape::Sphere(1.0), Translation(0, 0, 1), -4), &error), -1);
  EXPECT_EQ(error, "primitive 2: id must be non-negative, got -4");
  EXPECT_EQ(scene.size(), 2);
  EXPECT_EQ(scene.primitive(1).id, 2);
}

TEST(Scene, SetPoseUpdatesInPlaceAndRejectsBadInput) {
  Scene scene;
  scene.Add(MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1));
  const Primitive* address = &scene.primitive(0);
  std::string error;
  EXPECT_TRUE(scene.SetPose(0, Translation(1, 2, 3), &error)) << error;
  EXPECT_EQ(&scene.primitive(0), address);
  EXPECT_EQ(scene.primitive(0).X_WP.translation(), Eigen::Vector3d(1, 2, 3));

  EXPECT_FALSE(scene.SetPose(0, Translation(kNan, 0, 0), &error));
  EXPECT_EQ(error, "primitive 0: pose has a non-finite entry");
  EXPECT_EQ(scene.primitive(0).X_WP.translation(), Eigen::Vector3d(1, 2, 3));  // unchanged
  EXPECT_FALSE(scene.SetPose(1, Translation(0, 0, 0), &error));
  EXPECT_EQ(error, "primitive index 1 out of range [0, 1)");
  EXPECT_FALSE(scene.SetPose(-1, Translation(0, 0, 0), &error));
  EXPECT_EQ(error, "primitive index -1 out of range [0, 1)");
  EXPECT_FALSE(scene.SetPose(0, Translation(kNan, 0, 0), nullptr));  // no error string: fine
}

TEST(Scene, QuaternionPoseIsNormalisedAndMatchesTheIsometry) {
  Scene scene;
  scene.Add(MakePrimitive(Shape::Box({0.1, 0.2, 0.3}), Translation(0, 0, 1), 1));
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  std::string error;
  // w-x-y-z, scaled by 3: SetPose normalises.
  const Eigen::Quaterniond scaled(3 * q.w(), 3 * q.x(), 3 * q.y(), 3 * q.z());
  ASSERT_TRUE(scene.SetPose(0, Eigen::Vector3d(0.1, 0.2, 0.3), scaled, &error)) << error;
  EXPECT_TRUE(scene.primitive(0).X_WP.linear().isApprox(q.toRotationMatrix(), 1e-12));
  EXPECT_EQ(scene.primitive(0).X_WP.translation(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_FALSE(scene.SetPose(0, Eigen::Vector3d::Zero(), Eigen::Quaterniond(0, 0, 0, 0), &error));
  EXPECT_EQ(error, "primitive 0: quaternion must be finite and non-zero, norm 0");
}

TEST(Scene, SetColorAndVisibility) {
  Scene scene;
  scene.Add(MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1));
  std::string error;
  EXPECT_TRUE(scene.SetColor(0, {1, 2, 3}, &error));
  EXPECT_EQ(scene.primitive(0).color, (Rgb{1, 2, 3}));
  EXPECT_TRUE(scene.SetVisible(0, false, &error));
  EXPECT_FALSE(scene.primitive(0).visible);
  EXPECT_FALSE(scene.SetColor(3, {1, 2, 3}, &error));
  EXPECT_EQ(error, "primitive index 3 out of range [0, 1)");
}

}  // namespace
}  // namespace quadsag::render
