#include "quadsag/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "test_helpers.hpp"

namespace quadsag::render {
namespace {

using testing::AddOrDie;
using testing::MakePrimitive;
using testing::MakeRenderer;
using testing::Pose;
using testing::TestModel;
using testing::Translation;
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

// Ray through pixel (u, v) in the optical frame, scaled so that its z is 1.
Vec3 PixelRay(const CameraModel& model, double u, double v) {
  return {(u - model.cx) / model.fx, (v - model.cy) / model.fy, 1.0};
}

// Nearest t >= 0 with |t d - c| = r, or NaN.
double RaySphereDepth(const Vec3& d, const Vec3& c, double r) {
  const double a = d.dot(d);
  const double b = d.dot(c);
  const double disc = b * b - a * (c.dot(c) - r * r);
  if (disc < 0) return kNan;
  return (b - std::sqrt(disc)) / a;
}

struct Blob {
  int count = 0;
  double u = 0.0;
  double v = 0.0;
};

Blob FindBlob(const Images& images, int32_t id) {
  Blob blob;
  for (int v = 0; v < images.height(); ++v) {
    for (int u = 0; u < images.width(); ++u) {
      if (images.InstanceAt(u, v) != id) continue;
      ++blob.count;
      blob.u += u;
      blob.v += v;
    }
  }
  if (blob.count > 0) {
    blob.u /= blob.count;
    blob.v /= blob.count;
  }
  return blob;
}

int CountRowRun(const Images& images, int v, int32_t id) {
  int count = 0;
  for (int u = 0; u < images.width(); ++u) count += images.InstanceAt(u, v) == id;
  return count;
}

int CountColumnRun(const Images& images, int u, int32_t id) {
  int count = 0;
  for (int v = 0; v < images.height(); ++v) count += images.InstanceAt(u, v) == id;
  return count;
}

class RendererTest : public ::testing::Test {
 protected:
  bool RenderOk(const Scene& scene, const Camera& camera) {
    std::string error;
    const bool ok = renderer_->Render(scene, camera, &images_, &error);
    EXPECT_TRUE(ok) << error;
    return ok;
  }
  Camera DefaultCamera() const {
    Camera camera;
    camera.model = TestModel();
    return camera;
  }

  std::unique_ptr<Renderer> renderer_ = MakeRenderer();
  Images images_ = renderer_->MakeImages();
};

TEST_F(RendererTest, SphereLandsAtItsPinholeProjectionWithExactDepth) {
  const Camera camera = DefaultCamera();
  const Vec3 centres_C[] = {{0, 0, 1}, {0.3, -0.2, 1.5}, {-0.5, 0.25, 2.0}, {0.8, 0.3, 3.0}};
  for (const Vec3& c : centres_C) {
    SCOPED_TRACE(::testing::Message() << "sphere at " << c.transpose());
    const double radius = 0.1;
    Scene scene;
    AddOrDie(&scene, MakePrimitive(Shape::Sphere(radius), Translation(c.x(), c.y(), c.z()), 7));
    ASSERT_TRUE(RenderOk(scene, camera));
    const Blob blob = FindBlob(images_, 7);
    const Vec2 expected = *Project(camera.model, c);
    ASSERT_GT(blob.count, 50);
    EXPECT_NEAR(blob.u, expected.x(), 1.0);
    EXPECT_NEAR(blob.v, expected.y(), 1.0);

    // Depth at the pixel of the centre: z of the nearest surface point along the centre's ray.
    const int u = static_cast<int>(std::lround(expected.x()));
    const int v = static_cast<int>(std::lround(expected.y()));
    const double nearest_z = (c.norm() - radius) * c.z() / c.norm();
    EXPECT_NEAR(images_.DepthMAt(u, v), nearest_z, 0.002);
    EXPECT_NEAR(images_.DepthMmAt(u, v), 1000.0 * nearest_z, 2.0);
    // And exactly the ray-sphere intersection of that pixel's ray.
    const double pixel_z = RaySphereDepth(PixelRay(camera.model, u, v), c, radius);
    EXPECT_NEAR(images_.DepthMAt(u, v), pixel_z, 1e-6);
  }
}

TEST_F(RendererTest, SphereSeenThroughAMovedCameraLandsAtItsProjection) {
  Camera camera = DefaultCamera();
  camera.X_WC = *LookAt({1, 2, 0.5}, {3, 2.5, 0.3}, {0, 0, 1});
  const Vec3 p_C(-0.2, 0.1, 1.2);
  const Vec3 p_W = camera.X_WC * p_C;
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.05), Translation(p_W.x(), p_W.y(), p_W.z()), 3));
  ASSERT_TRUE(RenderOk(scene, camera));
  const Blob blob = FindBlob(images_, 3);
  const Vec2 expected = *Project(camera.model, p_C);
  ASSERT_GT(blob.count, 50);
  EXPECT_NEAR(blob.u, expected.x(), 1.0);
  EXPECT_NEAR(blob.v, expected.y(), 1.0);
}

