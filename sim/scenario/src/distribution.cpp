#include "quadsag/scenario/distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "distribution_yaml.hpp"
#include "number_text.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/perception/config.hpp"

namespace quadsag::scenario {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kQuantum = 1e-4;  // drawn lengths, angles, masses: 0.1 mm, 0.1 mrad, 0.1 g
constexpr int64_t kMaxColorsChecked = int64_t{1} << 22;
constexpr int kPlacementTries = 30;  // per distractor, within one attempt

using internal::Fixed3;
using internal::Num;

// Shortest decimal that reads back as exactly v.
std::string Exact(double v) {
  if (v == 0.0) return "0";
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// k / 10000 as the nearest double (division by the exact 1e4), so that the shortest decimal
// that reads back as the value is the 4-decimal one.
constexpr double kPerMetre = 10000.0;  // 1 / kQuantum, exact
double Quantize(double v) {
  return std::round(v * kPerMetre) / kPerMetre;
}
double QuantizeUp(double v) {
  return std::ceil(v * kPerMetre - 1e-6) / kPerMetre;
}
double QuantizeDown(double v) {
  return std::floor(v * kPerMetre + 1e-6) / kPerMetre;
}
double QuantizeToZero(double v) {
  return v < 0 ? -QuantizeDown(-v) : QuantizeDown(v);
}

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

std::string RangeText(const Range& r) {
  return "[" + Num(r.lo) + ", " + Num(r.hi) + "]";
}

std::string ClassList(const std::vector<ObjectClassRanges>& objects) {
  std::string out;
  for (const auto& o : objects) out += (out.empty() ? "" : ", ") + o.name;
  return out.empty() ? "none" : out;
}

// Uniform draws from one generator, in a fixed order.
class Draws {
 public:
  explicit Draws(uint64_t seed) : gen_(seed) {}
  double Unit() { return UnitFromBits(gen_()); }
  double In(const Range& r) { return r.lo + Unit() * (r.hi - r.lo); }
  int Int(int lo, int hi) {  // inclusive
    const int n = hi - lo + 1;
    return lo + std::min(n - 1, static_cast<int>(Unit() * n));
  }

 private:
  std::mt19937_64 gen_;
};

// Horizontal bounding-circle radius of an upright object.
double FootprintRadius(const Object& o) {
  switch (o.shape) {
    case Shape::kBox:
      return 0.5 * std::hypot(o.size.box.x(), o.size.box.y());
    default:
      return o.size.radius;
  }
}

// Distance from point p to a rectangle (centre c, yaw, half extents h) in the plane; 0 inside.
double PointRectDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw,
                         const Eigen::Vector2d& h) {
  const Eigen::Vector2d d = p - c;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const Eigen::Vector2d local(cy * d.x() + sy * d.y(), -sy * d.x() + cy * d.y());
  const Eigen::Vector2d out = (local.cwiseAbs() - h).cwiseMax(0.0);
  return out.norm();
}

struct Placed {
  Eigen::Vector2d xy;
  double radius;
};

}  // namespace

// --- Small public helpers. ---------------------------------------------------------------------

bool ColorProfile::Contains(const std::array<int, 3>& hsv) const {
  const bool hue_ok = hue_lo <= hue_hi ? (hsv[0] >= hue_lo && hsv[0] <= hue_hi)
                                       : (hsv[0] >= hue_lo || hsv[0] <= hue_hi);
  return hue_ok && hsv[1] >= sat_lo && hsv[1] <= sat_hi && hsv[2] >= val_lo && hsv[2] <= val_hi;
}

std::array<int, 3> RgbToOpenCvHsv(const std::array<uint8_t, 3>& rgb) {
  cv::Mat in(1, 1, CV_8UC3), out;
  in.at<cv::Vec3b>(0, 0) = cv::Vec3b(rgb[0], rgb[1], rgb[2]);
  cv::cvtColor(in, out, cv::COLOR_RGB2HSV);
  const cv::Vec3b hsv = out.at<cv::Vec3b>(0, 0);
  return {hsv[0], hsv[1], hsv[2]};
}

double ObjectClassRanges::MaxClosingWidth() const {
  switch (shape) {
    case Shape::kBox:
      return std::min(x.hi, y.hi);
    default:
      return 2.0 * radius.hi;
  }
}

double ObjectClassRanges::MaxFootprintRadius() const {
  switch (shape) {
    case Shape::kBox:
      return 0.5 * std::hypot(x.hi, y.hi);
    default:
      return radius.hi;
  }
}

