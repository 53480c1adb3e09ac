#include "quadsag/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace quadsag::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(QUADSAG_SOURCE_DIR) + "/configs/scenarios";

Scenario Load(const std::string& file, std::optional<uint64_t> seed = std::nullopt) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(file, &s, &error, seed)) << error;
  return s;
}

// A scenario around the given object entries; `extra` is appended at the top level.
std::string Text(const std::string& objects, const std::string& extra = "",
                 const std::string& target = "{class: bottle}") {
  return "name: t\nduration: 60\nrobot: {base: {xyz: [0, 0, 0.6]}}\ntarget: " + target +
         "\nobjects:\n" + objects + extra;
}

std::string Bottle(const std::string& xyz, const std::string& more = "") {
  return "  - {name: bottle1, class: bottle, shape: cylinder, size: {radius: 0.035, length: 0.22},"
         " mass: 0.4, pose: {xyz: " +
         xyz + more + "}}\n";
}

const char* kTable =
    "  - {name: table, shape: box, size: {x: 0.8, y: 0.6, z: 0.45}, static: true,"
    " pose: {xyz: [2.0, -1.0, 0.225]}}\n";

std::string ErrorOf(const std::string& text) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(LoadScenarioString(text, "t.yaml", &s, &error));
  return error;
}

bool Loads(const std::string& text, Scenario* s = nullptr) {
  Scenario local;
  std::string error;
  const bool ok = LoadScenarioString(text, "t.yaml", s ? s : &local, &error);
  if (!ok) ADD_FAILURE() << error;
  return ok;
}

// --- The shipped scenarios. -------------------------------------------------------------------