TEST_F(RendererTest, EveryPixelOfARandomSphereMatchesTheAnalyticRayTest) {
  const Camera camera = DefaultCamera();
  const Vec3 c(0.15, -0.1, 0.9);
  const double radius = 0.2;
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(radius), Translation(c.x(), c.y(), c.z()), 5));
  ASSERT_TRUE(RenderOk(scene, camera));
  int mismatches = 0;
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      const double z = RaySphereDepth(PixelRay(camera.model, u, v), c, radius);
      const bool hit = !std::isnan(z);
      mismatches += hit != (images_.InstanceAt(u, v) == 5);
      if (hit) {
        EXPECT_NEAR(images_.DepthMAt(u, v), z, 1e-6);
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST_F(RendererTest, FaceOnBoxGivesADepthPlaneExactlyAtItsFace) {
  const Camera camera = DefaultCamera();
  const Vec3 centre(0.05, -0.02, 1.0);
  const Vec3 half(0.2, 0.1, 0.05);
  for (const double roll : {0.0, 0.5}) {  // rotation about the optical axis keeps it face-on
    SCOPED_TRACE(::testing::Message() << "roll " << roll);
    Scene scene;
    AddOrDie(&scene, MakePrimitive(Shape::Box(half),
                                   Pose(centre, Eigen::AngleAxisd(roll, Vec3::UnitZ())), 9));
    ASSERT_TRUE(RenderOk(scene, camera));
    const double face_z = centre.z() - half.z();
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(roll).toRotationMatrix();
    int hits = 0;
    int mismatches = 0;
    for (int v = 0; v < images_.height(); ++v) {
      for (int u = 0; u < images_.width(); ++u) {
        // Independent expectation: where the pixel's ray meets the face plane, in face coords.
        const Vec3 p = face_z * PixelRay(camera.model, u, v);
        const Eigen::Vector2d q = R.transpose() * (p.head<2>() - centre.head<2>());
        const double margin = std::min(half.x() - std::abs(q.x()), half.y() - std::abs(q.y()));
        if (std::abs(margin) < 1e-9) continue;  // pixel centre exactly on an edge
        const bool expected_hit = margin > 0;
        const bool hit = images_.InstanceAt(u, v) == 9;
        mismatches += expected_hit != hit;
        if (!hit) continue;
        ++hits;
        EXPECT_NEAR(images_.DepthMAt(u, v), face_z, 1e-6);
        EXPECT_EQ(images_.DepthMmAt(u, v), 950);
      }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(hits, 1000);
  }
}

// Signed distance of p to a box with half sizes h centred at its frame's origin.
double BoxDistance(const Vec3& p, const Vec3& h) {
  const Vec3 q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST_F(RendererTest, TiltedBoxHitsLieOnItsSurface) {
  const Camera camera = DefaultCamera();
  const Eigen::Isometry3d X_WP =
      Pose({-0.1, 0.05, 1.3}, Eigen::AngleAxisd(0.6, Vec3(0.3, 1, 0.2).normalized()));
  const Vec3 half(0.15, 0.2, 0.1);
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Box(half), X_WP, 4));
  ASSERT_TRUE(RenderOk(scene, camera));
  int hits = 0;
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      if (images_.InstanceAt(u, v) != 4) continue;
      ++hits;
      const Vec3 p_C = images_.DepthMAt(u, v) * PixelRay(camera.model, u, v);
      ASSERT_NEAR(BoxDistance(X_WP.inverse() * p_C, half), 0.0, 1e-5) << u << "," << v;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST_F(RendererTest, CylinderAcrossTheViewHasTheAnalyticSilhouette) {
  const Camera camera = DefaultCamera();
  const double radius = 0.05;
  const double length = 0.4;
  const double z = 1.0;
  Scene scene;
  // Local z along the camera's x: the cylinder lies across the image.
  AddOrDie(&scene, MakePrimitive(Shape::Cylinder(radius, length),
                                 Pose({0, 0, z}, Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())), 2));
  ASSERT_TRUE(RenderOk(scene, camera));
  const int u0 = static_cast<int>(camera.model.cx);
  const int v0 = static_cast<int>(camera.model.cy);
  // Height: tangents from the optical centre to the circular cross-section.
  const double expected_height = 2 * camera.model.fy * radius / std::sqrt(z * z - radius * radius);
  // Width: the cap rims' nearest points, at x = +-L/2 and depth z - r.
  const double expected_width = 2 * camera.model.fx * (length / 2) / (z - radius);
  EXPECT_NEAR(CountColumnRun(images_, u0, 2), expected_height, 1.0);
  EXPECT_NEAR(CountRowRun(images_, v0, 2), expected_width, 1.0);
  EXPECT_NEAR(images_.DepthMAt(u0, v0), z - radius, 1e-6);
}

TEST_F(RendererTest, CylinderEndOnShowsItsCapAsADisc) {
  const Camera camera = DefaultCamera();
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Cylinder(0.1, 0.5), Translation(0, 0, 1.5), 2));
  ASSERT_TRUE(RenderOk(scene, camera));
  const double cap_z = 1.5 - 0.25;
  const int u0 = static_cast<int>(camera.model.cx);
  const int v0 = static_cast<int>(camera.model.cy);
  EXPECT_NEAR(CountRowRun(images_, v0, 2), 2 * camera.model.fx * 0.1 / cap_z, 1.0);
  EXPECT_NEAR(CountColumnRun(images_, u0, 2), 2 * camera.model.fy * 0.1 / cap_z, 1.0);
  EXPECT_NEAR(images_.DepthMAt(u0, v0), cap_z, 1e-6);
}

