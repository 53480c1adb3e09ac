// Scenario distributions and the standard benchmark (issue 15): every draw of
// configs/benchmarks/sag.yaml valid, reproducible, shares kept; each rejection with its message.
#include "quadsag/scenario/distribution.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "quadsag/perception/config.hpp"
#include "quadsag/scenario/benchmark.hpp"
#include "quadsag/scenario/scenario.hpp"

namespace quadsag::scenario {
namespace {

constexpr double kPi = 3.141592653589793;
const std::string kSource = QUADSAG_SOURCE_DIR;
const std::string kSag = kSource + "/configs/benchmarks/sag.yaml";

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// Inside [lo, hi] on the circle.
bool AngleIn(double a, const Range& r, double tol) {
  const double off = WrapPi(a - r.lo);
  const double span = r.hi - r.lo;
  const double x = off < -tol ? off + 2 * kPi : off;
  return x >= -tol && x <= span + tol;
}

// The detector's test, independently of the library: OpenCV's RGB->HSV (as ColorDetector
// converts an rgb8 image) and cv::inRange's bounds of the class profile (red wraps).
bool InDetectorProfile(const std::array<uint8_t, 3>& rgb,
                       const perception::ColorClassConfig& profile) {
  cv::Mat in(1, 1, CV_8UC3, cv::Scalar(rgb[0], rgb[1], rgb[2])), hsv;
  cv::cvtColor(in, hsv, cv::COLOR_RGB2HSV);
  const cv::Vec3b v = hsv.at<cv::Vec3b>(0, 0);
  const bool hue = profile.HueWraps() ? (v[0] >= profile.hue[0] || v[0] <= profile.hue[1])
                                      : (v[0] >= profile.hue[0] && v[0] <= profile.hue[1]);
  return hue && v[1] >= profile.saturation[0] && v[1] <= profile.saturation[1] &&
         v[2] >= profile.value[0] && v[2] <= profile.value[1];
}

double ClosingWidth(const Object& o) {
  return o.shape == Shape::kBox ? std::min(o.size.box.x(), o.size.box.y()) : 2 * o.size.radius;
}

double FootprintRadius(const Object& o) {
  return o.shape == Shape::kBox ? 0.5 * std::hypot(o.size.box.x(), o.size.box.y()) : o.size.radius;
}

// Point in a yawed rectangle (centre, yaw, half extents), shrunk by `margin`.
bool InRect(const Eigen::Vector2d& p, const Object& table, double margin) {
  const Eigen::Vector2d d = p - table.pose.xyz.head<2>();
  const double c = std::cos(table.pose.rpy.z()), s = std::sin(table.pose.rpy.z());
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return std::abs(local.x()) <= 0.5 * table.size.box.x() - margin + 1e-9 &&
         std::abs(local.y()) <= 0.5 * table.size.box.y() - margin + 1e-9;
}

void ExpectSameScenario(const Scenario& a, const Scenario& b, const std::string& what) {
  EXPECT_EQ(a.name, b.name) << what;
  EXPECT_EQ(a.seed, b.seed) << what;
  EXPECT_EQ(a.duration, b.duration) << what;
  EXPECT_EQ(a.robot.base_xyz, b.robot.base_xyz) << what;
  EXPECT_EQ(a.robot.base_yaw, b.robot.base_yaw) << what;
  EXPECT_EQ(a.target.object_class, b.target.object_class) << what;
  EXPECT_EQ(a.success.lift_height, b.success.lift_height) << what;
  EXPECT_EQ(a.camera.width, b.camera.width) << what;
  EXPECT_EQ(a.camera.height, b.camera.height) << what;
  EXPECT_EQ(a.camera.fps, b.camera.fps) << what;
  EXPECT_EQ(a.success.hold_time, b.success.hold_time) << what;
  EXPECT_EQ(a.mission.tree, b.mission.tree) << what;
  EXPECT_EQ(a.mission.expect, b.mission.expect) << what;
  ASSERT_EQ(a.objects.size(), b.objects.size()) << what;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Object &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.name, y.name) << what;
    EXPECT_EQ(x.object_class, y.object_class) << what;
    EXPECT_EQ(x.shape, y.shape) << what;
    EXPECT_EQ(x.size.radius, y.size.radius) << what;
    EXPECT_EQ(x.size.length, y.size.length) << what;
    EXPECT_EQ(x.size.box, y.size.box) << what;
    EXPECT_EQ(x.mass, y.mass) << what;
    EXPECT_EQ(x.friction, y.friction) << what;
    EXPECT_EQ(x.color, y.color) << what;
    EXPECT_EQ(x.pose.xyz, y.pose.xyz) << what;
    EXPECT_EQ(x.pose.rpy, y.pose.rpy) << what;
    EXPECT_EQ(x.is_static, y.is_static) << what;
    ASSERT_EQ(x.motion.size(), y.motion.size()) << what;
    for (std::size_t k = 0; k < x.motion.size(); ++k) {
      EXPECT_EQ(x.motion[k].t, y.motion[k].t) << what;
      EXPECT_EQ(x.motion[k].v_W, y.motion[k].v_W) << what;
      EXPECT_EQ(x.motion[k].duration, y.motion[k].duration) << what;
    }
  }
}

