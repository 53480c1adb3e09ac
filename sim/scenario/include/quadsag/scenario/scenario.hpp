#pragma once
// Simulation scenarios: where the robot starts, what the supervisor is asked to find, the objects
// and obstacles of the world, and which fields are randomised. Loaded from YAML
// (configs/scenarios/*.yaml), validated, randomised from a seed, and handed to the simulator as
// plain C++ values. SI units throughout (m, rad, kg, s).
//
// Schema (keys not listed are errors; "default" means the key may be left out):
//
//   name: bottle_left            required, non-empty
//   seed: 1                      default 0; integer >= 0, seeds the randomised fields
//   duration: 120                required, s of sim time allowed, > 0
//   robot:                       required
//     base: {xyz: [x, y, z], yaw: 0.0}   xyz required (z > 0: trunk height), yaw default 0
//     arm_q: [q1, ..., q7]       default none (the simulator's home posture), rad
//   target:                      required
//     class: bottle              required: the class the supervisor is asked to find and grasp;
//                                some dynamic object must have it ...
//     expect_absent: false       ... unless true ("search with no object"): then none may have it
//   success: {lift_height: 0.10, hold_time: 3.0}   defaults as shown; m above the start height
//                                (> 0), s held (>= 0)
//   camera: {resolution: 424x240, fps: 15}         defaults as shown; WIDTHxHEIGHT, fps in
//                                (0, 120]; the simulator checks them against the camera's modes
//   mission: {tree: configs/trees/experiments/x.xml, expect: done}   default none; evaluation
//                                only (tools/run; the simulator ignores it): the supervisor's
//                                tree (path from the repository root; default the SAG tree) and
//                                the result the scenario expects (default grasped, not_found with
//                                expect_absent): grasped | not_found | lost | approach_failed |
//                                grasp_failed | fell | timeout | done (the tree succeeded)
//   objects:                     default none
//     - name: bottle1            required, unique, no '.', not "robot" (randomize keys use both)
//       class: bottle            required for dynamic objects, default "" for static ones
//       shape: cylinder          required: cylinder | box | sphere | capsule
//       size: {...}              required, exactly the keys of the shape, each > 0:
//                                cylinder, capsule {radius, length}; box {x, y, z} (full edge
//                                lengths); sphere {radius}. Cylinders and capsules lie along the
//                                object's z axis; a capsule's length excludes its caps (as ODE).
//       mass: 0.4                required (> 0) for dynamic objects; ignored for static ones
//       friction: 0.8            default 0.8, Coulomb coefficient in [0, 10]
//       color: [200, 30, 30]     default [128, 128, 128], RGB 0-255
//       pose: {xyz: [..], rpy: [..]}   xyz required (the centre), rpy default zero;
//                                R = Rz(yaw) Ry(pitch) Rx(roll) (URDF convention)
//       static: false            default false; true: a fixed obstacle (no body, cannot move)
//       motion:                  default none; dynamic objects only. Kinematic segments in time
//         - {t: 20.0, v: [0, 0.3, 0], for: 2.0}   order: from t (>= 0) for `for` s (> 0) the
//                                object moves at constant world velocity v (m/s). Segments may
//                                not overlap and must end within `duration`.
//   randomize:                   default none. "<field>: [lo, hi]", uniform per element, drawn
//     bottle1.pose.xyz: [[1.0, -2.0, 0.11], [2.5, 2.0, 0.11]]    in file order
//                                Fields: <object>.pose.xyz, <object>.pose.rpy (3-vectors),
//                                <object>.pose.yaw, robot.base.yaw (scalars), robot.base.xyz
//                                (3-vector); lo <= hi per element; a field at most once, and
//                                not both .rpy and .yaw of one object.
//
// Geometry checks, run on the drawn values (after randomisation), with a tolerance of
// kContactTolerance so that touching is not overlapping (a bottle standing on a table is fine):
//   - no object reaches below the ground (lowest point of its world AABB below z = 0);
//   - no two objects overlap (world axis-aligned bounding boxes; spheres exactly), except two
//     static obstacles, which may be composed of overlapping parts;
//   - no object overlaps the robot footprint: a kRobotFootprintX x kRobotFootprintY box
//     rotated by the base yaw, centred on the base xy, from the ground to kRobotFootprintHeight.
//
// Errors read "<file>: <key.path>: <reason>" with " (line N)" when the line is known.
//
// Drawn scenarios: a file with a `draw:` block holds a distribution instead of the fields above
// (keys: name, seed, draw, and optional gripper, detector, stroke_margin; distribution.hpp).
// Loading it draws one concrete scenario with the seed (seed_override or the file's seed).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadsag::scenario {

