// Model-based grasps (shape_fit, shape_grasps): the class's shape fitted to one synthetic view,
// grasps placed on the whole shape and checked along their path from the pre-grasp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grasp_test_util.hpp"
#include "quadsag/grasping/grasp_generator.hpp"
#include "synthetic_scene.hpp"

namespace quadsag::grasping {
namespace {

using testing::Shape;

// Signed distance to a test shape (the truth the fit is compared with).
double TrueDistance(const Shape& s, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = s.X_WS.inverse() * p_W;
  if (s.kind == Shape::Kind::kSphere) return p.norm() - s.radius;
  if (s.kind == Shape::Kind::kCylinder) {
    const double radial = std::hypot(p.x(), p.y()) - s.radius;
    const double axial = std::abs(p.z()) - 0.5 * s.length;
    return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) +
           std::min(std::max(radial, axial), 0.0);
  }
  const Eigen::Vector3d d = p.cwiseAbs() - s.half_extents;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

class ShapeGraspsTest : public testing::GeneratorTest {
 protected:
  void SetUp() override {
    testing::GeneratorTest::SetUp();
    if (HasFatalFailure()) return;
    params_.shapes.class_shapes = {{"ball", "sphere"}, {"bottle", "cylinder"}, {"box", "box"}};
    params_.output.max_grasps = 8;
    // The wrist camera above and in front of an object at (0.75, 0, ~0.05): the close view the
    // supervisor requests from once the base is placed.
    camera_.LookAt({0.45, 0.04, 0.55}, {0.75, 0, 0.05});
  }

  GraspResult Run(const std::string& cls, const std::vector<Shape>& shapes) {
    params_.target_class = cls;
    const auto scene = testing::Render(camera_, shapes);
    EXPECT_GT(scene.target_pixels, 50);
    return generator_->Generate(scene.frame, scene.box, params_);
  }

  // Every model-based grasp: no part of the open hand within 2 mm of the true object along
  // the whole path from the pre-grasp (except for the tightest fits, 1 mm), nothing below the
  // floor.
  void ExpectClearPaths(const GraspResult& r, const Shape& truth, double floor_z = 0.0) {
    int shape_grasps = 0;
    for (const Grasp& g : r.grasps) {
      if (!g.from_shape) continue;
      ++shape_grasps;
      const double margin = 0.5 * (hand_.stroke - g.width);
      const double required = std::min(0.002, 0.5 * margin);
      for (int k = 0; k <= 10; ++k) {
        Grasp at = g;
        at.p_W_tcp = g.p_W_pregrasp + (g.p_W_tcp - g.p_W_pregrasp) * (k / 10.0);
        for (const Eigen::Vector3d& c : testing::HandCorners(hand_, at)) {
          EXPECT_GT(TrueDistance(truth, c), required - 1e-3)
              << "hand corner " << c.transpose() << " touches the object at step " << k;
          EXPECT_GT(c.z(), floor_z) << "below the support";
        }
      }
      EXPECT_LE(g.approach_W().z(), params_.checks.max_approach_up + 1e-9);
    }
    EXPECT_GT(shape_grasps, 0);
  }