TEST(Benchmark, StandardBenchmarkHasTheCategories) {
  Benchmark b;
  std::string error;
  ASSERT_TRUE(LoadBenchmark(kSag, &b, &error)) << error;
  EXPECT_EQ(b.name, "sag");
  EXPECT_DOUBLE_EQ(b.limits.stroke, 0.085);  // configs/robot/gripper.yaml
  std::set<std::string> names;
  double total = 0;
  for (const auto& c : b.categories) {
    names.insert(c.name);
    total += c.share;
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  for (const char* n :
       {"front_bottle", "front_box", "front_ball", "left", "right", "behind", "near", "far",
        "table", "same_pair", "other_distractors", "moving_before", "moving_during"})
    EXPECT_TRUE(names.count(n)) << n;
}

// 1,000 draws of the standard benchmark, each checked on its own terms.
TEST(Benchmark, ThousandDrawsAreValid) {
  Benchmark b;
  std::string error;
  ASSERT_TRUE(LoadBenchmark(kSag, &b, &error)) << error;
  const double stroke =
      YAML::LoadFile(kSource + "/configs/robot/gripper.yaml")["stroke"].as<double>();
  perception::DetectorConfig detector;
  ASSERT_TRUE(perception::LoadDetectorConfig(kSource + "/configs/perception/detector.yaml",
                                             &detector, &error))
      << error;
  std::map<std::string, perception::ColorClassConfig> profiles;
  for (const auto& c : detector.color.classes) profiles[c.name] = c;

  constexpr int kCount = 1000;
  std::vector<DrawnScenario> draws;
  ASSERT_TRUE(DrawBenchmark(b, kCount, 20261217, &draws, &error)) << error;
  ASSERT_EQ(draws.size(), static_cast<std::size_t>(kCount));
  std::map<std::string, int> per_category;
  std::map<std::string, const BenchmarkCategory*> category;
  for (const auto& c : b.categories) category[c.name] = &c;
  int moving = 0, with_table = 0, with_distractors = 0;
  std::set<std::string> classes_seen;
  for (const DrawnScenario& d : draws) {
    const Scenario& s = d.scenario;
    const std::string what = s.name + " (seed " + std::to_string(d.seed) + ")";
    ++per_category[d.category];
    ASSERT_TRUE(category.count(d.category)) << what;
    const Distribution& dist = category[d.category]->distribution;
    char idx[8];
    std::snprintf(idx, sizeof(idx), "%04d", d.index);
    EXPECT_EQ(s.name, "sag_" + std::string(idx) + "_" + d.category);
    EXPECT_TRUE(s.randomize.empty()) << what;
    EXPECT_EQ(s.mission.expect, "grasped") << what;  // what tools/run judges a run by

    // Loads back from its yaml with the same values, and passes the scenario's checks.
    Scenario back;
    ASSERT_TRUE(LoadScenarioString(d.yaml, "drawn.yaml", &back, &error)) << what << ": " << error;
    ExpectSameScenario(s, back, what);
    EXPECT_TRUE(s.CheckGeometry(&error)) << what << ": " << error;

    // The target: the first dynamic object of its class, within the category's placement.
    ASSERT_EQ(s.TargetIndex(), 0) << what;
    const Object& target = s.objects[0];
    EXPECT_EQ(target.object_class, d.object_class);
    classes_seen.insert(d.object_class);
    const Eigen::Vector2d base = s.robot.base_xyz.head<2>();
    const Eigen::Vector2d rel = target.pose.xyz.head<2>() - base;
    const double target_distance = rel.norm();
    EXPECT_GE(target_distance, dist.distance.lo - 1e-3) << what;
    EXPECT_LE(target_distance, dist.distance.hi + 1e-3) << what;
    const double bearing = std::atan2(rel.y(), rel.x()) - s.robot.base_yaw;
    EXPECT_TRUE(AngleIn(bearing, dist.bearing, 1e-3)) << what << ": bearing " << bearing;
    if (d.category == "near") {
      EXPECT_LT(target_distance, 1.2 + 1e-3) << what;
    }
    if (d.category == "far") {
      EXPECT_GE(target_distance, 2.5 - 1e-3) << what;
    }

    const Object* table = nullptr;
    for (const Object& o : s.objects)
      if (o.is_static) table = &o;
    EXPECT_EQ(table != nullptr, dist.table.has_value()) << what;
    with_table += table != nullptr;
    with_distractors += s.objects.size() > (table ? 2u : 1u);

    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& o = s.objects[i];
      const std::string ow = what + " " + o.name;
      const double bottom = o.pose.xyz.z() - o.AabbHalfExtents().z();
      if (o.is_static) {
        EXPECT_NEAR(bottom, 0.0, 1e-6) << ow;  // a table stands on the ground
        continue;
      }
      // Graspable, coloured inside its class's detector profile.
      EXPECT_LE(ClosingWidth(o), stroke - b.limits.stroke_margin + 1e-12) << ow;
      ASSERT_TRUE(profiles.count(o.object_class)) << ow;
      EXPECT_TRUE(InDetectorProfile(o.color, profiles[o.object_class]))
          << ow << " colour " << int(o.color[0]) << "," << int(o.color[1]) << ","
          << int(o.color[2]);
      EXPECT_GT(o.mass, 0.0) << ow;
      // Resting on its support: the ground, or the top of the table wholly under it.
      if (i == 0 && table) {
        EXPECT_NEAR(bottom, table->size.box.z(), 2e-4) << ow;
        EXPECT_TRUE(InRect(o.pose.xyz.head<2>(), *table, FootprintRadius(o) - 1e-3)) << ow;
        // Within the edge distance range of the table's edge nearest the robot.
        const Eigen::Vector2d to_robot = (base - table->pose.xyz.head<2>());
        const double c = std::cos(table->pose.rpy.z()), sn = std::sin(table->pose.rpy.z());
        const Eigen::Vector2d axis(c, sn);
        const double sign = to_robot.dot(axis) >= 0 ? 1.0 : -1.0;
        const double edge_along =
            0.5 * table->size.box.x() -
            sign * (o.pose.xyz.head<2>() - table->pose.xyz.head<2>()).dot(axis);
        EXPECT_GE(edge_along, dist.table->edge_distance.lo - 1e-3) << ow;
        EXPECT_LE(edge_along, dist.table->edge_distance.hi + 1e-3) << ow;
      } else {
        EXPECT_NEAR(bottom, 0.0, 2e-4) << ow;
        EXPECT_GE(bottom, -1e-9) << ow;
      }
      // No overlap with the others: bounding circles apart (the target on its table aside).
      for (std::size_t j = 0; j < i; ++j) {
        const Object& p = s.objects[j];
        if (p.is_static) continue;
        EXPECT_GT((o.pose.xyz - p.pose.xyz).head<2>().norm(),
                  FootprintRadius(o) + FootprintRadius(p))
            << ow << " vs " << p.name;
      }
      // The nearer one is the target: same-class distractors are farther from the base.
      if (i > 0 && o.object_class == target.object_class) {
        const double dd = (o.pose.xyz.head<2>() - base).norm();
        EXPECT_GE(dd, target_distance + dist.distractors->farther_by - 1e-3) << ow;
      }
      // Moving: on the ground, at most 0.2 m/s, within the duration.
      for (const MotionSegment& m : o.motion) {
        EXPECT_LE(m.v_W.norm(), kMaxMovingSpeed + 1e-12) << ow;
        EXPECT_EQ(m.v_W.z(), 0.0) << ow;
        EXPECT_LE(m.end(), s.duration + 1e-9) << ow;
        EXPECT_EQ(table, nullptr) << ow;
      }
      moving += !o.motion.empty();
    }
  }
  // Shares: each category gets round(share * count) +- 1.
  for (const auto& c : b.categories)
    EXPECT_NEAR(per_category[c.name], c.share * kCount, 1.0) << c.name;
  EXPECT_EQ(classes_seen.size(), 3u);
  EXPECT_NEAR(moving, 100, 1);  // moving_before + moving_during, share 1.0 each
  EXPECT_NEAR(with_table, 100, 1);
  EXPECT_GE(with_distractors, 150);
}

