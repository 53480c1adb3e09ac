#pragma once
// Scenario distributions: ranges from which concrete scenarios are drawn (issue 15). One
// distribution is a benchmark category (configs/benchmarks/*.yaml, benchmark.hpp) or the
// `draw:` block of a scenario file. Every draw is physically valid by construction (graspable
// within the gripper's stroke, resting on the ground or a table top, not inside anything,
// colours inside the detector's profile of their class) or rejected with the reason.
// SI units (m, rad, kg, s); angles in rad; a range is [lo, hi] with lo <= hi.
//
// Schema of one distribution (keys not listed are errors):
//
//   duration: 75                 required, s of sim time (> 0)
//   robot:                       default: at the origin, yaw 0, trunk 0.60 m
//     xy: [[x_lo, y_lo], [x_hi, y_hi]]   default [[0, 0], [0, 0]], world m
//     yaw: [lo, hi]              default [0, 0], within [-2 pi, 2 pi]
//     z: 0.60                    default 0.60, trunk height (> 0)
//   target:                      required
//     classes: {bottle: 1, box: 1}   required: weights (>= 0, at least one > 0) of the target
//                                class; each class needs an entry in `objects`
//     bearing: [lo, hi]          required: direction of the object from the base in the ROBOT's
//                                frame (0 front, +pi/2 left, -pi/2 right, pi behind); hi - lo
//                                <= 2 pi; e.g. behind: [2.6, 3.68]
//     distance: [lo, hi]         required: horizontal distance of the object's centre from the
//                                base centre (m, lo > 0)
//     yaw: [lo, hi]              default [-pi, pi], world yaw of the object
//   objects:                     required in a `draw:` block; in a benchmark category it
//                                defaults to the benchmark's top-level `objects`. The ranges of
//                                each class (targets and distractors alike):
//     bottle:
//       shape: cylinder          cylinder | box | sphere (upright; capsules are not drawn)
//       size: {radius: [lo, hi], length: [lo, hi]}    cylinder; box {x, y, z}; sphere {radius}
//       mass: [lo, hi]           kg, lo > 0
//       friction: [lo, hi]       default [0.8, 0.8], in [0, 10]
//       color: [[r, g, b], [r, g, b]]   RGB box (0-255 integers); every colour in it must map
//                                inside the class's profile of the detector config (checked at
//                                load by OpenCV's RGB->HSV, as the detector converts)
//     The closing width (cylinder 2 radius, box min(x, y), sphere 2 radius) must be at most
//     stroke - stroke_margin for every draw, i.e. for the upper ends of the ranges.
//   table:                       default none: the target rests on the ground. With it the
//                                target stands on a static box table drawn per scenario:
//     height: [lo, hi]           m, top surface height
//     depth: [lo, hi]            m, table edge along the line robot -> object (its x axis)
//     width: [lo, hi]            m, table edge across that line
//     edge_distance: [lo, hi]    m from the table's edge nearest the robot to the object's
//                                centre (lo at least the object's largest horizontal half
//                                extent, so it rests wholly on the table)
//     color: [r, g, b]           default [120, 90, 60]
//   distractors:                 default none
//     same_class: [lo, hi]       integer count of more objects of the target's class, each
//                                farther from the base than the target by `farther_by`
//     other_class: [lo, hi]      integer count of objects of other classes (uniform among the
//                                other classes of `objects`)
//     bearing: [lo, hi]          default [-pi, pi], robot frame
//     distance: [lo, hi]         default [1.0, 4.0], m from the base centre
//     min_spacing: 0.3           default 0.3, m of free gap between the bounding circles of any
//                                two drawn objects (and the table)
//     farther_by: 0.5            default 0.5, m
//   moving:                      default none: the target moves in a share of the draws, on the
//                                ground (a target on a table cannot move, nor a sphere: it
//                                would roll on after the segment)
//     share: 0.5                 in [0, 1]
//     start: [lo, hi]            s, motion start (>= 0)
//     speed: [lo, hi]            m/s, 0 < lo, hi <= kMaxMovingSpeed
//     for: [lo, hi]              s, duration of the one segment (> 0); start.hi + for.hi must be
//                                at most `duration`
//     heading: [lo, hi]          default [-pi, pi]: direction of motion relative to the line
//                                base -> object (0 away from the robot, +pi/2 to its left)
//
// Draw order (fixed, so that a seed gives the same scenario on any machine): robot xy, yaw;
// target class, bearing, distance, yaw, shape ranges, mass, friction, colour; table; moving;
// distractors. A draw failing a geometric check (CheckGeometry, the spacing, the moving path) is
// redrawn from the same generator, up to kMaxDrawAttempts times, then rejected with the reason.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/scenario/scenario.hpp"