TEST(Scenarios, EveryShippedScenarioLoads) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Scenario s = Load(e.path().string());
    EXPECT_EQ(s.name, e.path().stem().string()) << "name should match the file name";
    names.insert(s.name);
  }
  for (const char* n : {"bottle_ground", "bottle_table", "box_ground", "ball_ground", "empty",
                        "bottle_moving", "bottle_random"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(Scenarios, BottleGroundHasTheRequestedValues) {
  const Scenario s = Load(kDir + "/bottle_ground.yaml");
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& b = s.objects[0];
  EXPECT_EQ(s.TargetIndex(), 0);
  EXPECT_EQ(b.shape, Shape::kCylinder);
  EXPECT_DOUBLE_EQ(b.size.radius, 0.035);
  EXPECT_DOUBLE_EQ(b.size.length, 0.22);
  EXPECT_DOUBLE_EQ(b.mass, 0.4);
  EXPECT_DOUBLE_EQ(b.friction, 0.9);
  EXPECT_EQ(b.color, (std::array<uint8_t, 3>{200, 30, 30}));
  EXPECT_EQ(b.pose.xyz, Eigen::Vector3d(1.6, 0.8, 0.11));
  EXPECT_EQ(b.pose.rpy, Eigen::Vector3d::Zero());
  EXPECT_FALSE(b.is_static);
  EXPECT_TRUE(b.motion.empty());
  EXPECT_EQ(s.robot.base_xyz, Eigen::Vector3d(0, 0, 0.6));
  EXPECT_DOUBLE_EQ(s.duration, 120.0);
  // The bottle stands on the ground: bottom at z = 0.
  EXPECT_NEAR(b.pose.xyz.z() - b.AabbHalfExtents().z(), 0.0, 1e-12);
}

TEST(Scenarios, TheOthersHaveTheirObjects) {
  const Scenario table = Load(kDir + "/bottle_table.yaml");
  const Object& bottle = table.objects[table.TargetIndex()];
  const Object& top = table.objects[table.FindObject("table")];
  EXPECT_TRUE(top.is_static);
  EXPECT_NEAR(bottle.pose.xyz.z() - bottle.AabbHalfExtents().z(),
              top.pose.xyz.z() + top.AabbHalfExtents().z(), 1e-12);

  const Scenario box = Load(kDir + "/box_ground.yaml");
  EXPECT_EQ(box.objects[0].shape, Shape::kBox);
  EXPECT_EQ(box.objects[0].size.box, Eigen::Vector3d(0.06, 0.06, 0.12));
  EXPECT_EQ(box.objects[0].color[2], 200);

  const Scenario ball = Load(kDir + "/ball_ground.yaml");
  EXPECT_EQ(ball.objects[0].shape, Shape::kSphere);
  EXPECT_DOUBLE_EQ(ball.objects[0].size.radius, 0.04);
  EXPECT_GT(ball.objects[0].color[1], ball.objects[0].color[0]);  // green

  const Scenario empty = Load(kDir + "/empty.yaml");
  EXPECT_TRUE(empty.target.expect_absent);
  EXPECT_EQ(empty.TargetIndex(), -1);

  const Scenario moving = Load(kDir + "/bottle_moving.yaml");
  const Object& m = moving.objects[0];
  ASSERT_EQ(m.motion.size(), 2u);
  EXPECT_FALSE(m.MotionVelocityAt(19.9));
  EXPECT_EQ(*m.MotionVelocityAt(21.0), Eigen::Vector3d(0, 0.3, 0));   // left
  EXPECT_FALSE(m.MotionVelocityAt(22.0));                             // end is exclusive
  EXPECT_EQ(*m.MotionVelocityAt(31.0), Eigen::Vector3d(0, -0.3, 0));  // right
  EXPECT_FALSE(m.MotionVelocityAt(34.0));
}

// --- One bad file per error, each with its exact message. --------------------------------------

TEST(Scenarios, EveryBadFileGivesItsExactMessage) {
  const std::map<std::string, std::string> expected = {
      {"below_ground",
       "objects[0].pose.xyz: 'bottle1' reaches z = -0.060 m, below the ground "
       "(line 8)"},
      {"camera_resolution",
       "camera.resolution: expected WIDTHxHEIGHT such as 424x240, got '424*240' (line 15)"},
      {"class_missing",
       "objects[0].class: missing required key: a dynamic object needs a class (only static "
       "obstacles may go without) (line 8)"},
      {"color_range", "objects[0].color[0]: 300 is out of range [0, 255] (line 13)"},
      {"draw_too_wide",
       "draw.objects.ball.size: too wide for the gripper: the closing width (2 x size.radius up "
       "to 0.09 m) exceeds the stroke 0.085 m minus the margin 0.005 m (0.08 m) (line 11)"},
      {"draw_unknown_key",
       "draw.objects.bottle.colour: unknown key (known keys: color, friction, mass, shape, size) "
       "(line 14)"},
      {"draw_with_objects",
       "duration: unknown key (known keys: detector, draw, gripper, name, seed, stroke_margin) "
       "(line 9)"},
      {"duplicate_name",
       "objects[1].name: duplicate object name 'bottle1' (also objects[0]) (line 15)"},
      {"expect_absent_present",
       "target.expect_absent: objects[0] 'bottle1' has class 'bottle': remove it or drop "
       "expect_absent (line 6)"},
      {"inf", "objects[0].size.length: expected a finite number, got 'inf' (line 11)"},
      {"mass_missing",
       "objects[0].mass: missing required key: a dynamic object needs a mass (or static: true) "
       "(line 8)"},
      {"mass_nonpositive", "objects[0].mass: must be positive, got -0.4 kg (line 12)"},
      {"missing_size", "objects[0].size: missing required key (line 8)"},
      {"motion_negative_duration",
       "objects[0].motion[0].for: must be positive, got -2 s (line 16)"},
      {"motion_overlap",
       "objects[0].motion[1].t: starts at 21 s, before motion[0] ends at 22 s (segments must not "
       "overlap, in time order) (line 17)"},
      {"motion_past_duration",
       "objects[0].motion[0].for: ends at 121 s, after the scenario's duration of 120 s (line "
       "16)"},
      {"motion_static",
       "objects[1].motion: a static object cannot move (set static: false) (line 21)"},
      {"nan", "objects[0].pose.xyz[1]: expected a number, got '.nan' (line 14)"},
      {"overlap", "objects[1].pose: 'table' overlaps 'bottle1' (objects[0]) by 0.260 m (line 15)"},
      {"randomize_lo_gt_hi", "randomize.bottle1.pose.xyz: lo > hi for y (2 > -2) (line 16)"},
      {"randomize_overlap",
       "objects[1].pose: 'table' overlaps 'bottle1' (objects[0]) by 0.118 m with randomize seed 3 "
       "(line 20)"},
      {"randomize_shape_mismatch",
       "randomize.robot.base.yaw[0]: expected a number, got a sequence (line 16)"},
      {"randomize_unknown_field",
       "randomize.bottle1.pose.xy: unknown field 'pose.xy' of object 'bottle1' (randomisable: "
       "pose.xyz, pose.rpy, pose.yaw) (line 16)"},
      {"randomize_unknown_object",
       "randomize.bottle2.pose.xyz: no object named 'bottle2' (objects: bottle1) (line 16)"},
      {"randomize_yaw_and_rpy",
       "randomize.bottle1.pose.yaw: conflicts with randomize.bottle1.pose.rpy (yaw is part of "
       "rpy) (line 17)"},
      {"robot_overlap",
       "objects[0].pose: 'bottle1' overlaps the robot footprint (1.2 x 0.8 x 1 m box at "
       "robot.base) by 0.220 m (line 8)"},
      {"size_missing_key",
       "objects[0].size: a cylinder needs radius, length (missing length) (line 11)"},
      {"size_nonpositive", "objects[0].size.radius: must be positive, got 0 m (line 11)"},
      {"size_wrong_key",
       "objects[0].size.radius: does not apply to a box (it takes x, y, z) (line 11)"},
      {"target_missing",
       "target.class: no object has class 'mug' (classes: bottle); set expect_absent: true for a "
       "search with no object (line 6)"},
      {"target_static",
       "target.class: only static objects have class 'table' (objects[1] 'table'); the target "
       "must be a dynamic object (line 6)"},
      {"unknown_key",
       "objects[0].colour: unknown key (known keys: class, color, friction, mass, motion, name, "
       "pose, shape, size, static) (line 13)"},
      {"unknown_shape",
       "objects[0].shape: 'cone' is not one of: cylinder, box, sphere, capsule (line 10)"},
  };
  std::set<std::string> seen;
  for (const auto& e : fs::directory_iterator(kDir + "/bad")) {
    const std::string stem = e.path().stem().string();
    seen.insert(stem);
    const auto it = expected.find(stem);
    ASSERT_NE(it, expected.end()) << "no expected message for bad/" << stem << ".yaml";
    Scenario s;
    std::string error;
    EXPECT_FALSE(LoadScenario(e.path().string(), &s, &error)) << stem;
    EXPECT_EQ(error, e.path().string() + ": " + it->second);
  }
  for (const auto& [stem, msg] : expected) EXPECT_TRUE(seen.count(stem)) << "missing bad/" << stem;
}

TEST(Scenarios, ASeedOverrideCanRescueARandomizedLayout) {
  // bad/randomize_overlap.yaml fails with its own seed 3 only; seed 1 from the command line works.
  const Scenario s = Load(kDir + "/bad/randomize_overlap.yaml", 1);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.drawn_seed, std::optional<uint64_t>(1));
}

TEST(Scenarios, MissingFileAndSyntaxErrorsAreReported) {
  Scenario s;
  std::string error;
  EXPECT_FALSE(LoadScenario(kDir + "/no_such.yaml", &s, &error));
  EXPECT_EQ(error, kDir + "/no_such.yaml: cannot open file");
  EXPECT_FALSE(LoadScenarioString("name: [", "t.yaml", &s, &error));
  EXPECT_EQ(error.rfind("t.yaml:1:", 0), 0u) << error;
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "randomize: [1, 2]\n")),
            "t.yaml: randomize: expected a mapping of <field>: [lo, hi] (line 7)");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "randomize: {robot.arm: [0, 1]}\n")),
            "t.yaml: randomize.robot.arm: unknown robot field 'arm' (randomisable: base.xyz, "
            "base.yaw) (line 7)");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "robot_: 1\n")).substr(0, 24),
            "t.yaml: robot_: unknown ");
}