TEST(Benchmark, SameSeedSameYamlOtherSeedOtherDraws) {
  Benchmark b;
  std::string error;
  ASSERT_TRUE(LoadBenchmark(kSag, &b, &error)) << error;
  std::vector<DrawnScenario> a1, a2, c;
  ASSERT_TRUE(DrawBenchmark(b, 60, 7, &a1, &error)) << error;
  ASSERT_TRUE(DrawBenchmark(b, 60, 7, &a2, &error)) << error;
  ASSERT_TRUE(DrawBenchmark(b, 60, 8, &c, &error)) << error;
  int differ = 0;
  for (int i = 0; i < 60; ++i) {
    EXPECT_EQ(a1[i].yaml, a2[i].yaml) << i;
    EXPECT_EQ(a1[i].seed, a2[i].seed);
    EXPECT_EQ(a1[i].category, c[i].category);  // the allocation depends on the count only
    differ += a1[i].scenario.objects[0].pose.xyz != c[i].scenario.objects[0].pose.xyz;
  }
  EXPECT_EQ(differ, 60);
  // Draw i depends on (benchmark, seed, i): the first 60 of a batch of 60 equal a lone draw.
  EXPECT_NE(DrawSeed(7, 0), DrawSeed(7, 1));
  EXPECT_NE(DrawSeed(7, 0), DrawSeed(8, 0));
  EXPECT_LT(DrawSeed(7, 3), uint64_t{1} << 53);
}