TEST_F(RendererTest, CapsuleAcrossTheViewHasTheAnalyticSilhouette) {
  const Camera camera = DefaultCamera();
  const double radius = 0.05;
  const double length = 0.3;
  const double z = 1.0;
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Capsule(radius, length),
                                 Pose({0, 0, z}, Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())), 6));
  ASSERT_TRUE(RenderOk(scene, camera));
  const int u0 = static_cast<int>(camera.model.cx);
  const int v0 = static_cast<int>(camera.model.cy);
  const double expected_height = 2 * camera.model.fy * radius / std::sqrt(z * z - radius * radius);
  // Width: tangent from the optical centre to the end sphere centred at (L/2, 0, z).
  const double end_distance = std::hypot(length / 2, z);
  const double tangent_angle = std::atan2(length / 2, z) + std::asin(radius / end_distance);
  const double expected_width = 2 * camera.model.fx * std::tan(tangent_angle);
  EXPECT_NEAR(CountColumnRun(images_, u0, 6), expected_height, 1.0);
  EXPECT_NEAR(CountRowRun(images_, v0, 6), expected_width, 1.0);
  EXPECT_NEAR(images_.DepthMAt(u0, v0), z - radius, 1e-6);
}

// Distance from p to the segment of a z-aligned capsule's axis, minus its radius.
double CapsuleDistance(const Vec3& p, double radius, double length) {
  const double z = std::clamp(p.z(), -length / 2, length / 2);
  return (p - Vec3(0, 0, z)).norm() - radius;
}

double CylinderDistance(const Vec3& p, double radius, double length) {
  const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - radius, std::abs(p.z()) - length / 2);
  return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
}

TEST_F(RendererTest, TiltedCylinderAndCapsuleHitsLieOnTheirSurfaces) {
  const Camera camera = DefaultCamera();
  const Eigen::Isometry3d X_cylinder =
      Pose({-0.25, 0.0, 1.2}, Eigen::AngleAxisd(0.8, Vec3(1, 0.4, 0).normalized()));
  const Eigen::Isometry3d X_capsule =
      Pose({0.25, 0.05, 1.0}, Eigen::AngleAxisd(-0.9, Vec3(0.2, 1, 0.3).normalized()));
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Cylinder(0.08, 0.4), X_cylinder, 1));
  AddOrDie(&scene, MakePrimitive(Shape::Capsule(0.06, 0.3), X_capsule, 2));
  ASSERT_TRUE(RenderOk(scene, camera));
  int hits[3] = {0, 0, 0};
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      const int32_t id = images_.InstanceAt(u, v);
      if (id == 0) continue;
      ++hits[id];
      const Vec3 p_C = images_.DepthMAt(u, v) * PixelRay(camera.model, u, v);
      const double distance = id == 1 ? CylinderDistance(X_cylinder.inverse() * p_C, 0.08, 0.4)
                                      : CapsuleDistance(X_capsule.inverse() * p_C, 0.06, 0.3);
      ASSERT_NEAR(distance, 0.0, 1e-5) << "id " << id << " at " << u << "," << v;
    }
  }
  EXPECT_GT(hits[1], 1000);
  EXPECT_GT(hits[2], 1000);
}

TEST_F(RendererTest, TiltedCapsuleCoversExactlyThePixelsWhoseRayPassesWithinItsRadius) {
  const Camera camera = DefaultCamera();
  const Vec3 centre(0.1, -0.05, 0.9);
  const Vec3 axis = Vec3(0.6, 0.3, 0.74).normalized();
  const double radius = 0.07;
  const double length = 0.35;
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Capsule(radius, length),
                                 Pose(centre, Eigen::AngleAxisd(Eigen::Quaterniond::FromTwoVectors(
                                                  Vec3::UnitZ(), axis))),
                                 3));
  ASSERT_TRUE(RenderOk(scene, camera));
  int hits = 0;
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      // Squared distance from the ray's line to centre + s axis is quadratic in s: minimise it
      // over the segment.
      const Vec3 d = PixelRay(camera.model, u, v).normalized();
      const auto distance_squared = [&](double s) {
        const Vec3 p = centre + s * axis;
        return p.squaredNorm() - std::pow(p.dot(d), 2);
      };
      const double a = 1.0 - std::pow(axis.dot(d), 2);
      const double b = centre.dot(axis) - centre.dot(d) * axis.dot(d);
      const double s = std::clamp(-b / a, -length / 2, length / 2);
      const double distance = std::sqrt(std::max(0.0, distance_squared(s)));
      if (std::abs(distance - radius) < 1e-7) continue;  // grazing pixel
      const bool expected = distance < radius;
      ASSERT_EQ(images_.InstanceAt(u, v) == 3, expected) << u << "," << v;
      hits += expected;
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST_F(RendererTest, BigBoxInFrontHidesTheSphereCompletely) {
  const Camera camera = DefaultCamera();
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.2), Translation(0, 0, 2.0), 1));
  AddOrDie(&scene, MakePrimitive(Shape::Box({1.0, 1.0, 0.01}), Translation(0, 0, 0.5), 2));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(FindBlob(images_, 1).count, 0);
  EXPECT_GT(FindBlob(images_, 2).count, 0);
  // Same result with the occluder added first.
  Scene reversed;
  AddOrDie(&reversed, MakePrimitive(Shape::Box({1.0, 1.0, 0.01}), Translation(0, 0, 0.5), 2));
  AddOrDie(&reversed, MakePrimitive(Shape::Sphere(0.2), Translation(0, 0, 2.0), 1));
  ASSERT_TRUE(RenderOk(reversed, camera));
  EXPECT_EQ(FindBlob(images_, 1).count, 0);
}