// --- Defaults and extensions. -------------------------------------------------------------------

TEST(Scenarios, ARandomizedFieldAppearsOnce) {
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"),
                         "randomize:\n  robot.base.yaw: [0, 1]\n  robot.base.yaw: [0, 2]\n")),
            // The YAML parser refuses a duplicate key of any mapping (libs/config) before the
            // randomize reader sees it.
            "t.yaml:9:3: duplicate key 'robot.base.yaw' (first at line 8)");
}

TEST(Scenarios, DefaultsAreDocumentedValues) {
  Scenario s;
  ASSERT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.11]")), &s));
  const Object& b = s.objects[0];
  EXPECT_EQ(s.seed, 0u);
  EXPECT_DOUBLE_EQ(b.friction, kDefaultFriction);
  EXPECT_EQ(b.color, (std::array<uint8_t, 3>{128, 128, 128}));
  EXPECT_FALSE(b.is_static);
  EXPECT_EQ(b.pose.rpy, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(s.robot.base_yaw, 0.0);
  EXPECT_FALSE(s.robot.arm_q);
  EXPECT_DOUBLE_EQ(s.success.lift_height, 0.10);
  EXPECT_DOUBLE_EQ(s.success.hold_time, 3.0);
  EXPECT_EQ(s.camera.width, 424);
  EXPECT_EQ(s.camera.height, 240);
  EXPECT_DOUBLE_EQ(s.camera.fps, 15.0);
  EXPECT_FALSE(s.target.expect_absent);
}