TEST(Benchmark, AllocationFollowsSharesAndInterleaves) {
  Benchmark b;
  std::string error;
  ASSERT_TRUE(LoadBenchmark(kSag, &b, &error)) << error;
  for (int count : {1, 7, 13, 200, 1000}) {
    const std::vector<int> order = AllocateCategories(b, count);
    ASSERT_EQ(order.size(), static_cast<std::size_t>(count));
    std::vector<int> seen(b.categories.size(), 0);
    for (int i = 0; i < count; ++i) {
      ++seen[order[i]];
      // At every prefix each category is within 1 of its pace (plus its rounding).
      for (std::size_t c = 0; c < seen.size(); ++c)
        EXPECT_LE(seen[c], b.categories[c].share * (i + 1) + 2.0) << count << " " << i;
    }
    for (std::size_t c = 0; c < seen.size(); ++c)
      EXPECT_NEAR(seen[c], b.categories[c].share * count, 1.0) << count << " " << c;
  }
  // 200 runs: the front categories (0.08) get 16 each, the table (0.10) 20.
  const std::vector<int> order = AllocateCategories(b, 200);
  EXPECT_EQ(std::count(order.begin(), order.end(), 0), 16);
}

// A scenario file with a draw: block draws from it (tools/sag run file.yaml --seed N).
TEST(Distribution, ScenarioFileWithDrawBlock) {
  const std::string file = kSource + "/configs/benchmarks/draw_table_example.yaml";
  Scenario s1, s2, s3;
  std::string error;
  ASSERT_TRUE(LoadScenario(file, &s1, &error, 5)) << error;
  ASSERT_TRUE(LoadScenario(file, &s2, &error, 5)) << error;
  ASSERT_TRUE(LoadScenario(file, &s3, &error, 6)) << error;
  EXPECT_EQ(ScenarioToYaml(s1), ScenarioToYaml(s2));
  EXPECT_NE(ScenarioToYaml(s1), ScenarioToYaml(s3));
  EXPECT_EQ(s1.name, "draw_table_example");
  EXPECT_EQ(s1.seed, 5u);
  ASSERT_EQ(s1.objects.size(), 2u);
  EXPECT_TRUE(s1.objects[1].is_static);
  EXPECT_EQ(s1.TargetIndex(), 0);
  // Without --seed, the file's seed.
  Scenario s4;
  ASSERT_TRUE(LoadScenario(file, &s4, &error)) << error;
  EXPECT_EQ(s4.seed, 3u);
  // The drawn scenario as a file loads back the same.
  Scenario back;
  ASSERT_TRUE(LoadScenarioString(ScenarioToYaml(s1), "back.yaml", &back, &error)) << error;
  back.name = s1.name;
  ExpectSameScenario(s1, back, "round trip");
}