const ObjectClassRanges* Distribution::FindClass(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

const ColorProfile* DrawLimits::FindProfile(const std::string& name) const {
  for (const auto& p : profiles)
    if (p.name == name) return &p;
  return nullptr;
}

bool LoadDrawLimits(const std::string& gripper_file, const std::string& detector_file,
                    double stroke_margin, DrawLimits* out, std::string* error) {
  model::GripperDescription gripper;
  if (!config::LoadYamlFile(gripper_file, &gripper, error)) return false;
  perception::DetectorConfig detector;
  if (!perception::LoadDetectorConfig(detector_file, &detector, error)) return false;
  *out = DrawLimits{};
  out->stroke = gripper.stroke;
  out->stroke_margin = stroke_margin;
  for (const auto& c : detector.color.classes)
    out->profiles.push_back(ColorProfile{c.name, c.hue[0], c.hue[1], c.saturation[0],
                                         c.saturation[1], c.value[0], c.value[1]});
  if (!(stroke_margin >= 0.0 && stroke_margin < out->stroke)) {
    if (error)
      *error = "stroke_margin " + Num(stroke_margin) + " m must be in [0, stroke " +
               Num(out->stroke) + " m)";
    return false;
  }
  return true;
}

namespace internal {

std::string FindConfigAbove(const std::string& file, const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The file's folder and above, then the current folder and above (a copy of a scenario in a
  // run folder, loaded by a process started from the repository).
  for (fs::path dir : {fs::absolute(fs::path(file), ec).parent_path(), fs::current_path(ec)}) {
    for (int depth = 0; depth < 32 && !dir.empty(); ++depth) {
      const fs::path candidate = dir / relative;
      if (fs::exists(candidate, ec)) return candidate.string();
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  return "";
}

std::string ResolveNextTo(const std::string& file, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

// --- Conversion of the YAML mirror with the checks of the schema. ------------------------------

class DistributionConverter {
 public:
  DistributionConverter(const config::YamlReader& reader, const DrawLimits& limits)
      : reader_(reader), limits_(limits) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what,
                         const YAML::Node& where) const {
    reader_.Fail(path, what, where);
  }

  Range ToRange(const std::array<double, 2>& r, const std::string& path, const YAML::Node& node,
                double min_lo = -std::numeric_limits<double>::infinity(),
                bool strict = false) const {
    if (r[0] > r[1]) Fail(path, "lo > hi (" + Num(r[0]) + " > " + Num(r[1]) + ")", node);
    if (strict ? !(r[0] > min_lo) : !(r[0] >= min_lo))
      Fail(path,
           "lo " + Num(r[0]) + " must be " + (strict ? "greater than " : "at least ") + Num(min_lo),
           node);
    return Range{r[0], r[1]};
  }

  std::vector<ObjectClassRanges> ConvertObjects(const std::map<std::string, ObjectClassYaml>& y,
                                                const std::string& path,
                                                const YAML::Node& node) const {
    std::vector<ObjectClassRanges> out;
    for (const auto& [name, c] : y) {
      const std::string p = path + "." + name;
      const YAML::Node n = node[name];
      ObjectClassRanges o;
      o.name = name;
      o.line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
      o.shape = c.shape == "box" ? Shape::kBox
                                 : (c.shape == "sphere" ? Shape::kSphere : Shape::kCylinder);
      const YAML::Node sn = n["size"];
      const std::vector<std::string> keys =
          o.shape == Shape::kBox      ? std::vector<std::string>{"x", "y", "z"}
          : o.shape == Shape::kSphere ? std::vector<std::string>{"radius"}
                                      : std::vector<std::string>{"radius", "length"};
      const std::map<std::string, std::pair<const std::optional<std::array<double, 2>>*, Range*>>
          given{{"radius", {&c.size.radius, &o.radius}},
                {"length", {&c.size.length, &o.length}},
                {"x", {&c.size.x, &o.x}},
                {"y", {&c.size.y, &o.y}},
                {"z", {&c.size.z, &o.z}}};
      std::string key_list;
      for (const auto& k : keys) key_list += (key_list.empty() ? "" : ", ") + k;
      for (const auto& [k, v] : given) {
        const bool wanted = std::find(keys.begin(), keys.end(), k) != keys.end();
        if (v.first->has_value() && !wanted)
          Fail(p + ".size." + k, "does not apply to a " + c.shape + " (it takes " + key_list + ")",
               sn[k]);
        if (!wanted) continue;
        if (!v.first->has_value())
          Fail(p + ".size", "a " + c.shape + " needs " + key_list + " (missing " + k + ")", sn);
        *v.second = ToRange(**v.first, p + ".size." + k, sn[k], 0.0, true);
      }
      o.mass = ToRange(c.mass, p + ".mass", n["mass"], 0.0, true);
      if (c.friction) o.friction = ToRange(*c.friction, p + ".friction", n["friction"], 0.0);
      if (o.friction.hi > 10.0)
        Fail(p + ".friction", "hi " + Num(o.friction.hi) + " is above 10", n["friction"]);
      for (int k = 0; k < 3; ++k) {
        if (c.color[0][k] > c.color[1][k])
          Fail(p + ".color",
               "lo > hi for channel " + std::to_string(k) + " (" + std::to_string(c.color[0][k]) +
                   " > " + std::to_string(c.color[1][k]) + ")",
               n["color"]);
        o.color[0][k] = c.color[0][k];
        o.color[1][k] = c.color[1][k];
      }
      CheckStroke(o, p, n);
      CheckColors(o, p, n);
      out.push_back(o);
    }
    return out;
  }

  void CheckStroke(const ObjectClassRanges& o, const std::string& p, const YAML::Node& n) const {
    const double limit = limits_.stroke - limits_.stroke_margin;
    const double w = o.MaxClosingWidth();
    if (w <= limit + 1e-12) return;
    const std::string how = o.shape == Shape::kBox
                                ? "the smaller of size.x and size.y up to " + Num(w) + " m"
                                : "2 x size.radius up to " + Num(w) + " m";
    Fail(p + ".size",
         "too wide for the gripper: the closing width (" + how + ") exceeds the stroke " +
             Num(limits_.stroke) + " m minus the margin " + Num(limits_.stroke_margin) + " m (" +
             Num(limit) + " m)",
         n["size"]);
  }

  // Every integer colour of the RGB box must map inside the class's detector profile.
  void CheckColors(const ObjectClassRanges& o, const std::string& p, const YAML::Node& n) const {
    const ColorProfile* profile = limits_.FindProfile(o.name);
    if (!profile) {
      std::string names;
      for (const auto& q : limits_.profiles) names += (names.empty() ? "" : ", ") + q.name;
      Fail(p,
           "the detector config has no colour profile for class '" + o.name +
               "' (profiles: " + (names.empty() ? "none" : names) + ")",
           n);
    }
    int64_t count = 1;
    for (int k = 0; k < 3; ++k) count *= o.color[1][k] - o.color[0][k] + 1;
    if (count > kMaxColorsChecked)
      Fail(p + ".color",
           "the range holds " + std::to_string(count) + " colours, more than " +
               std::to_string(kMaxColorsChecked) + " that are checked against the profile",
           n["color"]);
    cv::Mat rgb(1, static_cast<int>(count), CV_8UC3), hsv;
    int i = 0;
    for (int r = o.color[0][0]; r <= o.color[1][0]; ++r)
      for (int g = o.color[0][1]; g <= o.color[1][1]; ++g)
        for (int b = o.color[0][2]; b <= o.color[1][2]; ++b)
          rgb.at<cv::Vec3b>(0, i++) =
              cv::Vec3b(static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b));
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    for (int j = 0; j < i; ++j) {
      const cv::Vec3b h = hsv.at<cv::Vec3b>(0, j);
      if (profile->Contains({h[0], h[1], h[2]})) continue;
      const cv::Vec3b c = rgb.at<cv::Vec3b>(0, j);
      Fail(p + ".color",
           "colour [" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
               std::to_string(c[2]) + "] of the range is HSV [" + std::to_string(h[0]) + ", " +
               std::to_string(h[1]) + ", " + std::to_string(h[2]) +
               "] (OpenCV units), outside the detector profile of '" + o.name + "' (hue [" +
               Num(profile->hue_lo) + ", " + Num(profile->hue_hi) + "], saturation [" +
               Num(profile->sat_lo) + ", " + Num(profile->sat_hi) + "], value [" +
               Num(profile->val_lo) + ", " + Num(profile->val_hi) + "])",
           n["color"]);
    }
  }

  // `path` is the distribution's key path ("" at the top, "categories[2]", "draw"); `node` its
  // mapping. `defaults` are the benchmark's top-level objects (may be null).
  Distribution Convert(const DistributionYaml& y, const std::string& path, const YAML::Node& node,
                       const std::vector<ObjectClassRanges>* defaults) const {
    auto P = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
    Distribution d;
    d.line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    if (!(y.duration > 0.0))
      Fail(P("duration"), "must be positive, got " + Num(y.duration) + " s", node["duration"]);
    d.duration = y.duration;

    const YAML::Node rn = node["robot"];
    if (y.robot) {
      const auto& r = *y.robot;
      if (r.xy) {
        d.robot_x = ToRange({(*r.xy)[0][0], (*r.xy)[1][0]}, P("robot.xy") + " (x)", rn["xy"]);
        d.robot_y = ToRange({(*r.xy)[0][1], (*r.xy)[1][1]}, P("robot.xy") + " (y)", rn["xy"]);
      }
      if (r.yaw) {
        d.robot_yaw = ToRange(*r.yaw, P("robot.yaw"), rn["yaw"], -2 * kPi);
        if (d.robot_yaw.hi > 2 * kPi)
          Fail(P("robot.yaw"), "hi " + Num(d.robot_yaw.hi) + " is above 2 pi", rn["yaw"]);
      }
      if (r.z) {
        if (!(*r.z > 0.0)) Fail(P("robot.z"), "must be positive, got " + Num(*r.z), rn["z"]);
        d.robot_z = *r.z;
      }
    }

    // Objects first: the target's classes refer to them.
    const YAML::Node on = node["objects"];
    if (y.objects) {
      d.objects = ConvertObjects(*y.objects, P("objects"), on);
    } else if (defaults) {
      d.objects = *defaults;
    } else {
      Fail(P("objects"), "missing required key: the ranges of each class", node);
    }
    if (d.objects.empty()) Fail(P("objects"), "must name at least one class", on);

    const YAML::Node tn = node["target"];
    const std::string tp = P("target");
    double total = 0.0;
    for (const auto& [name, w] : y.target.classes) {
      if (!(w >= 0.0))
        Fail(tp + ".classes." + name, "weight must not be negative, got " + Num(w),
             tn["classes"][name]);
      if (!d.FindClass(name))
        Fail(tp + ".classes." + name,
             "no ranges for class '" + name + "' in " + P("objects") +
                 " (classes: " + ClassList(d.objects) + ")",
             tn["classes"][name]);
      d.target_classes.emplace_back(name, w);
      total += w;
    }
    if (!(total > 0.0))
      Fail(tp + ".classes", "needs at least one class with a positive weight", tn["classes"]);
    d.bearing = ToRange(y.target.bearing, tp + ".bearing", tn["bearing"]);
    if (d.bearing.hi - d.bearing.lo > 2 * kPi + 1e-9)
      Fail(tp + ".bearing", "spans more than 2 pi (" + RangeText(d.bearing) + ")", tn["bearing"]);
    d.distance = ToRange(y.target.distance, tp + ".distance", tn["distance"], 0.0, true);
    if (y.target.yaw) d.target_yaw = ToRange(*y.target.yaw, tp + ".yaw", tn["yaw"]);

    // The largest footprint among the target's classes.
    double target_radius = 0.0;
    std::string widest;
    for (const auto& [name, w] : d.target_classes) {
      if (w <= 0.0) continue;
      const double r = d.FindClass(name)->MaxFootprintRadius();
      if (r > target_radius) {
        target_radius = r;
        widest = name;
      }
    }

    if (y.table) {
      const YAML::Node n = node["table"];
      const std::string p = P("table");
      TableRanges t;
      t.height = ToRange(y.table->height, p + ".height", n["height"], 0.0, true);
      t.depth = ToRange(y.table->depth, p + ".depth", n["depth"], 0.0, true);
      t.width = ToRange(y.table->width, p + ".width", n["width"], 0.0, true);
      t.edge_distance =
          ToRange(y.table->edge_distance, p + ".edge_distance", n["edge_distance"], 0.0, true);
      if (t.edge_distance.lo < target_radius)
        Fail(p + ".edge_distance",
             "lo " + Num(t.edge_distance.lo) + " m is less than the footprint radius " +
                 Fixed3(target_radius) + " m of class '" + widest +
                 "': the object would overhang the table's edge",
             n["edge_distance"]);
      if (t.depth.lo < t.edge_distance.hi + target_radius)
        Fail(p + ".depth",
             "table too small: depth lo " + Num(t.depth.lo) + " m is less than edge_distance hi " +
                 Num(t.edge_distance.hi) + " m plus the footprint radius " + Fixed3(target_radius) +
                 " m of class '" + widest + "'",
             n["depth"]);
      if (t.width.lo < 2.0 * target_radius)
        Fail(p + ".width",
             "table too small: width lo " + Num(t.width.lo) + " m is less than the footprint " +
                 Fixed3(2.0 * target_radius) + " m of class '" + widest + "'",
             n["width"]);
      if (y.table->color)
        for (int k = 0; k < 3; ++k) t.color[k] = static_cast<uint8_t>((*y.table->color)[k]);
      d.table = t;
    }

    if (y.distractors) {
      const YAML::Node n = node["distractors"];
      const std::string p = P("distractors");
      const auto& yd = *y.distractors;
      DistractorRanges r;
      if (yd.same_class) {
        r.same_lo = (*yd.same_class)[0];
        r.same_hi = (*yd.same_class)[1];
      }
      if (yd.other_class) {
        r.other_lo = (*yd.other_class)[0];
        r.other_hi = (*yd.other_class)[1];
      }
      for (const auto& [key, lo, hi] : {std::tuple{"same_class", r.same_lo, r.same_hi},
                                        std::tuple{"other_class", r.other_lo, r.other_hi}}) {
        if (lo > hi)
          Fail(p + "." + key, "lo > hi (" + std::to_string(lo) + " > " + std::to_string(hi) + ")",
               n[key]);
      }
      if (yd.bearing) r.bearing = ToRange(*yd.bearing, p + ".bearing", n["bearing"]);
      if (r.bearing.hi - r.bearing.lo > 2 * kPi + 1e-9)
        Fail(p + ".bearing", "spans more than 2 pi (" + RangeText(r.bearing) + ")", n["bearing"]);
      if (yd.distance)
        r.distance = ToRange(*yd.distance, p + ".distance", n["distance"], 0.0, true);
      if (yd.min_spacing) r.min_spacing = *yd.min_spacing;
      if (yd.farther_by) r.farther_by = *yd.farther_by;
      const YAML::Node where_dist = yd.distance ? n["distance"] : n;
      if (r.same_hi > 0 && r.distance.hi < d.distance.lo + r.farther_by)
        Fail(p + ".distance",
             "a same-class distractor can never be farther than the target by farther_by " +
                 Num(r.farther_by) + " m: distance hi " + Num(r.distance.hi) +
                 " m < target distance lo " + Num(d.distance.lo) + " m + " + Num(r.farther_by) +
                 " m",
             where_dist);
      std::vector<std::string> others;
      for (const auto& o : d.objects) {
        bool is_target = false;
        for (const auto& [name, w] : d.target_classes) is_target |= (name == o.name && w > 0);
        if (!is_target) others.push_back(o.name);
      }
      // Every target class needs another class to draw from.
      if (r.other_hi > 0 && d.objects.size() < 2)
        Fail(p + ".other_class",
             "no other class to draw from (classes: " + ClassList(d.objects) + ")",
             n["other_class"]);
      // Room: the drawn objects' discs (radius + half the spacing) must fit in the region's area.
      double widest_any = 0.0;
      for (const auto& o : d.objects) widest_any = std::max(widest_any, o.MaxFootprintRadius());
      const int n_obj = r.same_hi + r.other_hi + 1;
      const double disc = kPi * std::pow(widest_any + 0.5 * r.min_spacing, 2);
      const double area = 0.5 * (r.bearing.hi - r.bearing.lo) *
                          (r.distance.hi * r.distance.hi - r.distance.lo * r.distance.lo);
      if (n_obj * disc > area)
        Fail(p + ".min_spacing",
             "impossible spacing: " + std::to_string(n_obj) + " objects " + Num(r.min_spacing) +
                 " m apart need at least " + Fixed3(n_obj * disc) +
                 " m^2, the distractors' region " + "(bearing " + RangeText(r.bearing) +
                 ", distance " + RangeText(r.distance) + ") has " + Fixed3(area) + " m^2",
             yd.min_spacing ? n["min_spacing"] : n);
      d.distractors = r;
    }

    if (y.moving) {
      const YAML::Node n = node["moving"];
      const std::string p = P("moving");
      const auto& ym = *y.moving;
      MovingRanges m;
      m.share = ym.share;
      m.start = ToRange(ym.start, p + ".start", n["start"], 0.0);
      m.speed = ToRange(ym.speed, p + ".speed", n["speed"], 0.0, true);
      if (m.speed.hi > kMaxMovingSpeed + 1e-12)
        Fail(p + ".speed",
             "hi " + Num(m.speed.hi) + " m/s exceeds the limit of " + Num(kMaxMovingSpeed) + " m/s",
             n["speed"]);
      m.duration = ToRange(ym.duration, p + ".for", n["for"], 0.0, true);
      if (ym.heading) m.heading = ToRange(*ym.heading, p + ".heading", n["heading"]);
      if (m.start.hi + m.duration.hi > d.duration + 1e-9)
        Fail(p + ".for",
             "a motion may end at " + Num(m.start.hi + m.duration.hi) +
                 " s (start hi + for hi), after the duration of " + Num(d.duration) + " s",
             n["for"]);
      for (const auto& [name, w] : d.target_classes)
        if (m.share > 0.0 && w > 0.0 && d.FindClass(name)->shape == Shape::kSphere)
          Fail(p,
               "class '" + name +
                   "' is a sphere: it would roll on after its motion (the simulator sets an "
                   "object's velocity only during a segment); give it weight 0 or drop moving",
               n);
      if (d.table && m.share > 0.0)
        Fail(p, "a target on a table cannot move (it would leave the table); drop table or moving",
             n);
      d.moving = m;
    }
    return d;
  }

 private:
  const config::YamlReader& reader_;
  const DrawLimits& limits_;
};

Distribution ConvertDistribution(const config::YamlReader& reader, const DrawLimits& limits,
                                 const DistributionYaml& y, const std::string& path,
                                 const YAML::Node& node,
                                 const std::vector<ObjectClassRanges>* defaults) {
  return DistributionConverter(reader, limits).Convert(y, path, node, defaults);
}

std::vector<ObjectClassRanges> ConvertObjectClasses(const config::YamlReader& reader,
                                                    const DrawLimits& limits,
                                                    const std::map<std::string, ObjectClassYaml>& y,
                                                    const std::string& path,
                                                    const YAML::Node& node) {
  return DistributionConverter(reader, limits).ConvertObjects(y, path, node);
}

DrawLimits LoadLimitsFor(const config::YamlReader& reader, const YAML::Node& root,
                         const std::string& file, const std::optional<std::string>& gripper,
                         const std::optional<std::string>& detector, double stroke_margin) {
  auto find = [&](const std::optional<std::string>& given, const char* key,
                  const std::string& relative) {
    if (given) {
      if (given->empty()) reader.Fail(key, "must not be empty", root[key]);
      return ResolveNextTo(file, *given);
    }
    const std::string found = FindConfigAbove(file, relative);
    if (found.empty())
      reader.Fail(key,
                  "missing: no " + relative +
                      " in the folder of this file, the current folder or above them; set " + key +
                      ": <path>",
                  root);
    return found;
  };
  const std::string g = find(gripper, "gripper", "configs/robot/gripper.yaml");
  const std::string d = find(detector, "detector", "configs/perception/detector.yaml");
  DrawLimits limits;
  std::string why;
  if (!LoadDrawLimits(g, d, stroke_margin, &limits, &why)) {
    const char* key =
        why.rfind(g, 0) == 0 ? "gripper" : (why.rfind(d, 0) == 0 ? "detector" : "stroke_margin");
    reader.Fail(key, why, root[key].IsDefined() ? root[key] : root);
  }
  return limits;
}

namespace {
struct DrawnScenarioYaml {
  std::string name;
  int64_t seed = 0;
  std::optional<std::string> gripper, detector;
  double stroke_margin = kDefaultStrokeMargin;
  DistributionYaml draw;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->VisitOptional("seed", &seed, config::Bounds{0.0, 9007199254740991.0});
    a->Visit("gripper", &gripper);
    a->Visit("detector", &detector);
    a->VisitOptional("stroke_margin", &stroke_margin, config::Bounds{0.0, 0.05});
    a->Visit("draw", &draw);
  }
};
}  // namespace

bool LoadDrawnScenario(const YAML::Node& root, const std::string& file,
                       std::optional<uint64_t> seed_override, Scenario* out, std::string* error) {
  DrawnScenarioYaml y;
  config::YamlReader reader(root, file, "");
  reader.Read(root, "", &y);
  if (y.name.empty()) reader.Fail("name", "must not be empty", root["name"]);
  const DrawLimits limits =
      LoadLimitsFor(reader, root, file, y.gripper, y.detector, y.stroke_margin);
  const Distribution d = ConvertDistribution(reader, limits, y.draw, "draw", root["draw"], nullptr);
  const uint64_t seed = seed_override.value_or(static_cast<uint64_t>(y.seed));
  if (!DrawScenario(d, limits, seed, y.name, file, "draw with seed " + std::to_string(seed), out,
                    error))
    return false;
  out->drawn_seed = seed;
  return true;
}

}  // namespace internal

// --- Drawing. ----------------------------------------------------------------------------------

namespace {

Object DrawObject(const ObjectClassRanges& c, Draws* g, double yaw, const std::string& name) {
  Object o;
  o.name = name;
  o.object_class = c.name;
  o.shape = c.shape;
  switch (c.shape) {
    case Shape::kBox:
      o.size.box = {Quantize(g->In(c.x)), Quantize(g->In(c.y)), Quantize(g->In(c.z))};
      break;
    case Shape::kSphere:
      o.size.radius = Quantize(g->In(c.radius));
      break;
    default:
      o.size.radius = Quantize(g->In(c.radius));
      o.size.length = Quantize(g->In(c.length));
      break;
  }
  // Quantising may not widen a size past its range (nor the closing width past the stroke).
  auto clamp = [](double v, const Range& r) {
    return std::clamp(v, QuantizeUp(r.lo) > r.hi ? r.lo : QuantizeUp(r.lo),
                      QuantizeDown(r.hi) < r.lo ? r.hi : QuantizeDown(r.hi));
  };
  o.size.radius = c.shape == Shape::kBox ? 0.0 : clamp(o.size.radius, c.radius);
  if (c.shape == Shape::kCylinder) o.size.length = clamp(o.size.length, c.length);
  if (c.shape == Shape::kBox)
    o.size.box = {clamp(o.size.box.x(), c.x), clamp(o.size.box.y(), c.y),
                  clamp(o.size.box.z(), c.z)};
  o.mass = clamp(Quantize(g->In(c.mass)), c.mass);
  o.friction = clamp(Quantize(g->In(c.friction)), c.friction);
  for (int k = 0; k < 3; ++k)
    o.color[k] = static_cast<uint8_t>(g->Int(c.color[0][k], c.color[1][k]));
  o.pose.rpy = {0.0, 0.0, Quantize(WrapAngle(yaw))};
  return o;
}

double HalfHeight(const Object& o) {
  switch (o.shape) {
    case Shape::kBox:
      return 0.5 * o.size.box.z();
    case Shape::kSphere:
      return o.size.radius;
    default:
      return 0.5 * o.size.length;
  }
}

const ObjectClassRanges& PickClass(const Distribution& d, Draws* g) {
  double total = 0.0;
  for (const auto& [name, w] : d.target_classes) total += w;
  const double u = g->Unit() * total;
  double acc = 0.0;
  const ObjectClassRanges* last = nullptr;
  for (const auto& [name, w] : d.target_classes) {
    if (w <= 0.0) continue;
    last = d.FindClass(name);
    acc += w;
    if (u < acc) return *last;
  }
  return *last;
}

// One attempt; false with *why when a check fails (the caller redraws).
bool DrawOnce(const Distribution& d, Draws* g, Scenario* s, std::string* why) {
  s->objects.clear();
  s->duration = d.duration;
  s->robot.base_xyz = {Quantize(g->In(d.robot_x)), Quantize(g->In(d.robot_y)), d.robot_z};
  s->robot.base_yaw = Quantize(g->In(d.robot_yaw));
  s->robot.arm_q.reset();
  const Eigen::Vector2d base = s->robot.base_xyz.head<2>();
  const double base_yaw = s->robot.base_yaw;

  const ObjectClassRanges& cls = PickClass(d, g);
  const double bearing = g->In(d.bearing);
  const double distance = g->In(d.distance);
  const double yaw = g->In(d.target_yaw);
  const double phi = base_yaw + bearing;  // world direction base -> target
  const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d xy = base + distance * dir;
  Object target = DrawObject(cls, g, yaw, cls.name + "1");
  s->target.object_class = cls.name;
  s->target.expect_absent = false;
  s->mission = Mission{};
  s->mission.expect = "grasped";  // as a file without a mission block
  const double hz = HalfHeight(target);
  target.pose.xyz = {Quantize(xy.x()), Quantize(xy.y()), QuantizeUp(hz)};
  const double target_distance = (target.pose.xyz.head<2>() - base).norm();

  std::optional<Object> table;
  if (d.table) {
    const TableRanges& t = *d.table;
    const double height = Quantize(g->In(t.height));
    const double depth = Quantize(g->In(t.depth));
    const double width = Quantize(g->In(t.width));
    const double edge = g->In(t.edge_distance);
    const double fp = FootprintRadius(target);
    const double lateral = (2.0 * g->Unit() - 1.0) * std::max(0.0, 0.5 * width - fp);
    const Eigen::Vector2d perp(-dir.y(), dir.x());
    const Eigen::Vector2d c =
        target.pose.xyz.head<2>() + (0.5 * depth - edge) * dir - lateral * perp;
    Object tb;
    tb.name = "table";
    tb.shape = Shape::kBox;
    tb.is_static = true;
    tb.mass = 0.0;
    tb.color = t.color;
    tb.size.box = {depth, width, height};
    tb.pose.xyz = {Quantize(c.x()), Quantize(c.y()), 0.5 * height};
    tb.pose.rpy = {0.0, 0.0, Quantize(WrapAngle(phi))};
    target.pose.xyz.z() = QuantizeUp(height + hz);
    // The object must stand wholly on the top (after quantising).
    const double inside =
        PointRectDistance(target.pose.xyz.head<2>(), tb.pose.xyz.head<2>(), tb.pose.rpy.z(),
                          0.5 * tb.size.box.head<2>() - Eigen::Vector2d::Constant(fp));
    if (inside > 1e-9) {
      *why = "the object does not stand wholly on the table";
      return false;
    }
    table = tb;
  }

  if (d.moving && g->Unit() < d.moving->share) {
    const MovingRanges& m = *d.moving;
    const double t0 = Quantize(g->In(m.start));
    const double dur = Quantize(g->In(m.duration));
    const double speed = g->In(m.speed);
    const double heading = phi + g->In(m.heading);
    MotionSegment seg;
    seg.t = std::max(0.0, t0);
    seg.duration = std::max(kQuantum, std::min(dur, QuantizeDown(d.duration - seg.t)));
    seg.v_W = {QuantizeToZero(speed * std::cos(heading)), QuantizeToZero(speed * std::sin(heading)),
               0.0};
    target.motion.push_back(seg);
  }

  std::vector<Placed> placed{{target.pose.xyz.head<2>(), FootprintRadius(target)}};
  s->objects.push_back(target);

  if (d.distractors) {
    const DistractorRanges& r = *d.distractors;
    const int n_same = g->Int(r.same_lo, r.same_hi);
    const int n_other = g->Int(r.other_lo, r.other_hi);
    std::vector<const ObjectClassRanges*> others;
    for (const auto& o : d.objects)
      if (o.name != cls.name) others.push_back(&o);
    if (n_other > 0 && others.empty()) {
      *why = "no other class for the distractors";
      return false;
    }
    std::map<std::string, int> counts{{cls.name, 1}};
    for (int k = 0; k < n_same + n_other; ++k) {
      const bool same = k < n_same;
      const ObjectClassRanges& c =
          same ? cls
               : *others[std::min(others.size() - 1,
                                  static_cast<std::size_t>(g->Unit() * others.size()))];
      const std::string name = c.name + std::to_string(++counts[c.name]);
      Object o = DrawObject(c, g, g->In(d.target_yaw), name);
      const double fp = FootprintRadius(o);
      Range dist = r.distance;
      if (same) dist.lo = std::max(dist.lo, target_distance + r.farther_by);
      if (dist.lo > dist.hi) {
        *why = "no room for a same-class distractor farther than the target by " +
               Num(r.farther_by) + " m (target at " + Fixed3(target_distance) + " m)";
        return false;
      }
      bool ok = false;
      for (int tries = 0; tries < kPlacementTries && !ok; ++tries) {
        const double b = base_yaw + g->In(r.bearing);
        const double dd = g->In(dist);
        const Eigen::Vector2d p(Quantize(base.x() + dd * std::cos(b)),
                                Quantize(base.y() + dd * std::sin(b)));
        if (same && (p - base).norm() < target_distance + r.farther_by) continue;
        ok = true;
        for (const Placed& q : placed)
          if ((p - q.xy).norm() - q.radius - fp < r.min_spacing) ok = false;
        if (ok && table)
          ok = PointRectDistance(p, table->pose.xyz.head<2>(), table->pose.rpy.z(),
                                 0.5 * table->size.box.head<2>()) -
                   fp >=
               r.min_spacing;
        if (ok)
          ok = PointRectDistance(p, base, base_yaw,
                                 Eigen::Vector2d(0.5 * kRobotFootprintX, 0.5 * kRobotFootprintY)) -
                   fp >=
               r.min_spacing;
        if (ok) o.pose.xyz = {p.x(), p.y(), QuantizeUp(HalfHeight(o))};
      }
      if (!ok) {
        *why = "no place for distractor '" + name + "' " + Num(r.min_spacing) +
               " m from the others in " + std::to_string(kPlacementTries) + " tries";
        return false;
      }
      placed.push_back({o.pose.xyz.head<2>(), fp});
      s->objects.push_back(o);
    }
  }
  if (table) s->objects.push_back(*table);

  if (!s->CheckGeometry(why)) return false;
  // A moving target: its path (start, 8 steps, end) must not run into anything.
  const Object& t0 = s->objects[0];
  if (!t0.motion.empty()) {
    Scenario moved = *s;
    for (int k = 1; k <= 8; ++k) {
      Object& o = moved.objects[0];
      o.pose.xyz = t0.pose.xyz + t0.motion[0].v_W * (t0.motion[0].duration * k / 8.0);
      if (!moved.CheckGeometry(why)) {
        *why = "the moving target's path: " + *why;
        return false;
      }
    }
  }
  return true;
}

}  // namespace

bool DrawScenario(const Distribution& dist, const DrawLimits& /*limits*/, uint64_t seed,
                  const std::string& name, const std::string& file, const std::string& what,
                  Scenario* out, std::string* error) {
  Draws g(seed);
  std::string why;
  for (int attempt = 0; attempt < kMaxDrawAttempts; ++attempt) {
    Scenario s;
    s.file = file;
    s.name = name;
    s.seed = seed;
    if (DrawOnce(dist, &g, &s, &why)) {
      *out = std::move(s);
      return true;
    }
  }
  if (error)
    *error = file + ": " + what + ": no valid draw in " + std::to_string(kMaxDrawAttempts) +
             " attempts (last: " + why + ")" +
             (dist.line > 0 ? " (line " + std::to_string(dist.line) + ")" : "");
  return false;
}

// --- Writing a scenario file. -------------------------------------------------------------------

std::string ScenarioToYaml(const Scenario& s, const std::string& comment) {
  auto vec = [](const Eigen::Vector3d& v) {
    return "[" + Exact(v.x()) + ", " + Exact(v.y()) + ", " + Exact(v.z()) + "]";
  };
  std::string y;
  if (!comment.empty()) {
    std::size_t start = 0;
    while (start <= comment.size()) {
      const auto end = comment.find('\n', start);
      y += "# " +
           comment.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  y += "name: " + s.name + "\n";
  y += "seed: " + std::to_string(s.seed) + "\n";
  y += "duration: " + Exact(s.duration) + "\n";
  y += "robot:\n  base: {xyz: " + vec(s.robot.base_xyz) + ", yaw: " + Exact(s.robot.base_yaw) +
       "}\n";
  if (s.robot.arm_q) {
    y += "  arm_q: [";
    for (int k = 0; k < 7; ++k) y += (k ? ", " : "") + Exact((*s.robot.arm_q)[k]);
    y += "]\n";
  }
  y += "target: {class: " + s.target.object_class +
       (s.target.expect_absent ? ", expect_absent: true" : "") + "}\n";
  y += "success: {lift_height: " + Exact(s.success.lift_height) +
       ", hold_time: " + Exact(s.success.hold_time) + "}\n";
  y += "camera: {resolution: " + std::to_string(s.camera.width) + "x" +
       std::to_string(s.camera.height) + ", fps: " + Exact(s.camera.fps) + "}\n";
  if (!s.mission.tree.empty() || !s.mission.expect.empty()) {
    y += "mission: {";
    if (!s.mission.tree.empty()) y += "tree: " + s.mission.tree + ", ";
    y += "expect: " + s.mission.expect + "}\n";
  }
  if (!s.objects.empty()) y += "objects:\n";
  for (const Object& o : s.objects) {
    y += "  - name: " + o.name + "\n";
    if (!o.object_class.empty()) y += "    class: " + o.object_class + "\n";
    y += std::string("    shape: ") + ShapeName(o.shape) + "\n";
    switch (o.shape) {
      case Shape::kBox:
        y += "    size: {x: " + Exact(o.size.box.x()) + ", y: " + Exact(o.size.box.y()) +
             ", z: " + Exact(o.size.box.z()) + "}\n";
        break;
      case Shape::kSphere:
        y += "    size: {radius: " + Exact(o.size.radius) + "}\n";
        break;
      default:
        y += "    size: {radius: " + Exact(o.size.radius) + ", length: " + Exact(o.size.length) +
             "}\n";
        break;
    }
    if (o.is_static) {
      y += "    static: true\n";
    } else {
      y += "    mass: " + Exact(o.mass) + "\n";
    }
    y += "    friction: " + Exact(o.friction) + "\n";
    y += "    color: [" + std::to_string(o.color[0]) + ", " + std::to_string(o.color[1]) + ", " +
         std::to_string(o.color[2]) + "]\n";
    y += "    pose: {xyz: " + vec(o.pose.xyz) + ", rpy: " + vec(o.pose.rpy) + "}\n";
    if (!o.motion.empty()) {
      y += "    motion:\n";
      for (const MotionSegment& m : o.motion)
        y += "      - {t: " + Exact(m.t) + ", v: " + vec(m.v_W) + ", for: " + Exact(m.duration) +
             "}\n";
    }
  }
  return y;
}

}  // namespace quadsag::scenario