TEST(Scenarios, ExtensionsAreRead) {
  Scenario s;
  ASSERT_TRUE(Loads(
      "name: t\nduration: 60\ntarget: {class: bottle}\n"
      "robot: {base: {xyz: [0, 0, 0.6], yaw: 0.5}, arm_q: [0, 0.26, 3.14, -2.27, 0, 0.96, 1.57]}\n"
      "success: {lift_height: 0.2, hold_time: 5}\ncamera: {resolution: 640x480, fps: 30}\n"
      "objects:\n" +
          Bottle("[1.6, 0.8, 0.11]"),
      &s));
  ASSERT_TRUE(s.robot.arm_q);
  EXPECT_DOUBLE_EQ((*s.robot.arm_q)[3], -2.27);
  EXPECT_DOUBLE_EQ(s.robot.base_yaw, 0.5);
  EXPECT_DOUBLE_EQ(s.success.lift_height, 0.2);
  EXPECT_DOUBLE_EQ(s.success.hold_time, 5.0);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_DOUBLE_EQ(s.camera.fps, 30.0);

  EXPECT_EQ(ErrorOf("name: t\nduration: 60\ntarget: {class: bottle}\n"
                    "robot: {base: {xyz: [0, 0, 0.6]}, arm_q: [0, 0, 0]}\nobjects:\n" +
                    Bottle("[1.6, 0.8, 0.11]")),
            "t.yaml: robot.arm_q: expected 7 elements, got 3 (line 4)");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "success: {lift_height: 0}\n")),
            "t.yaml: success.lift_height: must be positive, got 0 m (line 7)");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "camera: {fps: 0}\n")),
            "t.yaml: camera.fps: 0 is out of range (0, 120] (line 7)");
}

TEST(Scenarios, MissionDefaultsAndErrors) {
  Scenario s;
  ASSERT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.11]")), &s));
  EXPECT_EQ(s.mission.tree, "");
  EXPECT_EQ(s.mission.expect, "grasped");
  ASSERT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.11]"),
                         "mission: {tree: configs/trees/experiments/align.xml, expect: done}\n"),
                    &s));
  EXPECT_EQ(s.mission.tree, "configs/trees/experiments/align.xml");
  EXPECT_EQ(s.mission.expect, "done");
  ASSERT_TRUE(Loads(Text("", "", "{class: bottle, expect_absent: true}"), &s));
  EXPECT_EQ(s.mission.expect, "not_found");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "mission: {expect: won}\n")),
            "t.yaml: mission.expect: unknown result 'won' (known: grasped, not_found, lost, "
            "approach_failed, grasp_failed, fell, timeout, done) (line 7)");
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"), "mission: {tree: ''}\n")),
            "t.yaml: mission.tree: must not be empty (line 7)");
}

