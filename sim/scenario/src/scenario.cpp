#include "quadsag/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "distribution_yaml.hpp"
#include "number_text.hpp"
#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::scenario {
namespace {

using config::Bounds;
using config::ConfigError;
using config::YamlReader;

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- YAML mirror of the schema: strings and optionals, converted to Scenario below. ---------

struct PoseYaml {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Visit("xyz", &xyz);
    a->VisitOptional("rpy", &rpy);
  }
};

using SizeYaml = internal::SizeKeysYaml<double>;

struct MotionYaml {
  double t = 0.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double duration = 0.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("t", &t);
    a->Visit("v", &v);
    a->Visit("for", &duration);
  }
};

struct ObjectYaml {
  std::string name;
  std::string object_class;
  std::string shape;
  SizeYaml size;
  std::optional<double> mass;
  double friction = kDefaultFriction;
  std::array<int, 3> color{128, 128, 128};
  PoseYaml pose;
  bool is_static = false;
  std::vector<MotionYaml> motion;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->VisitOptional("class", &object_class);
    a->VisitEnum("shape", &shape, {"cylinder", "box", "sphere", "capsule"});
    a->Visit("size", &size);
    a->Visit("mass", &mass);
    a->VisitOptional("friction", &friction, Bounds{0.0, 10.0});
    a->VisitOptional("color", &color, Bounds{0, 255});
    a->Visit("pose", &pose);
    a->VisitOptional("static", &is_static);
    a->VisitOptional("motion", &motion);
  }
};

struct BaseYaml {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("xyz", &xyz);
    a->VisitOptional("yaw", &yaw);
  }
};

struct RobotYaml {
  BaseYaml base;
  std::optional<std::array<double, 7>> arm_q;
  template <class A>
  void Serialize(A* a) {
    a->Visit("base", &base);
    a->Visit("arm_q", &arm_q);
  }
};

struct TargetYaml {
  std::string object_class;
  bool expect_absent = false;
  template <class A>
  void Serialize(A* a) {
    a->Visit("class", &object_class);
    a->VisitOptional("expect_absent", &expect_absent);
  }
};

struct SuccessYaml {
  double lift_height = 0.10;
  double hold_time = 3.0;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("lift_height", &lift_height);
    a->VisitOptional("hold_time", &hold_time, Bounds{0.0, kInf});
  }
};

struct CameraYaml {
  std::string resolution = "424x240";
  double fps = 15.0;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("resolution", &resolution);
    a->VisitOptional("fps", &fps);
  }
};

// Evaluation only (the simulator ignores it): which supervisor tree runs and what result the
// scenario expects, for experiments that are not the full mission.
struct MissionYaml {
  std::string tree;
  std::string expect;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("tree", &tree);
    a->VisitOptional("expect", &expect);
  }
};

struct ScenarioYaml {
  std::string name;
  int64_t seed = 0;
  double duration = 0.0;
  RobotYaml robot;
  TargetYaml target;
  SuccessYaml success;
  CameraYaml camera;
  MissionYaml mission;
  std::vector<ObjectYaml> objects;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->VisitOptional("seed", &seed, Bounds{0.0, kInf});
    a->Visit("duration", &duration);
    a->Visit("robot", &robot);
    a->Visit("target", &target);
    a->VisitOptional("success", &success);
    a->VisitOptional("camera", &camera);
    a->VisitOptional("mission", &mission);
    a->VisitOptional("objects", &objects);
    // "randomize" is taken out of the tree before and read by hand: its values are scalars or
    // vectors depending on the key.
  }
};

using internal::Fixed3;
using internal::Num;

std::string LineOf(int line) {
  return line > 0 ? " (line " + std::to_string(line) + ")" : "";
}

