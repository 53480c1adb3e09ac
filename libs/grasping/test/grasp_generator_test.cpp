// The generator on synthetic single views: a camera 0.6 m from the object, 424x240, depth noise
// of 1.5 mm, the robot base behind the camera.
#include "quadsag/grasping/grasp_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grasp_test_util.hpp"
#include "synthetic_scene.hpp"

namespace quadsag::grasping {
namespace {

using testing::Shape;
using testing::SyntheticCamera;

std::string Describe(const GraspResult& r) {
  std::string text = r.failure_reason + "\n";
  char line[400];
  const GraspStats& s = r.stats;
  std::snprintf(line, sizeof(line),
                "points %d filtered %d obstacles %d hands %d valid %d (collision %d wide %d few %d "
                "antipodal %d reach %d) silhouette %.3f\n",
                s.object_points, s.filtered_points, s.obstacle_points, s.hands_evaluated,
                s.valid_hands, s.rejected_collision, s.rejected_too_wide, s.rejected_few_points,
                s.rejected_antipodal, s.rejected_reach, s.min_object_width);
  text += line;
  for (const Grasp& g : r.grasps) {
    std::snprintf(line, sizeof(line),
                  "  tcp %.3f %.3f %.3f approach %.2f %.2f %.2f closing %.2f %.2f %.2f width "
                  "%.3f score %.3f antipodal %.2f between %d%s\n",
                  g.p_W_tcp.x(), g.p_W_tcp.y(), g.p_W_tcp.z(), g.approach_W().x(),
                  g.approach_W().y(), g.approach_W().z(), g.closing_W().x(), g.closing_W().y(),
                  g.closing_W().z(), g.width, g.score, g.antipodal_quality, g.points_between,
                  g.refined ? " refined" : "");
    text += line;
  }
  return text;
}

class GraspGeneratorTest : public testing::GeneratorTest {
 protected:
  void SetUp() override {
    testing::GeneratorTest::SetUp();
    if (HasFatalFailure()) return;
    // The wrist camera 0.6 m from an object at (0.75, 0, ~0.1), looking forward and down.
    camera_.LookAt({0.22, 0.05, 0.38}, {0.75, 0, 0.08});
  }

  GraspResult Run(const std::vector<Shape>& shapes) {
    const auto scene = testing::Render(camera_, shapes);
    EXPECT_GT(scene.target_pixels, 50);
    return generator_->Generate(scene.frame, scene.box, params_);
  }

  // Every returned grasp: no hand corner below the ground, no approach from below or towards
  // the robot, width within the stroke, unit quaternion, pre-grasp behind along the approach.
  void ExpectPhysicallySensible(const GraspResult& r) {
    for (const Grasp& g : r.grasps) {
      for (const Eigen::Vector3d& c : testing::HandCorners(hand_, g))
        EXPECT_GE(c.z(), params_.ground.hand_margin - 1e-9) << "corner below the ground";
      EXPECT_LE(g.approach_W().z(), params_.checks.max_approach_up + 1e-9);
      Eigen::Vector3d away = g.p_W_tcp - camera_.p_WB;
      away.z() = 0;
      EXPECT_GE(g.approach_W().dot(away.normalized()), params_.checks.min_approach_away - 1e-9);
      EXPECT_GT(g.width, 0.0);
      EXPECT_LE(g.width, hand_.stroke);
      EXPECT_NEAR(g.quat_WG.norm(), 1.0, 1e-9);
      const Eigen::Vector3d back = g.p_W_tcp - g.p_W_pregrasp;
      EXPECT_NEAR(back.norm(), params_.output.pregrasp_distance, 1e-9);
      EXPECT_GT(back.normalized().dot(g.approach_W()), 0.999);
    }
    for (std::size_t i = 1; i < r.grasps.size(); ++i)
      EXPECT_GE(r.grasps[i - 1].score, r.grasps[i].score);
  }