inline constexpr double kContactTolerance = 1e-3;     // m
inline constexpr double kRobotFootprintX = 1.2;       // m, along the base x axis
inline constexpr double kRobotFootprintY = 0.8;       // m
inline constexpr double kRobotFootprintHeight = 1.0;  // m above the ground
inline constexpr double kDefaultFriction = 0.8;

enum class Shape { kCylinder, kBox, kSphere, kCapsule };
const char* ShapeName(Shape shape);

struct Pose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw (rad)
  Eigen::Matrix3d Rotation() const;               // R_W<object>
  Eigen::Quaterniond Quaternion() const;
};

struct Size {
  double radius = 0.0;                            // cylinder, capsule, sphere
  double length = 0.0;                            // cylinder, capsule (along z)
  Eigen::Vector3d box = Eigen::Vector3d::Zero();  // box: full edge lengths x, y, z
};

struct MotionSegment {
  double t = 0.0;                                 // s, start
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s, world frame
  double duration = 0.0;                          // s
  double end() const { return t + duration; }
};

struct Object {
  std::string name;
  std::string object_class;  // empty for unclassed obstacles
  Shape shape = Shape::kBox;
  Size size;
  double mass = 0.0;  // kg; 0 for static objects
  double friction = kDefaultFriction;
  std::array<uint8_t, 3> color{128, 128, 128};
  Pose pose;
  bool is_static = false;
  std::vector<MotionSegment> motion;
  int line = 0;  // 1-based line of the entry in its file, 0 when unknown

  // Half extents of the world axis-aligned bounding box at `pose`.
  Eigen::Vector3d AabbHalfExtents() const;
  // The commanded kinematic velocity at sim time t, or none outside every segment.
  std::optional<Eigen::Vector3d> MotionVelocityAt(double t) const;
};

struct RobotStart {
  Eigen::Vector3d base_xyz = Eigen::Vector3d::Zero();
  double base_yaw = 0.0;
  std::optional<std::array<double, 7>> arm_q;  // rad; none: the simulator's home posture
};

struct Target {
  std::string object_class;
  bool expect_absent = false;
};

struct Success {
  double lift_height = 0.10;  // m above the object's start height
  double hold_time = 3.0;     // s
};

struct Mission {
  std::string tree;    // empty: the supervisor's default tree
  std::string expect;  // a tools/run result name
};

struct Camera {
  int width = 424;
  int height = 240;
  double fps = 15.0;
};

enum class RandomField { kObjectXyz, kObjectRpy, kObjectYaw, kBaseXyz, kBaseYaw };

// One "randomize" entry. Scalar fields use element 0 of lo and hi.
struct RandomRange {
  std::string key;  // as written, e.g. "bottle1.pose.xyz"
  RandomField field = RandomField::kObjectXyz;
  int object = -1;  // index into Scenario::objects, -1 for robot fields
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  int Dimensions() const;
};

struct Scenario {
  std::string file;  // as passed to the loader; used in messages
  std::string name;
  uint64_t seed = 0;
  double duration = 0.0;
  RobotStart robot;
  Target target;
  Success success;
  Camera camera;
  Mission mission;
  std::vector<Object> objects;
  std::vector<RandomRange> randomize;
  std::optional<uint64_t> drawn_seed;  // the seed of the last ApplyRandomization

  // Index of the named object, or -1.
  int FindObject(std::string_view object_name) const;
  // The object SIM_TRUTH reports as the target: the first dynamic object of the target class,
  // or -1 (expect_absent).
  int TargetIndex() const;

  // Overwrites every randomised field with a uniform draw from std::mt19937_64(seed) (file
  // order, one draw per element, also for lo == hi so that fixing one range does not shift the
  // others), then runs CheckGeometry. Deterministic across runs, compilers and machines. On
  // failure the drawn values stay in place and *error says why (with the seed).
  bool ApplyRandomization(uint64_t draw_seed, std::string* error);
  // The geometry checks listed at the top of this file, on the current values.
  bool CheckGeometry(std::string* error) const;
};

// Loads, validates and randomises (with seed_override if given, else the file's seed) a
// scenario. On failure returns false with *error set; *out is then unspecified.
bool LoadScenario(const std::string& file, Scenario* out, std::string* error,
                  std::optional<uint64_t> seed_override = std::nullopt);
// Same from text; `name` stands for the file in messages.
bool LoadScenarioString(const std::string& text, const std::string& name, Scenario* out,
                        std::string* error, std::optional<uint64_t> seed_override = std::nullopt);

// Maps a raw 64-bit draw to [0, 1) with 53 bits (the top ones), exactly and portably.
inline double UnitFromBits(uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

}  // namespace quadsag::scenario