bool IsDigits(const std::string& s) {
  return !s.empty() && s.size() <= 5 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

const std::vector<std::string>& SizeKeys(Shape shape) {
  static const std::vector<std::string> kRound{"radius", "length"};
  static const std::vector<std::string> kBox{"x", "y", "z"};
  static const std::vector<std::string> kSphere{"radius"};
  switch (shape) {
    case Shape::kBox:
      return kBox;
    case Shape::kSphere:
      return kSphere;
    default:
      return kRound;
  }
}

Shape ShapeFromName(const std::string& s) {
  if (s == "cylinder") return Shape::kCylinder;
  if (s == "sphere") return Shape::kSphere;
  if (s == "capsule") return Shape::kCapsule;
  return Shape::kBox;  // VisitEnum allowed nothing else
}

// Turns the YAML mirror into a Scenario, with the checks that need more than one field.
class Converter {
 public:
  Converter(const YAML::Node& root, const std::string& file)
      : root_(root), reader_(root, file, "") {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what,
                         const YAML::Node& where) const {
    reader_.Fail(path, what, where);
  }

  void Positive(double v, const std::string& path, const YAML::Node& where,
                const char* unit = "") const {
    if (!(v > 0.0)) Fail(path, "must be positive, got " + Num(v) + unit, where);
  }

  void Convert(const ScenarioYaml& y, Scenario* out) const {
    if (y.name.empty()) Fail("name", "must not be empty", root_["name"]);
    out->name = y.name;
    out->seed = static_cast<uint64_t>(y.seed);
    Positive(y.duration, "duration", root_["duration"], " s");
    out->duration = y.duration;

    const YAML::Node robot = root_["robot"];
    if (!(y.robot.base.xyz.z() > 0.0))
      Fail("robot.base.xyz",
           "the base height (z) must be positive, got " + Num(y.robot.base.xyz.z()),
           robot["base"]["xyz"]);
    out->robot.base_xyz = y.robot.base.xyz;
    out->robot.base_yaw = y.robot.base.yaw;
    out->robot.arm_q = y.robot.arm_q;

    Positive(y.success.lift_height, "success.lift_height", root_["success"]["lift_height"], " m");
    out->success.lift_height = y.success.lift_height;
    out->success.hold_time = y.success.hold_time;
    ConvertCamera(y.camera, &out->camera);
    ConvertMission(y.mission, y.target.expect_absent, &out->mission);

    out->objects.clear();
    std::map<std::string, int> names;
    for (std::size_t i = 0; i < y.objects.size(); ++i) {
      Object o;
      ConvertObject(y.objects[i], static_cast<int>(i), y.duration, &o);
      const auto [it, inserted] = names.emplace(o.name, static_cast<int>(i));
      if (!inserted)
        Fail(ObjectPath(i) + ".name",
             "duplicate object name '" + o.name + "' (also objects[" + std::to_string(it->second) +
                 "])",
             root_["objects"][i]["name"]);
      out->objects.push_back(std::move(o));
    }
    ConvertTarget(y.target, *out, &out->target);
  }

  void ConvertRandomize(const YAML::Node& node, Scenario* out) const {
    out->randomize.clear();
    if (!node.IsDefined() || node.IsNull()) return;
    if (!node.IsMap()) Fail("randomize", "expected a mapping of <field>: [lo, hi]", node);
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string path = "randomize." + key;
      RandomRange r;
      r.key = key;
      ParseRandomKey(key, path, kv.first, *out, &r);
      if (!seen.insert(key).second) Fail(path, "appears twice", kv.first);
      if (r.field == RandomField::kObjectYaw || r.field == RandomField::kObjectRpy) {
        const std::string& obj = out->objects[r.object].name;
        const std::string other =
            obj + (r.field == RandomField::kObjectYaw ? ".pose.rpy" : ".pose.yaw");
        if (seen.count(other))
          Fail(path, "conflicts with randomize." + other + " (yaw is part of rpy)", kv.first);
      }
      ReadRange(kv.second, path, &r);
      out->randomize.push_back(r);
    }
  }

 private:
  void ConvertMission(const MissionYaml& m, bool expect_absent, Mission* out) const {
    const YAML::Node node = root_["mission"];
    if (node.IsDefined() && node["tree"].IsDefined() && m.tree.empty())
      Fail("mission.tree", "must not be empty", node["tree"]);
    out->tree = m.tree;
    out->expect = m.expect.empty() ? (expect_absent ? "not_found" : "grasped") : m.expect;
    const std::vector<std::string> results = {"grasped",         "not_found",    "lost",
                                              "approach_failed", "grasp_failed", "fell",
                                              "timeout",         "done"};
    if (std::find(results.begin(), results.end(), out->expect) == results.end())
      Fail("mission.expect", "unknown result '" + out->expect + "' (known: " + Join(results) + ")",
           node["expect"]);
  }

  static std::string ObjectPath(std::size_t i) { return "objects[" + std::to_string(i) + "]"; }

  void ConvertCamera(const CameraYaml& c, Camera* out) const {
    const YAML::Node node = root_["camera"];
    const std::string& r = c.resolution;
    const auto x = r.find('x');
    const std::string w = x == std::string::npos ? "" : r.substr(0, x);
    const std::string h = x == std::string::npos ? "" : r.substr(x + 1);
    if (!IsDigits(w) || !IsDigits(h) || std::stoi(w) == 0 || std::stoi(h) == 0)
      Fail("camera.resolution", "expected WIDTHxHEIGHT such as 424x240, got '" + r + "'",
           node["resolution"]);
    out->width = std::stoi(w);
    out->height = std::stoi(h);
    if (!(c.fps > 0.0 && c.fps <= 120.0))
      Fail("camera.fps", Num(c.fps) + " is out of range (0, 120]", node["fps"]);
    out->fps = c.fps;
  }

  void ConvertObject(const ObjectYaml& y, int i, double duration, Object* o) const {
    const std::string p = ObjectPath(i);
    const YAML::Node node = root_["objects"][i];
    o->line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    o->name = y.name;
    if (y.name.empty()) Fail(p + ".name", "must not be empty", node["name"]);
    if (y.name.find('.') != std::string::npos)
      Fail(p + ".name", "'" + y.name + "' must not contain '.' (randomize keys use it)",
           node["name"]);
    if (y.name == "robot")
      Fail(p + ".name", "'robot' is reserved for the robot in randomize keys", node["name"]);
    o->object_class = y.object_class;
    o->shape = ShapeFromName(y.shape);
    o->is_static = y.is_static;

    // Size: exactly the keys of the shape, each positive.
    const YAML::Node size = node["size"];
    const std::vector<std::string>& keys = SizeKeys(o->shape);
    const std::map<std::string, std::optional<double>> given{{"radius", y.size.radius},
                                                             {"length", y.size.length},
                                                             {"x", y.size.x},
                                                             {"y", y.size.y},
                                                             {"z", y.size.z}};
    const std::string shape = ShapeName(o->shape);
    for (const auto& [k, v] : given) {
      const bool wanted = std::find(keys.begin(), keys.end(), k) != keys.end();
      if (v && !wanted)
        Fail(p + ".size." + k, "does not apply to a " + shape + " (it takes " + Join(keys) + ")",
             size[k]);
    }
    for (const auto& k : keys) {
      const auto& v = given.at(k);
      if (!v)
        Fail(p + ".size", "a " + shape + " needs " + Join(keys) + " (missing " + k + ")", size);
      Positive(*v, p + ".size." + k, size[k], " m");
    }
    o->size.radius = y.size.radius.value_or(0.0);
    o->size.length = y.size.length.value_or(0.0);
    o->size.box = {y.size.x.value_or(0.0), y.size.y.value_or(0.0), y.size.z.value_or(0.0)};

    if (y.is_static) {
      o->mass = 0.0;
      if (!y.motion.empty())
        Fail(p + ".motion", "a static object cannot move (set static: false)", node["motion"]);
    } else {
      if (!y.mass)
        Fail(p + ".mass", "missing required key: a dynamic object needs a mass (or static: true)",
             node);
      Positive(*y.mass, p + ".mass", node["mass"], " kg");
      o->mass = *y.mass;
      if (y.object_class.empty())
        Fail(p + ".class",
             "missing required key: a dynamic object needs a class (only static obstacles may go "
             "without)",
             node);
    }
    o->friction = y.friction;
    for (int k = 0; k < 3; ++k) o->color[k] = static_cast<uint8_t>(y.color[k]);
    o->pose.xyz = y.pose.xyz;
    o->pose.rpy = y.pose.rpy;

    for (std::size_t j = 0; j < y.motion.size(); ++j) {
      const std::string mp = p + ".motion[" + std::to_string(j) + "]";
      const YAML::Node mn = node["motion"][j];
      const MotionYaml& m = y.motion[j];
      if (m.t < 0.0) Fail(mp + ".t", "must not be negative, got " + Num(m.t) + " s", mn["t"]);
      Positive(m.duration, mp + ".for", mn["for"], " s");
      if (j > 0 && m.t < o->motion.back().end() - 1e-9)
        Fail(mp + ".t",
             "starts at " + Num(m.t) + " s, before motion[" + std::to_string(j - 1) + "] ends at " +
                 Num(o->motion.back().end()) + " s (segments must not overlap, in time order)",
             mn["t"]);
      if (m.t + m.duration > duration + 1e-9)
        Fail(mp + ".for",
             "ends at " + Num(m.t + m.duration) + " s, after the scenario's duration of " +
                 Num(duration) + " s",
             mn["for"]);
      o->motion.push_back({m.t, m.v, m.duration});
    }
  }

  void ConvertTarget(const TargetYaml& y, const Scenario& s, Target* out) const {
    const YAML::Node node = root_["target"];
    if (y.object_class.empty()) Fail("target.class", "must not be empty", node["class"]);
    out->object_class = y.object_class;
    out->expect_absent = y.expect_absent;
    std::vector<std::string> classes;
    int dynamic = -1, any = -1;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& o = s.objects[i];
      if (!o.object_class.empty() &&
          std::find(classes.begin(), classes.end(), o.object_class) == classes.end())
        classes.push_back(o.object_class);
      if (o.object_class != y.object_class) continue;
      if (any < 0) any = static_cast<int>(i);
      if (dynamic < 0 && !o.is_static) dynamic = static_cast<int>(i);
    }
    if (y.expect_absent) {
      if (any >= 0)
        Fail("target.expect_absent",
             "objects[" + std::to_string(any) + "] '" + s.objects[any].name + "' has class '" +
                 y.object_class + "': remove it or drop expect_absent",
             node["expect_absent"]);
      return;
    }
    if (dynamic >= 0) return;
    if (any >= 0)
      Fail("target.class",
           "only static objects have class '" + y.object_class + "' (objects[" +
               std::to_string(any) + "] '" + s.objects[any].name +
               "'); the target must be a dynamic object",
           node["class"]);
    Fail("target.class",
         "no object has class '" + y.object_class + "' (classes: " + Join(classes) +
             "); set expect_absent: true for a search with no object",
         node["class"]);
  }

  void ParseRandomKey(const std::string& key, const std::string& path, const YAML::Node& where,
                      const Scenario& s, RandomRange* r) const {
    const auto dot = key.find('.');
    if (dot == std::string::npos || dot == 0)
      Fail(path, "expected <object>.pose.xyz|rpy|yaw or robot.base.xyz|yaw", where);
    const std::string head = key.substr(0, dot);
    const std::string field = key.substr(dot + 1);
    if (head == "robot") {
      if (field == "base.xyz") {
        r->field = RandomField::kBaseXyz;
      } else if (field == "base.yaw") {
        r->field = RandomField::kBaseYaw;
      } else {
        Fail(path, "unknown robot field '" + field + "' (randomisable: base.xyz, base.yaw)", where);
      }
      return;
    }
    r->object = s.FindObject(head);
    if (r->object < 0) {
      std::vector<std::string> names;
      for (const auto& o : s.objects) names.push_back(o.name);
      Fail(path, "no object named '" + head + "' (objects: " + Join(names) + ")", where);
    }
    if (field == "pose.xyz") {
      r->field = RandomField::kObjectXyz;
    } else if (field == "pose.rpy") {
      r->field = RandomField::kObjectRpy;
    } else if (field == "pose.yaw") {
      r->field = RandomField::kObjectYaw;
    } else {
      Fail(path,
           "unknown field '" + field + "' of object '" + head +
               "' (randomisable: pose.xyz, pose.rpy, pose.yaw)",
           where);
    }
  }

  void ReadRange(const YAML::Node& n, const std::string& path, RandomRange* r) const {
    if (r->Dimensions() == 1) {
      std::array<double, 2> lohi{};
      reader_.Read(n, path, &lohi);
      r->lo.x() = lohi[0];
      r->hi.x() = lohi[1];
      if (lohi[0] > lohi[1]) Fail(path, "lo > hi (" + Num(lohi[0]) + " > " + Num(lohi[1]) + ")", n);
      return;
    }
    std::array<Eigen::Vector3d, 2> lohi;
    reader_.Read(n, path, &lohi);
    r->lo = lohi[0];
    r->hi = lohi[1];
    const bool angles = r->field == RandomField::kObjectRpy;
    const char* names[3] = {angles ? "roll" : "x", angles ? "pitch" : "y", angles ? "yaw" : "z"};
    for (int k = 0; k < 3; ++k)
      if (r->lo[k] > r->hi[k])
        Fail(path,
             std::string("lo > hi for ") + names[k] + " (" + Num(r->lo[k]) + " > " + Num(r->hi[k]) +
                 ")",
             n);
  }

  YAML::Node root_;
  YamlReader reader_;
};