// A concrete suite scenario round-trips through ScenarioToYaml too.
TEST(Distribution, SuiteScenarioRoundTrips) {
  Scenario s, back;
  std::string error;
  const std::string file = kSource + "/configs/scenarios/suite/bottle_table_front.yaml";
  ASSERT_TRUE(LoadScenario(file, &s, &error)) << error;
  s.randomize.clear();
  ASSERT_TRUE(LoadScenarioString(ScenarioToYaml(s), "suite.yaml", &back, &error)) << error;
  ExpectSameScenario(s, back, file);
}

// --- Rejections, each with its message. ---------------------------------------------------------

// A benchmark with one category made of `body` (lines indented by 4), named so that the
// gripper and detector configs are found above it.
std::string Name() {
  return kSource + "/configs/benchmarks/inline.yaml";
}

const char* kObjects = R"(objects:
  bottle:
    shape: cylinder
    size: {radius: [0.03, 0.035], length: [0.2, 0.22]}
    mass: [0.3, 0.4]
    color: [[190, 25, 25], [210, 35, 35]]
  ball:
    shape: sphere
    size: {radius: [0.03, 0.04]}
    mass: [0.1, 0.1]
    color: [[35, 170, 50], [45, 190, 70]]
)";

std::string Bench(const std::string& body, const std::string& objects = kObjects,
                  double share = 1.0) {
  char s[32];
  std::snprintf(s, sizeof(s), "%g", share);
  return "name: t\n" + objects + "categories:\n  - name: c\n    share: " + s + "\n" + body;
}

const char* kPlain =
    "    duration: 60\n"
    "    target: {classes: {bottle: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.0]}\n";

std::string LoadError(const std::string& text) {
  Benchmark b;
  std::string error;
  if (LoadBenchmarkString(text, Name(), &b, &error)) return "(loaded)";
  return error;
}

TEST(DistributionRejects, NothingWhenValid) {
  EXPECT_EQ(LoadError(Bench(kPlain)), "(loaded)");
}

TEST(DistributionRejects, RangeLoAboveHi) {
  EXPECT_EQ(LoadError(Bench("    duration: 60\n"
                            "    target: {classes: {bottle: 1}, bearing: [-0.5, 0.5], "
                            "distance: [2.0, 1.4]}\n")),
            Name() + ": categories[0].target.distance: lo > hi (2 > 1.4) (line 17)");
}