TEST_F(RendererTest, PartialOcclusionIsPerPixelCorrect) {
  const Camera camera = DefaultCamera();
  const Vec3 sphere_centre(0.0, 0.0, 1.5);
  const double radius = 0.2;
  // Box covering x in [-1, 0.02], y in [-0.5, 0.5], front face at z = 0.59.
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(radius), Translation(0, 0, 1.5), 1));
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.51, 0.5, 0.01}), Translation(-0.49, 0, 0.6), 2));
  ASSERT_TRUE(RenderOk(scene, camera));
  int counts[3] = {0, 0, 0};
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      const Vec3 d = PixelRay(camera.model, u, v);
      const Vec3 on_face = 0.59 * d;
      const bool box = on_face.x() >= -1.0 && on_face.x() <= 0.02 && std::abs(on_face.y()) <= 0.5;
      const bool sphere = !std::isnan(RaySphereDepth(d, sphere_centre, radius));
      const int32_t expected = box ? 2 : (sphere ? 1 : 0);
      ASSERT_EQ(images_.InstanceAt(u, v), expected) << u << "," << v;
      ++counts[expected];
    }
  }
  EXPECT_GT(counts[1], 500);  // part of the sphere is still visible
  EXPECT_GT(counts[2], 500);
}

TEST_F(RendererTest, DepthOutsideTheSensorRangeReadsZeroButStillShowsInRgb) {
  Camera camera = DefaultCamera();
  camera.model.depth_min = 0.18;
  camera.model.depth_max = 5.0;
  const Rgb background = renderer_->options().background;
  for (const double surface_z : {0.1, 7.0}) {
    SCOPED_TRACE(::testing::Message() << "surface at " << surface_z);
    Scene scene;
    AddOrDie(&scene, MakePrimitive(Shape::Box({0.5, 0.5, 0.01}),
                                   Translation(0, 0, surface_z + 0.01), 8, {250, 20, 20}));
    ASSERT_TRUE(RenderOk(scene, camera));
    const int u0 = 212;
    const int v0 = 120;
    EXPECT_EQ(images_.DepthMmAt(u0, v0), 0);
    EXPECT_NEAR(images_.DepthMAt(u0, v0), surface_z, 1e-6);
    EXPECT_EQ(images_.InstanceAt(u0, v0), 8);
    EXPECT_NE(images_.RgbAt(u0, v0), background);
  }
  // Just inside the range: measured.
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.5, 0.5, 0.01}), Translation(0, 0, 0.2 + 0.01), 8));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(images_.DepthMmAt(212, 120), 200);
}

TEST_F(RendererTest, ClipPlanesDropSurfacesEntirely) {
  Camera camera = DefaultCamera();
  camera.model.near_clip = 0.05;
  camera.model.far_clip = 10.0;
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.5), Translation(0, 0, 12.0), 1));  // beyond far
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, -1.0), 2));  // behind
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.1, 0.1, 0.01}), Translation(0.5, 0, 0.03), 3));
  ASSERT_TRUE(RenderOk(scene, camera));
  for (const int32_t id : {1, 2, 3}) EXPECT_EQ(FindBlob(images_, id).count, 0) << id;
  EXPECT_EQ(images_.RgbAt(212, 120), renderer_->options().background);
  EXPECT_EQ(images_.DepthMAt(212, 120), 0.0f);
}

TEST_F(RendererTest, CameraInsideAShapeSeesItsInsideBeyondTheNearPlane) {
  const Camera camera = DefaultCamera();
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(1.0), Translation(0, 0, 0.2), 1));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(FindBlob(images_, 1).count, images_.width() * images_.height());
  EXPECT_NEAR(images_.DepthMAt(212, 120), 1.2, 1e-6);
}