bool LoadFromNode(YAML::Node root, const std::string& file, Scenario* out, std::string* error,
                  std::optional<uint64_t> seed_override) {
  try {
    // A distribution to draw from (distribution.hpp) instead of a concrete scenario.
    if (root.IsMap() && root["draw"].IsDefined())
      return internal::LoadDrawnScenario(root, file, seed_override, out, error);
    // Taken out so that the generic reader does not see it; read by hand below.
    const YAML::Node randomize = root["randomize"];
    if (randomize.IsDefined()) root.remove("randomize");
    ScenarioYaml y;
    if (!config::LoadYamlNode(root, file, &y, error)) return false;
    *out = Scenario{};
    out->file = file;
    Converter c(root, file);
    c.Convert(y, out);
    c.ConvertRandomize(randomize, out);
  } catch (const ConfigError& e) {
    if (error) *error = e.what();
    return false;
  } catch (const YAML::Exception& e) {
    if (error) *error = file + ": " + e.what();
    return false;
  }
  return out->ApplyRandomization(seed_override.value_or(out->seed), error);
}

// Penetration depth of two boxes in the plane by the separating-axis test: centres c, unit
// axes u (columns), half extents h. Negative when apart.
double RectDepth(const Eigen::Vector2d& ca, const Eigen::Matrix2d& ua, const Eigen::Vector2d& ha,
                 const Eigen::Vector2d& cb, const Eigen::Matrix2d& ub, const Eigen::Vector2d& hb) {
  double depth = kInf;
  const Eigen::Vector2d d = cb - ca;
  for (const Eigen::Matrix2d* u : {&ua, &ub}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = u->col(k);
      const double ra =
          ha.x() * std::abs(ua.col(0).dot(axis)) + ha.y() * std::abs(ua.col(1).dot(axis));
      const double rb =
          hb.x() * std::abs(ub.col(0).dot(axis)) + hb.y() * std::abs(ub.col(1).dot(axis));
      depth = std::min(depth, ra + rb - std::abs(d.dot(axis)));
    }
  }
  return depth;
}