TEST(Scenarios, ReservedAndMalformedNamesAreRejected) {
  EXPECT_EQ(ErrorOf(Text("  - {name: robot, shape: sphere, size: {radius: 0.1}, static: true, "
                         "pose: {xyz: [3, 0, 0.1]}}\n" +
                         Bottle("[1.6, 0.8, 0.11]"))),
            "t.yaml: objects[0].name: 'robot' is reserved for the robot in randomize keys "
            "(line 6)");
  EXPECT_EQ(ErrorOf(Text("  - {name: a.b, shape: sphere, size: {radius: 0.1}, static: true, "
                         "pose: {xyz: [3, 0, 0.1]}}\n" +
                         Bottle("[1.6, 0.8, 0.11]"))),
            "t.yaml: objects[0].name: 'a.b' must not contain '.' (randomize keys use it) (line 6)");
}

// --- Randomisation. ------------------------------------------------------------------------------

TEST(Randomize, UnitFromBitsCoversZeroToOneExclusive) {
  EXPECT_EQ(UnitFromBits(0), 0.0);
  EXPECT_EQ(UnitFromBits(~uint64_t{0}), 1.0 - 0x1.0p-53);
  EXPECT_EQ(UnitFromBits(uint64_t{1} << 63), 0.5);
}

TEST(Randomize, SameSeedSameValuesOtherSeedsDiffer) {
  const std::string file = kDir + "/bottle_random.yaml";
  const Scenario a = Load(file), b = Load(file);
  EXPECT_EQ(a.objects[0].pose.xyz, b.objects[0].pose.xyz);
  EXPECT_EQ(a.objects[0].pose.rpy, b.objects[0].pose.rpy);
  EXPECT_EQ(a.robot.base_yaw, b.robot.base_yaw);
  EXPECT_EQ(a.drawn_seed, std::optional<uint64_t>(1));

  const Scenario c = Load(file, 2);
  EXPECT_EQ(c.drawn_seed, std::optional<uint64_t>(2));
  EXPECT_NE(a.objects[0].pose.xyz.x(), c.objects[0].pose.xyz.x());
  EXPECT_NE(a.objects[0].pose.xyz.y(), c.objects[0].pose.xyz.y());
  EXPECT_NE(a.objects[0].pose.rpy.z(), c.objects[0].pose.rpy.z());
  EXPECT_NE(a.robot.base_yaw, c.robot.base_yaw);

  // Redrawing in place equals loading with that seed (every randomised field is overwritten).
  Scenario d = a;
  std::string error;
  ASSERT_TRUE(d.ApplyRandomization(2, &error)) << error;
  EXPECT_EQ(d.objects[0].pose.xyz, c.objects[0].pose.xyz);
  EXPECT_EQ(d.robot.base_yaw, c.robot.base_yaw);
  ASSERT_TRUE(d.ApplyRandomization(1, &error)) << error;
  EXPECT_EQ(d.objects[0].pose.xyz, a.objects[0].pose.xyz);
}

TEST(Randomize, ValuesStayInTheirRanges) {
  const std::string file = kDir + "/bottle_random.yaml";
  std::set<double> xs;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const Scenario s = Load(file, seed);
    const Object& b = s.objects[0];
    EXPECT_GE(b.pose.xyz.x(), 1.0);
    EXPECT_LT(b.pose.xyz.x(), 2.5);
    EXPECT_GE(b.pose.xyz.y(), 0.0);
    EXPECT_LT(b.pose.xyz.y(), 2.0);
    EXPECT_EQ(b.pose.xyz.z(), 0.11);  // lo == hi gives exactly lo
    EXPECT_GE(b.pose.rpy.z(), -3.14159);
    EXPECT_LT(b.pose.rpy.z(), 3.14159);
    EXPECT_EQ(b.pose.rpy.x(), 0.0);  // yaw only
    EXPECT_GE(s.robot.base_yaw, -0.3);
    EXPECT_LT(s.robot.base_yaw, 0.3);
    EXPECT_EQ(s.objects[1].pose.xyz, Eigen::Vector3d(2.0, -1.0, 0.225));  // not randomised
    xs.insert(b.pose.xyz.x());
  }
  EXPECT_EQ(xs.size(), 300u);
}