TEST_F(RendererTest, BoxCrossingTheNearPlaneIsPerPixelCorrect) {
  // A strip from behind the camera (z = -1) to z = 3, to the right of and below the optical
  // axis: several corners are behind the camera, so the conservative bound is in use.
  const Camera camera = DefaultCamera();
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.2, 0.05, 2.0}), Translation(0.3, 0.25, 1.0), 1));
  ASSERT_TRUE(RenderOk(scene, camera));
  int hits = 0;
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      const Vec3 d = PixelRay(camera.model, u, v);
      // Depths t at which the ray is inside each slab, intersected with the visible range.
      double t_lo = camera.model.near_clip;
      double t_hi = 3.0;
      if (d.x() <= 0 || d.y() <= 0) {
        t_hi = -1;  // the strip is entirely at x > 0 and y > 0
      } else {
        t_lo = std::max({t_lo, 0.1 / d.x(), 0.2 / d.y()});
        t_hi = std::min({t_hi, 0.5 / d.x(), 0.3 / d.y()});
      }
      if (std::abs(t_hi - t_lo) < 1e-9) continue;  // grazing pixel
      const bool expected = t_lo < t_hi;
      ASSERT_EQ(images_.InstanceAt(u, v) == 1, expected) << u << "," << v;
      if (expected) {
        ++hits;
        EXPECT_NEAR(images_.DepthMAt(u, v), t_lo, 1e-5);
      }
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST_F(RendererTest, AbsurdlyFarPosesNeitherCrashNorDraw) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::GroundPlane(0.5), Eigen::Isometry3d::Identity(), 1));
  for (const Shape& shape : {Shape::Sphere(1e150), Shape::Box({1, 1, 1}), Shape::Capsule(1, 1),
                             Shape::Cylinder(1e200, 1e200)}) {
    AddOrDie(&scene, MakePrimitive(shape, Translation(1e300, -1e300, 1e300), 2));
  }
  Camera camera = DefaultCamera();
  camera.X_WC = Translation(0, 0, 1e300);
  ASSERT_TRUE(RenderOk(scene, camera));
  for (const float z : images_.depth_m()) ASSERT_TRUE(std::isfinite(z));
  camera.X_WC = Translation(-1e300, 0, 0);
  ASSERT_TRUE(RenderOk(scene, camera));
  for (const float z : images_.depth_m()) ASSERT_TRUE(std::isfinite(z));
}

TEST(RendererLambert, BrightnessFollowsTheCosineAfterAmbient) {
  RendererOptions options;
  options.ambient = 0.2;
  options.diffuse = 0.8;
  options.to_light_W = Vec3(0, 0, -1);  // towards the camera (identity X_WC)
  auto renderer = MakeRenderer(options);
  Images images = renderer->MakeImages();
  Camera camera;
  camera.model = TestModel();
  Scene scene;
  const Rgb color{200, 100, 50};
  AddOrDie(&scene, MakePrimitive(Shape::Box({0.3, 0.3, 0.01}), Translation(0, 0, 1), 1, color));
  ASSERT_TRUE(renderer->Render(scene, camera, &images));
  const Rgb facing = images.RgbAt(212, 120);
  const double angle = 60.0 * kPi / 180.0;
  ASSERT_TRUE(renderer->SetLight(Vec3(std::sin(angle), 0, -std::cos(angle)), 0.2, 0.8));
  ASSERT_TRUE(renderer->Render(scene, camera, &images));
  const Rgb tilted = images.RgbAt(212, 120);
  EXPECT_GT(facing.r, tilted.r);
  EXPECT_EQ(facing.r, 200);  // ambient + diffuse = 1
  EXPECT_EQ(facing.g, 100);
  const double ratio = (tilted.r / 200.0 - 0.2) / (facing.r / 200.0 - 0.2);
  EXPECT_NEAR(ratio, std::cos(angle), 0.01);
  const double ratio_g = (tilted.g / 100.0 - 0.2) / (facing.g / 100.0 - 0.2);
  EXPECT_NEAR(ratio_g, std::cos(angle), 0.02);
  // Light from behind the face: ambient only.
  ASSERT_TRUE(renderer->SetLight(Vec3(0, 0, 1), 0.2, 0.8));
  ASSERT_TRUE(renderer->Render(scene, camera, &images));
  EXPECT_EQ(images.RgbAt(212, 120).r, 40);
}

TEST(RendererLambert, SphereIsBrightestWhereItsNormalFacesTheLight) {
  RendererOptions options;
  options.to_light_W = Vec3(0, -1, -1);  // up in the image and towards the camera
  auto renderer = MakeRenderer(options);
  Images images = renderer->MakeImages();
  Camera camera;
  camera.model = TestModel();
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.2), Translation(0, 0, 1), 1));
  ASSERT_TRUE(renderer->Render(scene, camera, &images));
  // Column through the centre: brightness decreases from top to bottom of the blob.
  const int u = 212;
  int top = -1;
  int bottom = -1;
  for (int v = 0; v < images.height(); ++v) {
    if (images.InstanceAt(u, v) != 1) continue;
    if (top < 0) top = v;
    bottom = v;
  }
  ASSERT_GT(bottom - top, 20);
  EXPECT_GT(images.RgbAt(u, top + 2).r, images.RgbAt(u, 120).r);
  EXPECT_GT(images.RgbAt(u, 120).r, images.RgbAt(u, bottom - 2).r);
}