namespace quadsag::scenario {

inline constexpr double kMaxMovingSpeed = 0.2;         // m/s
inline constexpr int kMaxDrawAttempts = 200;           // redraws of one scenario before rejecting
inline constexpr double kDefaultStrokeMargin = 0.005;  // m
inline constexpr double kDefaultTrunkHeight = 0.60;    // m

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double v) const { return v >= lo && v <= hi; }
};

// One class's HSV profile from the detector config (OpenCV units: hue 0..180, wraps when
// hue_lo > hue_hi; saturation and value 0..255; all bounds inclusive).
struct ColorProfile {
  std::string name;
  double hue_lo = 0, hue_hi = 180;
  double sat_lo = 0, sat_hi = 255;
  double val_lo = 0, val_hi = 255;
  bool Contains(const std::array<int, 3>& hsv) const;
};

// OpenCV's COLOR_RGB2HSV of one 8-bit colour (cv::cvtColor, as the detector does).
std::array<int, 3> RgbToOpenCvHsv(const std::array<uint8_t, 3>& rgb);

struct ObjectClassRanges {
  std::string name;  // the class
  Shape shape = Shape::kCylinder;
  Range radius, length;  // cylinder, sphere (radius)
  Range x, y, z;         // box
  Range mass;
  Range friction{kDefaultFriction, kDefaultFriction};
  std::array<std::array<int, 3>, 2> color{};  // RGB lo, hi
  int line = 0;
  // Largest closing width over the ranges (m).
  double MaxClosingWidth() const;
  // Largest horizontal half extent (bounding circle radius) over the ranges (m).
  double MaxFootprintRadius() const;
};

struct TableRanges {
  Range height, depth, width, edge_distance;
  std::array<uint8_t, 3> color{120, 90, 60};
};

struct DistractorRanges {
  int same_lo = 0, same_hi = 0;
  int other_lo = 0, other_hi = 0;
  Range bearing{-3.141592653589793, 3.141592653589793};
  Range distance{1.0, 4.0};
  double min_spacing = 0.3;
  double farther_by = 0.5;
};

struct MovingRanges {
  double share = 0.0;
  Range start, speed, duration;
  Range heading{-3.141592653589793, 3.141592653589793};
};

struct Distribution {
  double duration = 0.0;
  Range robot_x, robot_y, robot_yaw;
  double robot_z = kDefaultTrunkHeight;
  std::vector<std::pair<std::string, double>> target_classes;  // class, weight (file order)
  Range bearing, distance;
  Range target_yaw{-3.141592653589793, 3.141592653589793};
  std::vector<ObjectClassRanges> objects;  // by class, file order
  std::optional<TableRanges> table;
  std::optional<DistractorRanges> distractors;
  std::optional<MovingRanges> moving;
  int line = 0;  // of the block in its file

  const ObjectClassRanges* FindClass(const std::string& name) const;
};

// What a distribution is checked against at load: the gripper's stroke and the detector's
// colour profiles.
struct DrawLimits {
  double stroke = 0.085;  // m, configs/robot/gripper.yaml
  double stroke_margin = kDefaultStrokeMargin;
  std::vector<ColorProfile> profiles;  // configs/perception/detector.yaml, color.classes
  const ColorProfile* FindProfile(const std::string& name) const;
};

// Loads the limits: the stroke from a gripper file and the profiles from a detector file.
bool LoadDrawLimits(const std::string& gripper_file, const std::string& detector_file,
                    double stroke_margin, DrawLimits* out, std::string* error);

// Draws one concrete scenario from `dist` with `seed` (std::mt19937_64(seed), UnitFromBits),
// named `name`, attributed to `file` in messages. `what` names the draw in errors (e.g.
// "category 'far' draw 17 seed 123"). The result passes CheckGeometry and has no randomize
// entries.
bool DrawScenario(const Distribution& dist, const DrawLimits& limits, uint64_t seed,
                  const std::string& name, const std::string& file, const std::string& what,
                  Scenario* out, std::string* error);

// The scenario as a scenario file: LoadScenarioString of it gives back the same values.
std::string ScenarioToYaml(const Scenario& scenario, const std::string& comment = "");

}  // namespace quadsag::scenario