// Catches any change of generator, draw order or mapping: these are the values of seed 1.
TEST(Randomize, GoldenValuesForSeedOne) {
  const Scenario s = Load(kDir + "/bottle_random.yaml");
  const Object& b = s.objects[0];
  EXPECT_DOUBLE_EQ(b.pose.xyz.x(), 1.200814966018799);
  EXPECT_DOUBLE_EQ(b.pose.xyz.y(), 0.27281407273239444);
  EXPECT_DOUBLE_EQ(b.pose.rpy.z(), -3.009490988496589);
  EXPECT_DOUBLE_EQ(s.robot.base_yaw, -0.089461131730248306);
}

TEST(Randomize, OverlapsAreCheckedOnTheDrawnValues) {
  // The bottle may land on the table's footprint (table x [1.6, 2.4], y [-1.3, -0.7]).
  const std::string text =
      Text(Bottle("[1.6, 0.8, 0.11]") + kTable,
           "randomize:\n  bottle1.pose.xyz: [[1.0, -2.0, 0.11], [2.5, 2.0, 0.11]]\n");
  Scenario s;
  std::string error;
  ASSERT_TRUE(LoadScenarioString(text, "t.yaml", &s, &error)) << error;  // seed 0 is clear
  int failed = 0, passed = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const bool ok = s.ApplyRandomization(seed, &error);
    const Eigen::Vector3d p = s.objects[0].pose.xyz;
    const bool on_table =
        p.x() > 1.6 - 0.035 && p.x() < 2.4 + 0.035 && p.y() > -1.3 - 0.035 && p.y() < -0.7 + 0.035;
    EXPECT_EQ(ok, !on_table) << "seed " << seed << " at " << p.transpose();
    if (ok) {
      ++passed;
    } else {
      ++failed;
      EXPECT_EQ(
          error.rfind("t.yaml: objects[1].pose: 'table' overlaps 'bottle1' (objects[0]) by ", 0),
          0u)
          << error;
      EXPECT_NE(error.find(" m with randomize seed " + std::to_string(seed) + " (line 7)"),
                std::string::npos)
          << error;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(passed, 0);
}

// --- Geometry checks. ---------------------------------------------------------------------------

TEST(Geometry, AabbOfRotatedShapes) {
  Object c;
  c.shape = Shape::kCylinder;
  c.size.radius = 0.05;
  c.size.length = 0.4;
  EXPECT_TRUE(c.AabbHalfExtents().isApprox(Eigen::Vector3d(0.05, 0.05, 0.2)));
  c.pose.rpy = {0, M_PI / 2, 0};  // lying along x
  EXPECT_TRUE(c.AabbHalfExtents().isApprox(Eigen::Vector3d(0.2, 0.05, 0.05)));
  c.shape = Shape::kCapsule;
  EXPECT_TRUE(c.AabbHalfExtents().isApprox(Eigen::Vector3d(0.25, 0.05, 0.05)));
  Object b;
  b.shape = Shape::kBox;
  b.size.box = {0.4, 0.2, 0.1};
  b.pose.rpy = {0, 0, M_PI / 2};
  EXPECT_TRUE(b.AabbHalfExtents().isApprox(Eigen::Vector3d(0.1, 0.2, 0.05)));
  // rpy convention: yaw pi/2 turns x into y.
  EXPECT_TRUE((b.pose.Rotation() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(Geometry, RestingAndTouchingAreNotOverlapping) {
  // On the table top, exactly and within the tolerance.
  EXPECT_TRUE(Loads(Text(Bottle("[2.0, -1.0, 0.56]") + kTable)));
  EXPECT_TRUE(Loads(Text(Bottle("[2.0, -1.0, 0.5595]") + kTable)));
  // Against the table's side.
  EXPECT_TRUE(Loads(Text(Bottle("[1.565, -1.0, 0.11]") + kTable)));
  // A cylinder lying on the ground.
  EXPECT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.035]", ", rpy: [1.5707963267948966, 0, 0]"))));
  // Two spheres whose boxes overlap diagonally but which do not touch.
  EXPECT_TRUE(
      Loads(Text("  - {name: a, class: ball, shape: sphere, size: {radius: 0.1}, mass: 1, pose: "
                 "{xyz: [2, 0, 0.1]}}\n"
                 "  - {name: b, class: bottle, shape: sphere, size: {radius: 0.1}, mass: 1, pose: "
                 "{xyz: [2.15, 0.15, 0.1]}}\n")));
  // Static obstacles may be built from overlapping parts.
  EXPECT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.11]") + kTable +
                         "  - {name: leg, shape: box, size: {x: 0.1, y: 0.1, z: 0.45}, static: "
                         "true, pose: {xyz: [1.7, -1.0, 0.225]}}\n")));
  // A shelf above the robot's height does not collide with its footprint.
  EXPECT_TRUE(Loads(Text(Bottle("[1.6, 0.8, 0.11]") +
                         "  - {name: shelf, shape: box, size: {x: 0.4, y: 0.4, z: 0.1}, static: "
                         "true, pose: {xyz: [0, 0, 1.05]}}\n")));
}