TEST_F(RendererTest, CameraLookingDownAtTheGroundSeesItsHeight) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::GroundPlane(0.5, {40, 40, 40}),
                                 Eigen::Isometry3d::Identity(), 1, {220, 220, 220}));
  const double h = 1.3;
  Camera camera = DefaultCamera();
  camera.X_WC = *LookAt({0.3, 0.2, h}, {0.3, 0.2, 0.0}, {1, 0, 0});
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_NEAR(images_.DepthMAt(212, 120), h, 1e-6);
  EXPECT_EQ(images_.DepthMmAt(212, 120), 1300);
  // Looking straight down, the whole image is at depth h, and the checker parity of each pixel
  // follows from where its ray meets the ground.
  const Eigen::Matrix3d& R_WC = camera.X_WC.linear();
  std::set<int> reds;
  for (int v = 0; v < images_.height(); ++v) {
    for (int u = 0; u < images_.width(); ++u) {
      ASSERT_NEAR(images_.DepthMAt(u, v), h, 1e-5);
      const Vec3 p_W = camera.X_WC.translation() + R_WC * (h * PixelRay(camera.model, u, v));
      const double fx = p_W.x() / 0.5 - std::floor(p_W.x() / 0.5);
      const double fy = p_W.y() / 0.5 - std::floor(p_W.y() / 0.5);
      if (std::min({fx, 1 - fx, fy, 1 - fy}) < 1e-6) continue;  // on a checker line
      const bool odd = (static_cast<int>(std::floor(p_W.x() / 0.5)) +
                        static_cast<int>(std::floor(p_W.y() / 0.5))) %
                           2 !=
                       0;
      const int red = images_.RgbAt(u, v).r;
      reds.insert(red);
      ASSERT_EQ(odd, red < 100) << u << "," << v;
    }
  }
  EXPECT_EQ(reds.size(), 2u);
}

TEST_F(RendererTest, TiltedCameraSeesTheGroundAlongItsAxis) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::GroundPlane(), Eigen::Isometry3d::Identity(), 1));
  const double h = 0.8;
  // Below the horizon, by less than half the vertical field of view (21 degrees).
  const double pitch = 15.0 * kPi / 180.0;
  Camera camera = DefaultCamera();
  camera.X_WC = *LookAt({0, 0, h}, {std::cos(pitch), 0, h - std::sin(pitch)}, {0, 0, 1});
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_NEAR(images_.DepthMAt(212, 120), h / std::sin(pitch), 1e-5);
  // The sky (top rows) has no hit: background colour, depth 0, no instance.
  EXPECT_EQ(images_.InstanceAt(212, 0), 0);
  EXPECT_EQ(images_.DepthMmAt(212, 0), 0);
  EXPECT_EQ(images_.RgbAt(212, 0), renderer_->options().background);
}

TEST_F(RendererTest, ObjectsOnTheGroundOccludeIt) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::GroundPlane(), Eigen::Isometry3d::Identity(), 1));
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(0.3, 0.2, 0.1), 2));
  Camera camera = DefaultCamera();
  camera.X_WC = *LookAt({0.3, 0.2, 1.0}, {0.3, 0.2, 0.0}, {1, 0, 0});
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(images_.InstanceAt(212, 120), 2);
  EXPECT_NEAR(images_.DepthMAt(212, 120), 0.8, 1e-6);
  EXPECT_EQ(images_.InstanceAt(0, 0), 1);
}

TEST_F(RendererTest, HiddenPrimitivesAndMovedPosesAreHonoured) {
  const Camera camera = DefaultCamera();
  Scene scene;
  const int sphere = AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(images_.InstanceAt(212, 120), 1);
  ASSERT_TRUE(scene.SetPose(sphere, Translation(0.3, 0, 1)));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(images_.InstanceAt(212, 120), 0);
  EXPECT_EQ(images_.InstanceAt(212 + 90, 120), 1);
  ASSERT_TRUE(scene.SetVisible(sphere, false));
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_EQ(FindBlob(images_, 1).count, 0);
}

TEST_F(RendererTest, OneRendererServesCamerasOfDifferentSizesAndIntrinsics) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1));
  Camera video;
  video.model = ModelFromHorizontalFov(640, 480, 1.2);
  ASSERT_TRUE(RenderOk(scene, video));
  EXPECT_EQ(images_.width(), 640);
  EXPECT_EQ(images_.rgb().size(), 640u * 480u * 3u);
  const Blob big = FindBlob(images_, 1);
  ASSERT_TRUE(RenderOk(scene, DefaultCamera()));
  EXPECT_EQ(images_.width(), 424);
  EXPECT_EQ(images_.depth_mm().size(), 424u * 240u);
  const Blob small = FindBlob(images_, 1);
  EXPECT_NEAR(big.u, 319.5, 1.0);
  EXPECT_NEAR(small.u, 212.0, 1.0);
  EXPECT_NE(big.count, small.count);
}