double OverlapDepth(const Object& a, const Object& b) {
  if (a.shape == Shape::kSphere && b.shape == Shape::kSphere)
    return a.size.radius + b.size.radius - (a.pose.xyz - b.pose.xyz).norm();
  const Eigen::Vector3d gap = (a.pose.xyz - b.pose.xyz).cwiseAbs();
  return (a.AabbHalfExtents() + b.AabbHalfExtents() - gap).minCoeff();
}

}  // namespace

const char* ShapeName(Shape shape) {
  switch (shape) {
    case Shape::kCylinder:
      return "cylinder";
    case Shape::kBox:
      return "box";
    case Shape::kSphere:
      return "sphere";
    case Shape::kCapsule:
      return "capsule";
  }
  return "?";
}

Eigen::Matrix3d Pose::Rotation() const {
  return Quaternion().toRotationMatrix();
}

Eigen::Quaterniond Pose::Quaternion() const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d Object::AabbHalfExtents() const {
  const Eigen::Matrix3d r = pose.Rotation();
  switch (shape) {
    case Shape::kBox:
      return r.cwiseAbs() * (0.5 * size.box);
    case Shape::kSphere:
      return Eigen::Vector3d::Constant(size.radius);
    case Shape::kCylinder:
    case Shape::kCapsule: {
      const Eigen::Vector3d axis = r.col(2);
      Eigen::Vector3d h;
      for (int k = 0; k < 3; ++k) {
        // A disc of radius r with normal `axis` spans r * sqrt(1 - axis_k^2) along k.
        const double disc = shape == Shape::kCapsule
                                ? size.radius
                                : size.radius * std::sqrt(std::max(0.0, 1.0 - axis[k] * axis[k]));
        h[k] = std::abs(axis[k]) * 0.5 * size.length + disc;
      }
      return h;
    }
  }
  return Eigen::Vector3d::Zero();
}