TEST(Geometry, PenetrationBeyondTheToleranceIsCaught) {
  EXPECT_EQ(ErrorOf(Text(Bottle("[2.0, -1.0, 0.558]") + kTable)),
            "t.yaml: objects[1].pose: 'table' overlaps 'bottle1' (objects[0]) by 0.002 m (line 7)");
  EXPECT_EQ(
      ErrorOf(Text(Bottle("[1.6, 0.8, 0.033]", ", rpy: [1.5707963267948966, 0, 0]"))),
      "t.yaml: objects[0].pose.xyz: 'bottle1' reaches z = -0.002 m, below the ground (line 6)");
  EXPECT_EQ(ErrorOf(Text("  - {name: a, class: ball, shape: sphere, size: {radius: 0.1}, mass: 1, "
                         "pose: {xyz: [2, 0, 0.1]}}\n"
                         "  - {name: b, class: bottle, shape: sphere, size: {radius: 0.1}, mass: "
                         "1, pose: {xyz: [2.1, 0.1, 0.1]}}\n")),
            "t.yaml: objects[1].pose: 'b' overlaps 'a' (objects[0]) by 0.059 m (line 7)");
  // A box fully inside another (both dynamic).
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]") +
                         "  - {name: crate, class: crate, shape: box, size: {x: 1, y: 1, z: 1}, "
                         "mass: 5, pose: {xyz: [1.6, 0.8, 0.5]}}\n")),
            "t.yaml: objects[1].pose: 'crate' overlaps 'bottle1' (objects[0]) by 0.220 m (line 7)");
}

TEST(Geometry, RobotFootprintTurnsWithTheBaseYaw) {
  // 0.5 m ahead: inside the 1.2 m long footprint, outside it once the robot faces +y.
  const std::string ball =
      "  - {name: bottle1, class: bottle, shape: sphere, size: {radius: 0.04}, mass: 0.1, "
      "pose: {xyz: [0.5, 0, 0.04]}}\n";
  EXPECT_EQ(ErrorOf(Text(ball)),
            "t.yaml: objects[0].pose: 'bottle1' overlaps the robot footprint (1.2 x 0.8 x 1 m box "
            "at robot.base) by 0.080 m (line 6)");
  EXPECT_TRUE(
      Loads("name: t\nduration: 60\nrobot: {base: {xyz: [0, 0, 0.6], yaw: 1.5707963}}\n"
            "target: {class: bottle}\nobjects:\n" +
            ball));
  // Diagonal: outside the rectangle's corner though inside its bounding box at 45 degrees.
  EXPECT_TRUE(
      Loads("name: t\nduration: 60\nrobot: {base: {xyz: [0, 0, 0.6], yaw: 0.7853982}}\n"
            "target: {class: bottle}\nobjects:\n"
            "  - {name: bottle1, class: bottle, shape: sphere, size: {radius: 0.04}, mass: "
            "0.1, pose: {xyz: [0.6, -0.6, 0.04]}}\n"));
  // Randomising the robot's position is checked too.
  EXPECT_EQ(ErrorOf(Text(Bottle("[1.6, 0.8, 0.11]"),
                         "randomize: {robot.base.xyz: [[1.6, 0.8, 0.6], [1.6, 0.8, 0.6]]}\n")),
            "t.yaml: objects[0].pose: 'bottle1' overlaps the robot footprint (1.2 x 0.8 x 1 m box "
            "at robot.base) by 0.220 m with randomize seed 0 (line 6)");
}

}  // namespace
}  // namespace quadsag::scenario