TEST_F(RendererTest, NoiseOffIsDeterministic) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::GroundPlane(0.3), Eigen::Isometry3d::Identity(), 1));
  AddOrDie(&scene, MakePrimitive(Shape::Capsule(0.05, 0.2), Translation(0.5, 0, 0.1), 2));
  Camera camera = DefaultCamera();
  camera.X_WC = *LookAt({0, 0, 0.6}, {1, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(RenderOk(scene, camera));
  const std::vector<uint16_t> first(images_.depth_mm().begin(), images_.depth_mm().end());
  const std::vector<uint8_t> first_rgb(images_.rgb().begin(), images_.rgb().end());
  ASSERT_TRUE(RenderOk(scene, camera));
  EXPECT_TRUE(std::equal(first.begin(), first.end(), images_.depth_mm().begin()));
  EXPECT_TRUE(std::equal(first_rgb.begin(), first_rgb.end(), images_.rgb().begin()));
}

class DepthNoiseTest : public ::testing::Test {
 protected:
  // A wall at z = 2 filling the view.
  DepthNoiseTest() {
    AddOrDie(&scene_, MakePrimitive(Shape::Box({5, 5, 0.01}), Translation(0, 0, 2.01), 1));
    camera_.model = TestModel();
  }
  Scene scene_;
  Camera camera_;
};

TEST_F(DepthNoiseTest, GaussianStdGrowsWithZSquaredAndIsSeeded) {
  RendererOptions options;
  options.noise.enabled = true;
  options.noise.std_constant = 0.001;
  options.noise.std_per_z2 = 0.002;  // 1 + 8 = 9 mm at 2 m
  options.noise.seed = 42;
  auto renderer = MakeRenderer(options);
  Images images = renderer->MakeImages();
  ASSERT_TRUE(renderer->Render(scene_, camera_, &images));
  double sum = 0;
  double sum_squared = 0;
  int within_one_std = 0;
  int beyond_three_std = 0;
  const auto depth = images.depth_mm();
  for (const uint16_t mm : depth) {
    ASSERT_NE(mm, 0);
    sum += mm - 2000.0;
    sum_squared += (mm - 2000.0) * (mm - 2000.0);
    within_one_std += std::abs(mm - 2000.0) < 9.0;
    beyond_three_std += std::abs(mm - 2000.0) > 27.5;
  }
  const double n = static_cast<double>(depth.size());
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_squared / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.2);
  EXPECT_NEAR(std_dev, 9.0, 0.3);  // rounding to mm adds 1/12 mm^2 of variance
  // Shape: |e| < 9 mm means |e| <= 8.5 mm before rounding (erf(8.5 / 9 / sqrt 2) = 0.655);
  // beyond 27.5 mm (about 3 std): erfc(27.5 / 9 / sqrt 2) = 0.22 %.
  EXPECT_NEAR(within_one_std / n, 0.655, 0.01);
  EXPECT_NEAR(beyond_three_std / n, 0.0022, 0.0008);
  // depth_m stays exact.
  EXPECT_NEAR(images.DepthMAt(10, 10), 2.0, 1e-6);

  // Same seed, same image; another seed, another image.
  const std::vector<uint16_t> first(depth.begin(), depth.end());
  auto same = MakeRenderer(options);
  ASSERT_TRUE(same->Render(scene_, camera_, &images));
  EXPECT_TRUE(std::equal(first.begin(), first.end(), images.depth_mm().begin()));
  options.noise.seed = 43;
  auto other = MakeRenderer(options);
  ASSERT_TRUE(other->Render(scene_, camera_, &images));
  EXPECT_FALSE(std::equal(first.begin(), first.end(), images.depth_mm().begin()));
  // Reseed restarts the sequence.
  renderer->Reseed(42);
  ASSERT_TRUE(renderer->Render(scene_, camera_, &images));
  EXPECT_TRUE(std::equal(first.begin(), first.end(), images.depth_mm().begin()));
}

TEST_F(DepthNoiseTest, RandomDropoutRemovesTheConfiguredFraction) {
  RendererOptions options;
  options.noise.enabled = true;
  options.noise.random_dropout = 0.1;
  auto renderer = MakeRenderer(options);
  Images images = renderer->MakeImages();
  ASSERT_TRUE(renderer->Render(scene_, camera_, &images));
  int zeros = 0;
  for (const uint16_t mm : images.depth_mm()) {
    if (mm == 0) {
      ++zeros;
    } else {
      ASSERT_EQ(mm, 2000);  // no Gaussian noise configured
    }
  }
  const double fraction = zeros / static_cast<double>(images.pixel_count());
  EXPECT_NEAR(fraction, 0.1, 0.005);  // 3 sigma of a binomial over ~100k pixels is 0.003
  // Dropout never touches RGB or the exact depth.
  EXPECT_EQ(FindBlob(images, 1).count, static_cast<int>(images.pixel_count()));
}