std::optional<Eigen::Vector3d> Object::MotionVelocityAt(double t) const {
  for (const auto& m : motion)
    if (t >= m.t && t < m.end()) return m.v_W;
  return std::nullopt;
}

int RandomRange::Dimensions() const {
  return field == RandomField::kObjectYaw || field == RandomField::kBaseYaw ? 1 : 3;
}

int Scenario::FindObject(std::string_view object_name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == object_name) return static_cast<int>(i);
  return -1;
}

int Scenario::TargetIndex() const {
  if (target.expect_absent) return -1;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].is_static && objects[i].object_class == target.object_class)
      return static_cast<int>(i);
  return -1;
}

bool Scenario::ApplyRandomization(uint64_t draw_seed, std::string* error) {
  std::mt19937_64 gen(draw_seed);  // the engine's sequence is fixed by the standard
  for (const RandomRange& r : randomize) {
    Eigen::Vector3d v;
    for (int k = 0; k < r.Dimensions(); ++k) {
      const double u = UnitFromBits(gen());
      v[k] = r.lo[k] + u * (r.hi[k] - r.lo[k]);
    }
    switch (r.field) {
      case RandomField::kObjectXyz:
        objects[r.object].pose.xyz = v;
        break;
      case RandomField::kObjectRpy:
        objects[r.object].pose.rpy = v;
        break;
      case RandomField::kObjectYaw:
        objects[r.object].pose.rpy.z() = v.x();
        break;
      case RandomField::kBaseXyz:
        robot.base_xyz = v;
        break;
      case RandomField::kBaseYaw:
        robot.base_yaw = v.x();
        break;
    }
  }
  drawn_seed = draw_seed;
  return CheckGeometry(error);
}