  SyntheticCamera camera_;
};

TEST_F(GraspGeneratorTest, CylinderIsClosedAcrossItsAxisNearItsDiameter) {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.10);  // standing on the ground, 0.2 m tall
  const GraspResult r = Run({Shape::Cylinder(X_WS, 0.035, 0.20), Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_FALSE(r.grasps.empty());
  SCOPED_TRACE(Describe(r));
  EXPECT_LE(static_cast<int>(r.grasps.size()), params_.output.max_grasps);
  const Grasp& best = r.grasps.front();
  EXPECT_LT(std::abs(best.closing_W().z()), 0.2) << "closing axis along the cylinder's axis";
  EXPECT_NEAR(best.width, 0.07, 0.012);
  Eigen::Vector2d off = best.p_W_tcp.head<2>() - Eigen::Vector2d(0.75, 0);
  EXPECT_LT(off.norm(), 0.015) << "tool centre off the axis: " << best.p_W_tcp.transpose();
  EXPECT_GT(best.p_W_tcp.z(), 0.0);
  EXPECT_LT(best.p_W_tcp.z(), 0.2);
  ExpectPhysicallySensible(r);
  EXPECT_GT(r.timings.total_ms, 0.0);
  EXPECT_GT(r.stats.valid_hands, 0);
}

TEST_F(GraspGeneratorTest, BoxIsClosedAcrossParallelFaces) {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.06);
  const Eigen::Vector3d size(0.05, 0.07, 0.12);
  const GraspResult r = Run({Shape::Box(X_WS, size), Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_FALSE(r.grasps.empty());
  SCOPED_TRACE(Describe(r));
  for (std::size_t k = 0; k < std::min<std::size_t>(3, r.grasps.size()); ++k) {
    const Grasp& g = r.grasps[k];
    // The closing axis is along one face normal (within 12 degrees) and the width is the box's
    // extent along it.
    int face = -1;
    for (int i = 0; i < 3; ++i)
      if (std::abs(g.closing_W().dot(X_WS.linear().col(i))) > std::cos(12 * M_PI / 180)) face = i;
    ASSERT_GE(face, 0) << "grasp " << k << " closing " << g.closing_W().transpose();
    EXPECT_NE(face, 2) << "closing vertically on a box standing on the ground";
    if (face >= 0) {
      EXPECT_NEAR(g.width, size(face), 0.012) << "grasp " << k;
    }
  }
  ExpectPhysicallySensible(r);
}

TEST_F(GraspGeneratorTest, SphereIsGraspedThroughItsCentre) {
  const Eigen::Vector3d centre(0.75, 0, 0.03);
  const GraspResult r = Run({Shape::Sphere(centre, 0.03), Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_FALSE(r.grasps.empty());
  SCOPED_TRACE(Describe(r));
  const Grasp& best = r.grasps.front();
  EXPECT_LT((best.p_W_tcp - centre).norm(), 0.015) << best.p_W_tcp.transpose();
  EXPECT_NEAR(best.width, 0.06, 0.012);
  EXPECT_GT(best.antipodal_quality, 0.25);
  ExpectPhysicallySensible(r);
}

TEST_F(GraspGeneratorTest, ObjectWiderThanTheStrokeIsRefusedWithThatReason) {
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.075);
  const GraspResult r = Run({Shape::Cylinder(X_WS, 0.06, 0.15), Shape::Ground()});
  SCOPED_TRACE(Describe(r));
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_NE(r.failure_reason.find("object wider than the stroke"), std::string::npos)
      << r.failure_reason;
  EXPECT_NE(r.failure_reason.find("> 0.085 m"), std::string::npos) << r.failure_reason;
  EXPECT_NEAR(r.stats.min_object_width, 0.12, 0.015);
}

TEST_F(GraspGeneratorTest, NoCandidatePenetratesTheGroundUnderALyingBottle) {
  // A bottle lying on the ground across the view: only grasps from above fit.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.03);
  params_.output.max_grasps = 20;
  const GraspResult r = Run({Shape::Cylinder(X_WS, 0.03, 0.18), Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  ASSERT_GE(r.grasps.size(), 3u);
  ExpectPhysicallySensible(r);  // includes every hand corner above the ground
  // The ground is why: without the ground check some candidates reach below z = 0.
  params_.ground.hand_margin = -1.0;
  const GraspResult unchecked = Run({Shape::Cylinder(X_WS, 0.03, 0.18), Shape::Ground()});
  ASSERT_TRUE(unchecked.success) << unchecked.failure_reason;
  EXPECT_GT(unchecked.stats.valid_hands, r.stats.valid_hands);
}

TEST_F(GraspGeneratorTest, CloudWithNansDropsThemAndStillGrasps) {
  // The sphere's visible cap as a world cloud with every tenth point NaN.
  const Eigen::Vector3d centre(0.75, 0, 0.2);
  const auto scene = testing::Render(camera_, {Shape::Sphere(centre, 0.03)});
  std::vector<Eigen::Vector3f> cloud;
  const auto& k = scene.frame.depth_intrinsics;
  const Eigen::Quaterniond q(scene.frame.quat_WC[0], scene.frame.quat_WC[1], scene.frame.quat_WC[2],
                             scene.frame.quat_WC[3]);
  const Eigen::Vector3d p_WC(scene.frame.p_WC[0], scene.frame.p_WC[1], scene.frame.p_WC[2]);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = 2 * (static_cast<std::size_t>(v) * k.width + u);
      const int mm = scene.frame.depth[i] | (scene.frame.depth[i + 1] << 8);
      if (mm == 0) continue;
      const double z = mm * 1e-3;
      const Eigen::Vector3d p_C((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
      cloud.push_back((q * p_C + p_WC).cast<float>());
      if (cloud.size() % 10 == 0) cloud.back().x() = std::numeric_limits<float>::quiet_NaN();
    }
  ASSERT_GT(cloud.size(), 200u);
  params_.has_robot_position = true;
  params_.p_W_robot = camera_.p_WB;
  GraspResult r;
  generator_->GenerateFromCloud(cloud, p_WC, params_, &r);
  ASSERT_TRUE(r.success) << r.failure_reason;
  EXPECT_EQ(r.stats.dropped_non_finite, static_cast<int>(cloud.size() / 10));
  EXPECT_LT((r.grasps.front().p_W_tcp - centre).norm(), 0.015);
  for (const Grasp& g : r.grasps) {
    EXPECT_TRUE(g.p_W_tcp.allFinite());
    EXPECT_TRUE(g.quat_WG.coeffs().allFinite());
  }

  for (auto& p : cloud) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  generator_->GenerateFromCloud(cloud, p_WC, params_, &r);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure_reason.find("no finite point"), std::string::npos) << r.failure_reason;
}

TEST_F(GraspGeneratorTest, EmptyAndBrokenInputFailsClearly) {
  GraspResult r;
  generator_->GenerateFromCloud({}, Eigen::Vector3d::Zero(), params_, &r);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "empty cloud");

  const auto scene = testing::Render(camera_, {Shape::Sphere({0.75, 0, 0.2}, 0.03)});
  camera_frame_t no_depth = scene.frame;
  std::fill(no_depth.depth.begin(), no_depth.depth.end(), 0);
  r = generator_->Generate(no_depth, scene.box, params_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "no valid depth in the box");

  camera_frame_t nan_pose = scene.frame;
  nan_pose.quat_WC[1] = std::numeric_limits<double>::quiet_NaN();
  r = generator_->Generate(nan_pose, scene.box, params_);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure_reason.find("quat_WC"), std::string::npos) << r.failure_reason;

  camera_frame_t empty_frame{};
  r = generator_->Generate(empty_frame, scene.box, params_);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.failure_reason.empty());

  r = generator_->Generate(scene.frame, Box{10, 10, 5, 5}, params_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "box is empty");

  r = generator_->Generate(scene.frame, Box{0, 0, std::nan(""), 20}, params_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "box is not finite");

  // A box on empty sky: the background has no depth.
  r = generator_->Generate(scene.frame, Box{0, 0, 20, 20}, params_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "no valid depth in the box");

  GraspParams bad = params_;
  bad.candidates.slide_min = 1;
  bad.candidates.slide_max = -1;
  r = generator_->Generate(scene.frame, scene.box, bad);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure_reason.find("invalid parameters"), std::string::npos);
}

TEST_F(GraspGeneratorTest, SameInputSameGrasps) {
  const auto scene =
      testing::Render(camera_, {Shape::Sphere({0.75, 0, 0.03}, 0.03), Shape::Ground()});
  const GraspResult a = generator_->Generate(scene.frame, scene.box, params_);
  const GraspResult b = generator_->Generate(scene.frame, scene.box, params_);
  ASSERT_TRUE(a.success) << a.failure_reason;
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_TRUE(a.grasps[i].p_W_tcp.isApprox(b.grasps[i].p_W_tcp));
    EXPECT_DOUBLE_EQ(a.grasps[i].score, b.grasps[i].score);
  }
}

TEST_F(GraspGeneratorTest, AnObstacleNextToTheTargetBlocksTheHandsThatWouldHitIt) {
  // A tall box right behind-left of the bottle: no grasp may put a finger or the palm into it.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.10);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.75, 0.085, 0.10);
  const Eigen::Vector3d obstacle_size(0.06, 0.06, 0.20);
  params_.output.max_grasps = 20;
  const GraspResult r = Run(
      {Shape::Cylinder(X_WS, 0.035, 0.20), Shape::Box(X_WO, obstacle_size, 2), Shape::Ground()});
  ASSERT_TRUE(r.success) << r.failure_reason;
  EXPECT_GT(r.stats.obstacle_points, 100);
  for (const Grasp& g : r.grasps) {
    // The hand's parts as boxes against the obstacle's box: sample the finger boxes densely.
    const Eigen::Matrix3d R = g.quat_WG.toRotationMatrix();
    int inside = 0;
    for (double side : {-1.0, 1.0})
      for (double x = hand_.finger_x_min; x <= hand_.finger_x_max; x += 0.005)
        for (double y = 0.5 * hand_.stroke; y <= 0.5 * hand_.stroke + hand_.finger_thickness;
             y += 0.004)
          for (double z = -hand_.finger_half_width; z <= hand_.finger_half_width; z += 0.005) {
            const Eigen::Vector3d p_O =
                X_WO.inverse() * (g.p_W_tcp + R * Eigen::Vector3d(x, side * y, z));
            // Shrunk by 1 cm: the obstacle is seen from one side only, through noise.
            if ((p_O.cwiseAbs() - (0.5 * obstacle_size - Eigen::Vector3d::Constant(0.01)))
                    .maxCoeff() < 0)
              ++inside;
          }
    EXPECT_EQ(inside, 0) << "finger inside the obstacle at " << g.p_W_tcp.transpose();
  }
}

}  // namespace
}  // namespace quadsag::grasping