TEST_F(DepthNoiseTest, EdgeDropoutHitsOnlyDepthDiscontinuities) {
  AddOrDie(&scene_, MakePrimitive(Shape::Sphere(0.2), Translation(0, 0, 1.0), 2));
  RendererOptions options;
  options.noise.enabled = true;
  options.noise.edge_dropout = 1.0;
  options.noise.edge_threshold = 0.05;
  auto renderer = MakeRenderer(options);
  Images images = renderer->MakeImages();
  ASSERT_TRUE(renderer->Render(scene_, camera_, &images));
  int dropped = 0;
  for (int v = 1; v + 1 < images.height(); ++v) {
    for (int u = 1; u + 1 < images.width(); ++u) {
      const int32_t id = images.InstanceAt(u, v);
      const bool boundary = images.InstanceAt(u - 1, v) != id ||
                            images.InstanceAt(u + 1, v) != id ||
                            images.InstanceAt(u, v - 1) != id || images.InstanceAt(u, v + 1) != id;
      const bool zero = images.DepthMmAt(u, v) == 0;
      if (boundary) {
        EXPECT_TRUE(zero) << u << "," << v;
        ++dropped;
      } else if (id == 1) {
        EXPECT_FALSE(zero) << u << "," << v;  // flat wall interior
      }
    }
  }
  EXPECT_GT(dropped, 100);
}

TEST(RendererOptions, InvalidOptionsGiveExactMessages) {
  std::string error;
  EXPECT_TRUE(RendererOptions{}.IsValid(&error)) << error;
  RendererOptions options;
  options.max_width = 0;
  EXPECT_EQ(Renderer::Create(options, &error), nullptr);
  EXPECT_EQ(error, "renderer maximum image size must be positive, got 0x480");
  options = {};
  options.max_width = 100000;
  options.max_height = 100000;
  EXPECT_EQ(Renderer::Create(options, &error), nullptr);
  EXPECT_EQ(error, "renderer maximum image size 100000x100000 exceeds 2^26 pixels");
  options = {};
  options.to_light_W = Vec3::Zero();
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "renderer light direction must be finite and non-zero");
  options = {};
  options.ambient = 1.5;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "renderer ambient and diffuse must be in [0, 1], got 1.5 and 0.7");
  options = {};
  options.noise.std_per_z2 = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "depth noise std_per_z2 must be non-negative and finite, got -1");
  options = {};
  options.noise.std_constant = kNan;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "depth noise std_constant must be non-negative and finite, got nan");
  options = {};
  options.noise.random_dropout = 1.1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "depth noise random_dropout must be in [0, 1], got 1.1");
  options = {};
  options.noise.edge_dropout = -0.1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "depth noise edge_dropout must be in [0, 1], got -0.1");
  options = {};
  options.noise.edge_threshold = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "depth noise edge_threshold must be positive and finite, got 0");
}

TEST_F(RendererTest, BadRenderInputsAreRejectedWithExactMessages) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Sphere(0.1), Translation(0, 0, 1), 1));
  std::string error;
  Camera camera = DefaultCamera();
  camera.X_WC.translation().x() = kNan;
  EXPECT_FALSE(renderer_->Render(scene, camera, &images_, &error));
  EXPECT_EQ(error, "camera pose X_WC: pose has a non-finite entry");
  camera = DefaultCamera();
  camera.X_WC.linear() *= 2.0;
  EXPECT_FALSE(renderer_->Render(scene, camera, &images_, &error));
  EXPECT_EQ(error, "camera pose X_WC: pose rotation is not orthonormal (|R^T R - I| = 5.19615)");
  camera = DefaultCamera();
  camera.model.height = 0;
  EXPECT_FALSE(renderer_->Render(scene, camera, &images_, &error));
  EXPECT_EQ(error, "camera image size must be positive, got 424x0");
  camera = DefaultCamera();
  camera.model.width = 1280;
  camera.model.height = 720;
  EXPECT_FALSE(renderer_->Render(scene, camera, &images_, &error));
  EXPECT_EQ(error, "camera image 1280x720 exceeds the renderer's maximum 640x480");
  Images small(100, 100);
  EXPECT_FALSE(renderer_->Render(scene, DefaultCamera(), &small, &error));
  EXPECT_EQ(error, "camera image 424x240 exceeds the images' maximum 100x100");
  EXPECT_FALSE(renderer_->Render(scene, DefaultCamera(), nullptr, &error));
  EXPECT_EQ(error, "Render: images must not be null");
  EXPECT_FALSE(renderer_->SetLight(Vec3(kNan, 0, 0), 0.2, 0.8, &error));
  EXPECT_EQ(error, "renderer light direction must be finite and non-zero");
  // Nothing above crashed, and a good call still works.
  EXPECT_TRUE(renderer_->Render(scene, DefaultCamera(), &images_, &error)) << error;
}

TEST_F(RendererTest, DepthBytesAreLittleEndianMillimetres) {
  Scene scene;
  AddOrDie(&scene, MakePrimitive(Shape::Box({5, 5, 0.01}), Translation(0, 0, 1.2345 + 0.01), 1));
  ASSERT_TRUE(RenderOk(scene, DefaultCamera()));
  std::vector<uint8_t> bytes(2 * images_.pixel_count());
  images_.CopyDepthBytesLittleEndian(bytes.data());
  EXPECT_EQ(images_.DepthMmAt(0, 0), 1235);  // 1234.5 rounds away from zero
  EXPECT_EQ(bytes[0], 1235 & 0xff);
  EXPECT_EQ(bytes[1], 1235 >> 8);
}

}  // namespace
}  // namespace quadsag::render