TEST(DistributionRejects, TooWideForTheStroke) {
  std::string objects = kObjects;
  objects.replace(objects.find("[0.03, 0.035]"), 13, "[0.03, 0.042]");
  EXPECT_EQ(LoadError(Bench(kPlain, objects)),
            Name() +
                ": objects.bottle.size: too wide for the gripper: the closing width (2 x "
                "size.radius up to 0.084 m) exceeds the stroke 0.085 m minus the margin 0.005 m "
                "(0.08 m) (line 5)");
}

TEST(DistributionRejects, BoxTooWideForTheStroke) {
  const std::string objects =
      "objects:\n  box:\n    shape: box\n    size: {x: [0.05, 0.09], y: [0.08, 0.1], z: [0.1, "
      "0.12]}\n    mass: [0.2, 0.3]\n    color: [[30, 60, 200], [30, 60, 200]]\n";
  EXPECT_EQ(LoadError(Bench("    duration: 60\n    target: {classes: {box: 1}, bearing: [0, 0], "
                            "distance: [1.5, 1.5]}\n",
                            objects)),
            Name() +
                ": objects.box.size: too wide for the gripper: the closing width (the smaller of "
                "size.x and size.y up to 0.09 m) exceeds the stroke 0.085 m minus the margin "
                "0.005 m (0.08 m) (line 5)");
}

TEST(DistributionRejects, ColourOutsideTheProfile) {
  std::string objects = kObjects;
  // Up to G = 120 the red turns orange: hue leaves the bottle profile [170, 10].
  objects.replace(objects.find("[[190, 25, 25], [210, 35, 35]]"), 30,
                  "[[190, 25, 25], [210, 120, 35]]");
  EXPECT_EQ(LoadError(Bench(kPlain, objects)),
            Name() +
                ": objects.bottle.color: colour [190, 83, 25] of the range is HSV [11, 221, 190] "
                "(OpenCV units), outside the detector profile of 'bottle' (hue [170, 10], "
                "saturation [110, 255], value [35, 255]) (line 7)");
}

TEST(DistributionRejects, ClassWithoutProfile) {
  std::string objects = kObjects;
  objects.replace(objects.find("  ball:"), 7, "  cube:");
  EXPECT_EQ(LoadError(Bench(kPlain, objects)),
            Name() +
                ": objects.cube: the detector config has no colour profile for class 'cube' "
                "(profiles: bottle, box, ball, yellow_ball) (line 9)");
}

TEST(DistributionRejects, SharesNotSummingToOne) {
  EXPECT_EQ(LoadError(Bench(kPlain, kObjects, 0.9)),
            Name() + ": categories: the shares sum to 0.9, not 1 (within 1e-6) (line 14)");
}

TEST(DistributionRejects, UnknownKey) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) + "    wind: 3\n")),
            Name() +
                ": categories[0].wind: unknown key (known keys: distractors, duration, moving, "
                "name, objects, robot, share, table, target) (line 18)");
}

TEST(DistributionRejects, TableTooSmall) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    table: {height: [0.4, 0.45], depth: [0.2, 0.5], width: [0.5, "
                            "0.6], edge_distance: [0.1, 0.2]}\n")),
            Name() +
                ": categories[0].table.depth: table too small: depth lo 0.2 m is less than "
                "edge_distance hi 0.2 m plus the footprint radius 0.035 m of class 'bottle' "
                "(line 18)");
}

TEST(DistributionRejects, TableEdgeTooClose) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    table: {height: [0.4, 0.45], depth: [0.5, 0.6], width: [0.5, "
                            "0.6], edge_distance: [0.02, 0.2]}\n")),
            Name() +
                ": categories[0].table.edge_distance: lo 0.02 m is less than the footprint "
                "radius 0.035 m of class 'bottle': the object would overhang the table's edge "
                "(line 18)");
}

TEST(DistributionRejects, ImpossibleSpacing) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    distractors: {other_class: [5, 8], bearing: [0, 0.2], distance: "
                            "[2, 2.5], min_spacing: 0.5}\n")),
            Name() +
                ": categories[0].distractors.min_spacing: impossible spacing: 9 objects 0.5 m "
                "apart need at least 2.378 m^2, the distractors' region (bearing [0, 0.2], "
                "distance [2, 2.5]) has 0.225 m^2 (line 18)");
}

