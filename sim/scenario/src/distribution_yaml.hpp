#pragma once
// Internal: the YAML mirror of a distribution (distribution.hpp) and its converter, shared by
// the benchmark loader and the scenario loader's `draw:` block.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/scenario/distribution.hpp"

namespace quadsag::scenario::internal {

using Range2 = std::array<double, 2>;

// The size keys of every shape (which ones a shape needs is checked after reading): a value
// each in a scenario, a range each in a distribution.
template <class T>
struct SizeKeysYaml {
  std::optional<T> radius, length, x, y, z;
  template <class A>
  void Serialize(A* a) {
    a->Visit("radius", &radius);
    a->Visit("length", &length);
    a->Visit("x", &x);
    a->Visit("y", &y);
    a->Visit("z", &z);
  }
};

struct ObjectClassYaml {
  std::string shape;
  SizeKeysYaml<Range2> size;
  Range2 mass{};
  std::optional<Range2> friction;
  std::array<std::array<int, 3>, 2> color{};
  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("shape", &shape, {"cylinder", "box", "sphere"});
    a->Visit("size", &size);
    a->Visit("mass", &mass);
    a->Visit("friction", &friction);
    a->Visit("color", &color, config::Bounds{0, 255});
  }
};

struct RobotDistYaml {
  std::optional<std::array<std::array<double, 2>, 2>> xy;
  std::optional<Range2> yaw;
  std::optional<double> z;
  template <class A>
  void Serialize(A* a) {
    a->Visit("xy", &xy);
    a->Visit("yaw", &yaw);
    a->Visit("z", &z);
  }
};

struct TargetDistYaml {
  std::map<std::string, double> classes;
  Range2 bearing{}, distance{};
  std::optional<Range2> yaw;
  template <class A>
  void Serialize(A* a) {
    a->Visit("classes", &classes);
    a->Visit("bearing", &bearing);
    a->Visit("distance", &distance);
    a->Visit("yaw", &yaw);
  }
};

struct TableYaml {
  Range2 height{}, depth{}, width{}, edge_distance{};
  std::optional<std::array<int, 3>> color;
  template <class A>
  void Serialize(A* a) {
    a->Visit("height", &height);
    a->Visit("depth", &depth);
    a->Visit("width", &width);
    a->Visit("edge_distance", &edge_distance);
    a->Visit("color", &color, config::Bounds{0, 255});
  }
};

struct DistractorYaml {
  std::optional<std::array<int, 2>> same_class, other_class;
  std::optional<Range2> bearing, distance;
  std::optional<double> min_spacing, farther_by;
  template <class A>
  void Serialize(A* a) {
    a->Visit("same_class", &same_class, config::Bounds{0, 10});
    a->Visit("other_class", &other_class, config::Bounds{0, 10});
    a->Visit("bearing", &bearing);
    a->Visit("distance", &distance);
    a->Visit("min_spacing", &min_spacing, config::Bounds{0.0, 10.0});
    a->Visit("farther_by", &farther_by, config::Bounds{0.0, 100.0});
  }
};

struct MovingYaml {
  double share = 0.0;
  Range2 start{}, speed{}, duration{};
  std::optional<Range2> heading;
  template <class A>
  void Serialize(A* a) {
    a->Visit("share", &share, config::Bounds{0.0, 1.0});
    a->Visit("start", &start);
    a->Visit("speed", &speed);
    a->Visit("for", &duration);
    a->Visit("heading", &heading);
  }
};

struct DistributionYaml {
  double duration = 0.0;
  std::optional<RobotDistYaml> robot;
  TargetDistYaml target;
  std::optional<std::map<std::string, ObjectClassYaml>> objects;
  std::optional<TableYaml> table;
  std::optional<DistractorYaml> distractors;
  std::optional<MovingYaml> moving;
  template <class A>
  void Serialize(A* a) {
    a->Visit("duration", &duration);
    a->Visit("robot", &robot);
    a->Visit("target", &target);
    a->Visit("objects", &objects);
    a->Visit("table", &table);
    a->Visit("distractors", &distractors);
    a->Visit("moving", &moving);
  }
};

// The checks of distribution.hpp's schema. Throws config::ConfigError through `reader`.
class DistributionConverter;

// The first configs/<relative> found in the folder of `file` or above it, or "".
std::string FindConfigAbove(const std::string& file, const std::string& relative);
// `path` relative to the folder of `file` (unless absolute).
std::string ResolveNextTo(const std::string& file, const std::string& path);

// Converts and checks a distribution (see distribution.cpp). `path` is its key path ("" at the
// top level), `node` its mapping, `defaults` the benchmark's objects (or null).
Distribution ConvertDistribution(const config::YamlReader& reader, const DrawLimits& limits,
                                 const DistributionYaml& y, const std::string& path,
                                 const YAML::Node& node,
                                 const std::vector<ObjectClassRanges>* defaults);
std::vector<ObjectClassRanges> ConvertObjectClasses(const config::YamlReader& reader,
                                                    const DrawLimits& limits,
                                                    const std::map<std::string, ObjectClassYaml>& y,
                                                    const std::string& path,
                                                    const YAML::Node& node);

// Loads the limits named by optional `gripper` / `detector` keys (relative to `file`), else
// found above `file`; throws config::ConfigError via reader on failure.
DrawLimits LoadLimitsFor(const config::YamlReader& reader, const YAML::Node& root,
                         const std::string& file, const std::optional<std::string>& gripper,
                         const std::optional<std::string>& detector, double stroke_margin);

// The `draw:` block of a scenario file: keys name, seed, gripper, detector, stroke_margin, draw.
// Draws with `seed` into *out. Throws config::ConfigError on a bad block; returns false with
// *error when no valid draw was found.
bool LoadDrawnScenario(const YAML::Node& root, const std::string& file,
                       std::optional<uint64_t> seed_override, Scenario* out, std::string* error);

}  // namespace quadsag::scenario::internal