  testing::SyntheticCamera camera_;
};

std::string Describe(const GraspResult& r) {
  char line[300];
  std::snprintf(line, sizeof(line),
                "%s fitted %d rms %.4f centre %.3f %.3f %.3f half %.3f %.3f %.3f poses %d "
                "valid %d\n",
                r.failure_reason.c_str(), r.stats.shape_fitted, r.stats.shape_rms,
                r.stats.shape_centre.x(), r.stats.shape_centre.y(), r.stats.shape_centre.z(),
                r.stats.shape_half_extents.x(), r.stats.shape_half_extents.y(),
                r.stats.shape_half_extents.z(), r.stats.shape_poses, r.stats.shape_valid);
  std::string text = line;
  for (const Grasp& g : r.grasps) {
    std::snprintf(line, sizeof(line),
                  "  %s tcp %.3f %.3f %.3f approach %.2f %.2f %.2f closing %.2f %.2f %.2f "
                  "width %.3f score %.2f\n",
                  g.from_shape ? "shape" : "view ", g.p_W_tcp.x(), g.p_W_tcp.y(), g.p_W_tcp.z(),
                  g.approach_W().x(), g.approach_W().y(), g.approach_W().z(), g.closing_W().x(),
                  g.closing_W().y(), g.closing_W().z(), g.width, g.score);
    text += line;
  }
  return text;
}

TEST_F(ShapeGraspsTest, BallIsClosedThroughItsCentreAtTheEquator) {
  // The view sees the upper front of the ball; the far contact is hidden. The view-only
  // candidates can only close above the equator (both contacts visible), where a squeeze
  // pushes the ball out; the fitted sphere puts the pads on the equator.
  for (double radius : {0.03, 0.035, 0.04}) {
    const Eigen::Vector3d centre(0.75, 0.0, radius);
    const Shape ball = Shape::Sphere(centre, radius);
    const GraspResult r = Run("ball", {ball, Shape::Ground()});
    SCOPED_TRACE(Describe(r));
    ASSERT_TRUE(r.success) << r.failure_reason;
    EXPECT_TRUE(r.stats.shape_fitted);
    EXPECT_NEAR(r.stats.shape_half_extents.x(), radius, 0.004);
    EXPECT_LT((r.stats.shape_centre - centre).norm(), 0.006);
    const Grasp& best = r.grasps.front();
    ASSERT_TRUE(best.from_shape);
    // On the equator, or for the largest ball on the chord that fits the stroke (1.4 cm above
    // it): contacts at most 21 degrees off the closing line.
    const double off = (best.p_W_tcp - centre).norm();
    EXPECT_LT(off, radius < 0.039 ? 0.006 : 0.016) << "radius " << radius;
    EXPECT_LT(std::abs(best.closing_W().z()), 0.05) << "closing axis not horizontal";
    EXPECT_NEAR(best.width, 2 * std::sqrt(radius * radius - off * off), 0.008);
    ExpectClearPaths(r, ball);
  }
}

TEST_F(ShapeGraspsTest, BoxIsClosedAlongItsFaceNormals) {
  for (double yaw : {0.0, 0.4, 1.1}) {
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d size(0.05, 0.07, 0.12);
    X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.5 * size.z());
    const Shape box = Shape::Box(X_WS, size);
    const GraspResult r = Run("box", {box, Shape::Ground()});
    SCOPED_TRACE(Describe(r));
    ASSERT_TRUE(r.success) << r.failure_reason;
    ASSERT_TRUE(r.grasps.front().from_shape);
    for (const Grasp& g : r.grasps) {
      if (!g.from_shape) continue;
      int face = -1;
      for (int i = 0; i < 2; ++i)
        if (std::abs(g.closing_W().dot(X_WS.linear().col(i))) > std::cos(4 * M_PI / 180)) face = i;
      ASSERT_GE(face, 0) << "yaw " << yaw << ": closing " << g.closing_W().transpose()
                         << " is off the face normals";
      EXPECT_NEAR(g.width, size(face), 0.008);
      // The tool centre on the box's vertical centre line (or backed off along a tilted
      // approach by at most 16 mm).
      EXPECT_LT((g.p_W_tcp - X_WS.translation()).head<2>().norm(), 0.013);
    }
    // The narrower pair of faces first.
    EXPECT_NEAR(r.grasps.front().width, 0.05, 0.008);
    ExpectClearPaths(r, box);
  }
}

TEST_F(ShapeGraspsTest, StandingAndLyingCylindersAreTold) {
  Eigen::Isometry3d standing = Eigen::Isometry3d::Identity();
  standing.translation() = Eigen::Vector3d(0.75, 0, 0.11);
  const Shape upright = Shape::Cylinder(standing, 0.035, 0.22);
  GraspResult r = Run("bottle", {upright, Shape::Ground()});
  {
    SCOPED_TRACE(Describe(r));
    ASSERT_TRUE(r.success) << r.failure_reason;
    ASSERT_TRUE(r.grasps.front().from_shape);
    EXPECT_NEAR(r.stats.shape_half_extents.x(), 0.035, 0.004);
    EXPECT_NEAR(r.stats.shape_half_extents.z(), 0.11, 0.015);
    const Grasp& best = r.grasps.front();
    EXPECT_LT((best.p_W_tcp - standing.translation()).head<2>().norm(), 0.007);
    EXPECT_LT(std::abs(best.closing_W().z()), 0.05);
    ExpectClearPaths(r, upright);
  }
  Eigen::Isometry3d lying = Eigen::Isometry3d::Identity();
  lying.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  lying.translation() = Eigen::Vector3d(0.75, 0, 0.032);
  const Shape tipped = Shape::Cylinder(lying, 0.032, 0.20);
  r = Run("bottle", {tipped, Shape::Ground()});
  SCOPED_TRACE(Describe(r));
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_TRUE(r.grasps.front().from_shape);
  EXPECT_NEAR(r.stats.shape_half_extents.x(), 0.032, 0.005);
  const Grasp& best = r.grasps.front();
  // Closed across the lying axis (world y here), from above.
  EXPECT_LT(std::abs(best.closing_W().y()), 0.1) << best.closing_W().transpose();
  EXPECT_LT(best.approach_W().z(), -0.6);
  ExpectClearPaths(r, tipped);
}

TEST_F(ShapeGraspsTest, ATableTopInTheBoxIsTheSupportNotPartOfTheObject) {
  // A box on a table: the table's top face fills the lower part of the detection box.
  Eigen::Isometry3d X_table = Eigen::Isometry3d::Identity();
  X_table.translation() = Eigen::Vector3d(0.85, 0, 0.20);
  const Shape table = Shape::Box(X_table, {0.6, 0.8, 0.40}, 50);
  Eigen::Isometry3d X_box = Eigen::Isometry3d::Identity();
  X_box.translation() = Eigen::Vector3d(0.75, 0, 0.40 + 0.05);
  const Shape box = Shape::Box(X_box, {0.05, 0.06, 0.10});
  camera_.LookAt({0.45, 0.04, 0.95}, {0.75, 0, 0.45});
  const GraspResult r = Run("box", {box, table, Shape::Ground()});
  SCOPED_TRACE(Describe(r));
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_TRUE(r.grasps.front().from_shape);
  EXPECT_NEAR(r.stats.shape_centre.z(), 0.45, 0.012);
  EXPECT_NEAR(r.stats.shape_half_extents.z(), 0.05, 0.012);
  ExpectClearPaths(r, box, 0.40);
}

TEST_F(ShapeGraspsTest, AClassWithoutAShapeGetsTheViewOnlyGraspsAlone) {
  const Shape ball = Shape::Sphere({0.75, 0, 0.03}, 0.03);
  const GraspResult r = Run("cup", {ball, Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  EXPECT_FALSE(r.stats.shape_fitted);
  for (const Grasp& g : r.grasps) EXPECT_FALSE(g.from_shape);
}

TEST_F(ShapeGraspsTest, AShapeThatDoesNotFitFallsBackToTheViewAndSaysSoWhenNothingIsLeft) {
  // A box declared a sphere: the sphere fit's residual refuses it; the view-only grasps stay.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.06);
  params_.shapes.class_shapes["box"] = "sphere";
  const GraspResult r = Run("box", {Shape::Box(X_WS, {0.05, 0.07, 0.12}), Shape::Ground()});
  SCOPED_TRACE(Describe(r));
  EXPECT_FALSE(r.stats.shape_fitted);
  ASSERT_TRUE(r.success) << r.failure_reason;
  for (const Grasp& g : r.grasps) EXPECT_FALSE(g.from_shape);
}

TEST(ShapeParamsTest, AnUnknownShapeNameIsAConfigError) {
  GraspParams p;
  p.shapes.class_shapes = {{"ball", "sphere"}, {"mug", "torus"}};
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("shapes.class_shapes.mug: 'torus' is not one of sphere, cylinder, box"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace quadsag::grasping