bool Scenario::CheckGeometry(std::string* error) const {
  const std::string seed_note =
      randomize.empty() || !drawn_seed ? "" : " with randomize seed " + std::to_string(*drawn_seed);
  auto fail = [&](const std::string& what, int line) {
    if (error) *error = file + ": " + what + seed_note + LineOf(line);
    return false;
  };
  if (robot.base_xyz.z() <= 0.0)
    return fail(
        "robot.base.xyz: the base height (z) must be positive, got " + Num(robot.base_xyz.z()), 0);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Object& o = objects[i];
    const std::string p = "objects[" + std::to_string(i) + "]";
    const Eigen::Vector3d h = o.AabbHalfExtents();
    const double bottom = o.pose.xyz.z() - h.z();
    if (bottom < -kContactTolerance)
      return fail(
          p + ".pose.xyz: '" + o.name + "' reaches z = " + Fixed3(bottom) + " m, below the ground",
          o.line);
    for (std::size_t j = 0; j < i; ++j) {
      const Object& other = objects[j];
      if (o.is_static && other.is_static) continue;  // obstacles may be built from parts
      const double depth = OverlapDepth(o, other);
      if (depth > kContactTolerance)
        return fail(p + ".pose: '" + o.name + "' overlaps '" + other.name + "' (objects[" +
                        std::to_string(j) + "]) by " + Fixed3(depth) + " m",
                    o.line);
    }
    // Robot footprint: a yawed box on the ground against the object's AABB.
    const double z_depth =
        std::min(o.pose.xyz.z() + h.z(), kRobotFootprintHeight) - std::max(bottom, 0.0);
    const double c = std::cos(robot.base_yaw), s = std::sin(robot.base_yaw);
    Eigen::Matrix2d u_robot;
    u_robot << c, -s, s, c;
    const double xy_depth =
        RectDepth(robot.base_xyz.head<2>(), u_robot,
                  Eigen::Vector2d(0.5 * kRobotFootprintX, 0.5 * kRobotFootprintY),
                  o.pose.xyz.head<2>(), Eigen::Matrix2d::Identity(), h.head<2>());
    const double depth = std::min(z_depth, xy_depth);
    if (depth > kContactTolerance)
      return fail(p + ".pose: '" + o.name + "' overlaps the robot footprint (" +
                      Num(kRobotFootprintX) + " x " + Num(kRobotFootprintY) + " x " +
                      Num(kRobotFootprintHeight) + " m box at robot.base) by " + Fixed3(depth) +
                      " m",
                  o.line);
  }
  return true;
}

bool LoadScenario(const std::string& file, Scenario* out, std::string* error,
                  std::optional<uint64_t> seed_override) {
  YAML::Node root;
  if (!config::ParseYamlFile(file, &root, error)) return false;
  return LoadFromNode(root, file, out, error, seed_override);
}

bool LoadScenarioString(const std::string& text, const std::string& name, Scenario* out,
                        std::string* error, std::optional<uint64_t> seed_override) {
  YAML::Node root;
  if (!config::ParseYamlString(text, name, &root, error)) return false;
  return LoadFromNode(root, name, out, error, seed_override);
}

}  // namespace quadsag::scenario