TEST(DistributionRejects, SameClassNeverFarther) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    distractors: {same_class: [1, 1], distance: [1.0, 1.8]}\n")),
            Name() +
                ": categories[0].distractors.distance: a same-class distractor can never be "
                "farther than the target by farther_by 0.5 m: distance hi 1.8 m < target "
                "distance lo 1.4 m + 0.5 m (line 18)");
}

TEST(DistributionRejects, MovingTooFast) {
  EXPECT_EQ(
      LoadError(Bench(std::string(kPlain) +
                      "    moving: {share: 0.5, start: [5, 10], speed: [0.1, 0.3], for: "
                      "[1, 2]}\n")),
      Name() + ": categories[0].moving.speed: hi 0.3 m/s exceeds the limit of 0.2 m/s (line 18)");
}

TEST(DistributionRejects, MovingPastTheDuration) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    moving: {share: 0.5, start: [5, 58], speed: [0.1, 0.2], for: "
                            "[1, 3]}\n")),
            Name() +
                ": categories[0].moving.for: a motion may end at 61 s (start hi + for hi), after "
                "the duration of 60 s (line 18)");
}

TEST(DistributionRejects, MovingBall) {
  EXPECT_EQ(LoadError(Bench("    duration: 60\n"
                            "    target: {classes: {bottle: 1, ball: 2}, bearing: [-0.5, 0.5], "
                            "distance: [1.4, 2.0]}\n"
                            "    moving: {share: 0.5, start: [5, 10], speed: [0.1, 0.2], for: "
                            "[1, 3]}\n")),
            Name() +
                ": categories[0].moving: class 'ball' is a sphere: it would roll on after its "
                "motion (the simulator sets an object's velocity only during a segment); give it "
                "weight 0 or drop moving (line 18)");
}

TEST(DistributionRejects, MovingOnATable) {
  EXPECT_EQ(LoadError(Bench(std::string(kPlain) +
                            "    table: {height: [0.4, 0.45], depth: [0.5, 0.6], width: [0.5, "
                            "0.6], edge_distance: [0.1, 0.2]}\n"
                            "    moving: {share: 0.5, start: [5, 10], speed: [0.1, 0.2], for: "
                            "[1, 3]}\n")),
            Name() +
                ": categories[0].moving: a target on a table cannot move (it would leave the "
                "table); drop table or moving (line 19)");
}

TEST(DistributionRejects, TargetClassWithoutRanges) {
  EXPECT_EQ(LoadError(Bench("    duration: 60\n"
                            "    target: {classes: {box: 1}, bearing: [-0.5, 0.5], "
                            "distance: [1.4, 2.0]}\n")),
            Name() +
                ": categories[0].target.classes.box: no ranges for class 'box' in "
                "categories[0].objects (classes: ball, bottle) (line 17)");
}

// A draw that can never pass the geometric checks is rejected after the bounded redraws, with
// the category, index and seed.
TEST(DistributionRejects, DrawThatNeverFits) {
  Benchmark b;
  std::string error;
  ASSERT_TRUE(LoadBenchmarkString(Bench("    duration: 60\n"
                                        "    target: {classes: {bottle: 1}, bearing: [-0.2, 0.2], "
                                        "distance: [0.3, 0.4]}\n"),
                                  Name(), &b, &error))
      << error;
  std::vector<DrawnScenario> out;
  ASSERT_FALSE(DrawBenchmark(b, 3, 11, &out, &error));
  const std::string prefix = Name() + ": categories[0] 'c' draw 0 (batch seed 11, draw seed " +
                             std::to_string(DrawSeed(11, 0)) +
                             "): no valid draw in 200 attempts (last: " + Name() +
                             ": objects[0].pose: 'bottle1' overlaps the robot footprint";
  EXPECT_EQ(error.substr(0, prefix.size()), prefix) << error;
}

// The draw: block of a scenario file is checked like a category: its bad files
// (configs/scenarios/bad/draw_*.yaml) are in scenario_test's table of every bad file.

}  // namespace
}  // namespace quadsag::scenario
