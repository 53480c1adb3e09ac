#include "quadsag/viz/plots.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "quadsag/viz/plot.hpp"
#include "quadsag/viz/third_person.hpp"

namespace quadsag::viz {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kStandardPhases[] = {"search", "approach", "grasp", "done", "failed"};

// BGR colours.
const cv::Scalar kBlue(200, 110, 30), kOrange(30, 140, 245), kGreen(50, 160, 50), kRed(50, 50, 210),
    kPurple(160, 60, 140), kGray(150, 150, 150), kDark(60, 60, 60);

cv::Scalar PhaseColor(const std::string& phase) {
  if (phase == "search") return {230, 160, 60};
  if (phase == "approach") return {40, 150, 245};
  if (phase == "grasp") return {60, 190, 60};
  if (phase == "done") return {30, 110, 30};
  if (phase == "failed") return {50, 50, 220};
  return {160, 160, 160};
}

cv::Scalar Lighter(const cv::Scalar& c) {
  return {0.22 * c[0] + 0.78 * 255, 0.22 * c[1] + 0.78 * 255, 0.22 * c[2] + 0.78 * 255};
}

double Seconds(int64_t utime) {
  return utime * 1e-6;
}

struct PhaseInterval {
  double t0, t1;
  std::string phase;
};

// Consecutive equal phases merged; the last lasts until the end of the log.
std::vector<PhaseInterval> PhaseIntervals(const RunLog& log) {
  std::vector<PhaseInterval> out;
  const double end = Seconds(log.LastUtime());
  for (const auto& p : log.phases) {
    const double t = Seconds(p.utime);
    if (!out.empty()) {
      if (out.back().phase == p.phase) continue;
      out.back().t1 = t;
    }
    out.push_back({t, end, p.phase});
  }
  return out;
}

std::vector<Span> PhaseSpans(const std::vector<PhaseInterval>& phases) {
  std::vector<Span> spans;
  for (const auto& p : phases) spans.push_back({p.t0, p.t1, Lighter(PhaseColor(p.phase)), p.phase});
  return spans;
}

// Keeps one sample per `period_s` of sim time: 1 kHz series need no more for a figure.
template <class T>
std::vector<const T*> Thin(const std::vector<T>& v, double period_s) {
  std::vector<const T*> out;
  double last = -std::numeric_limits<double>::infinity();
  for (const auto& s : v) {
    const double t = Seconds(s.utime);
    if (t - last >= period_s || &s == &v.back()) {
      out.push_back(&s);
      last = t;
    }
  }
  return out;
}

Eigen::Isometry3d BasePoseAt(const RunLog& log, int64_t utime) {
  const RobotSample& r = log.robot[static_cast<size_t>(NearestIndex(log.robot, utime))];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = r.p_WB;
  X.linear() = r.quat_WB.toRotationMatrix();
  return X;
}

struct Writer {
  const PlotsOptions& options;
  PlotsReport* report;
  std::string* error;
  bool Write(const std::string& name, const cv::Mat& image) {
    const std::string file = (fs::path(options.out_dir) / name).string();
    if (!WritePng(file, image, error)) return false;
    report->files.push_back(file);
    return true;
  }
};

PlotSpec TimeSpec(const PlotsOptions& o, const std::string& title, const std::string& y_label,
                  const std::vector<PhaseInterval>& phases, int height = 400) {
  PlotSpec s;
  s.title = title;
  s.x_label = "sim time [s]";
  s.y_label = y_label;
  s.width = o.width;
  s.height = height;
  s.spans = PhaseSpans(phases);
  return s;
}

cv::Mat PhasesFigure(const RunLog& log, const std::vector<PhaseInterval>& phases,
                     const PlotsOptions& o) {
  std::vector<std::string> rows(std::begin(kStandardPhases), std::end(kStandardPhases));
  for (const auto& p : phases)
    if (std::find(rows.begin(), rows.end(), p.phase) == rows.end()) rows.push_back(p.phase);
  PlotSpec s;
  s.title = "Behavior-tree phase (BT_STATUS)";
  s.x_label = "sim time [s]";
  s.width = o.width;
  s.height = 110 + 40 * static_cast<int>(rows.size());
  const int n = static_cast<int>(rows.size());
  s.y_range = std::make_pair(-0.5, n - 0.5);
  auto row_of = [&](const std::string& phase) {
    return n - 1 - static_cast<int>(std::find(rows.begin(), rows.end(), phase) - rows.begin());
  };
  for (int i = 0; i < n; ++i) s.y_ticks.push_back({static_cast<double>(n - 1 - i), rows[i]});
  for (const auto& p : phases) {
    const double y = row_of(p.phase);
    // At least a sliver, so a phase held for one tick still shows.
    const double t1 =
        std::max(p.t1, p.t0 + 1e-3 * (Seconds(log.LastUtime()) - Seconds(log.FirstUtime()) + 1));
    s.bands.push_back({p.t0, t1, y - 0.35, y + 0.35, PhaseColor(p.phase)});
  }
  s.x_range = std::make_pair(Seconds(log.FirstUtime()), Seconds(log.LastUtime()));
  if (s.x_range->second <= s.x_range->first) s.x_range->second = s.x_range->first + 1;
  return RenderPlot(s);
}

cv::Mat ImageErrorFigure(const RunLog& log, const std::vector<PhaseInterval>& phases,
                         const PlotsOptions& o) {
  PlotSpec px = TimeSpec(o, "Image error of the target centre (ARM_STATUS, when visible)",
                         "error [px]", phases);
  PlotSpec nm = TimeSpec(o, "Normalised feature error norm", "|e| [-]", phases, 320);
  Series ex{"x (u - cx)", kBlue, {}}, ey{"y (v - cy)", kOrange, {}}, en{"norm", kPurple, {}};
  for (const ArmSample* a : Thin(log.arm, 0.005)) {
    const double t = Seconds(a->utime);
    if (a->target_visible) {
      ex.points.emplace_back(t, a->image_error_px.x());
      ey.points.emplace_back(t, a->image_error_px.y());
      en.points.emplace_back(t, a->image_error_norm);
    } else {  // a gap, not a line across the time the target was not seen
      ex.points.emplace_back(t, kNaN);
      ey.points.emplace_back(t, kNaN);
      en.points.emplace_back(t, kNaN);
    }
  }
  Series zero{"", {0, 0, 0}, {}, 1};
  if (!log.arm.empty())
    zero.points = {{Seconds(log.arm.front().utime), 0}, {Seconds(log.arm.back().utime), 0}};
  px.series = {zero, ex, ey};
  nm.series = {zero, en};
  return StackVertically({RenderPlot(px), RenderPlot(nm)});
}

// Top view (equal axes) above height over time, for the wrist and the end-effector.
cv::Mat ArmFigure(const std::string& frame_name, const std::vector<cv::Point3d>& wrist,
                  const std::vector<cv::Point3d>& ee, const std::vector<double>& t,
                  const std::vector<Marker>& markers, const Series* extra_top,
                  const Series* extra_height, const std::vector<PhaseInterval>& phases,
                  const PlotsOptions& o) {
  PlotSpec top;
  top.title = "Wrist and end-effector in the " + frame_name + ": top view";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.width = o.width;
  top.height = 560;
  top.equal_axes = true;
  top.legend_min_max = false;
  Series sw{"wrist", kBlue, {}}, se{"end-effector", kOrange, {}};
  PlotSpec h = TimeSpec(o, "Height in the " + frame_name, "z [m]", phases, 360);
  Series hw{"wrist z", kBlue, {}}, he{"end-effector z", kOrange, {}};
  for (size_t i = 0; i < t.size(); ++i) {
    sw.points.emplace_back(wrist[i].x, wrist[i].y);
    se.points.emplace_back(ee[i].x, ee[i].y);
    hw.points.emplace_back(t[i], wrist[i].z);
    he.points.emplace_back(t[i], ee[i].z);
  }
  if (extra_top) top.series.push_back(*extra_top);
  top.series.push_back(sw);
  top.series.push_back(se);
  top.markers = markers;
  if (!t.empty()) {
    top.markers.push_back({{wrist.front().x, wrist.front().y}, {255, 255, 255}, "start"});
    top.markers.push_back({{wrist.back().x, wrist.back().y}, {0, 0, 0}, "end"});
  }
  h.series = {hw, he};
  if (extra_height) h.series.push_back(*extra_height);
  return StackVertically({RenderPlot(top), RenderPlot(h)});
}

std::vector<Marker> ObjectMarkers(const RunLog& log) {
  std::vector<Marker> m;
  if (log.truth.empty()) return m;
  const TruthSample& first = log.truth.front();
  const int target = first.TargetIndex();
  for (size_t i = 0; i < first.objects.size(); ++i) {
    const auto& ob = first.objects[i];
    const bool is_target = static_cast<int>(i) == target;
    m.push_back({{ob.p_W.x(), ob.p_W.y()},
                 is_target ? kRed : kGray,
                 ob.name + (is_target ? " (target)" : "")});
    // Where it ended, when it moved (pushed, carried, dropped).
    for (const auto& last : log.truth.back().objects)
      if (last.name == ob.name && (last.p_W - ob.p_W).head<2>().norm() > 0.05)
        m.push_back({{last.p_W.x(), last.p_W.y()},
                     Lighter(is_target ? kRed : kGray),
                     ob.name + " at the end"});
  }
  return m;
}

}  // namespace

bool MakePlots(const RunLog& log, const PlotsOptions& o, PlotsReport* report, std::string* error) {
  *report = PlotsReport{};
  const auto wall0 = std::chrono::steady_clock::now();
  if (log.phases.empty() && log.arm.empty() && log.robot.empty() && log.truth.empty()) {
    *error = "nothing to plot: '" + log.path +
             "' has none of BT_STATUS, ARM_STATUS, ROBOT_STATE, SIM_TRUTH";
    return false;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) {
    *error = "cannot make the folder '" + o.out_dir + "'" + (ec ? ": " + ec.message() : "");
    return false;
  }
  Writer w{o, report, error};
  const std::vector<PhaseInterval> phases = PhaseIntervals(log);
  auto skip = [&](const std::string& file, const std::string& why) {
    report->notes.push_back("skipped " + file + ": " + why);
  };

  if (phases.empty())
    skip("phases.png", "no BT_STATUS");
  else if (!w.Write("phases.png", PhasesFigure(log, phases, o)))
    return false;

  if (log.arm.empty()) {
    skip("image_error.png", "no ARM_STATUS");
    skip("arm_base_frame.png", "no ARM_STATUS");
    skip("arm_world.png", "no ARM_STATUS");
  } else {
    if (!w.Write("image_error.png", ImageErrorFigure(log, phases, o))) return false;
    std::vector<cv::Point3d> wrist_B, ee_B, wrist_W, ee_W;
    std::vector<double> t;
    for (const ArmSample* a : Thin(log.arm, 0.01)) {
      t.push_back(Seconds(a->utime));
      wrist_B.emplace_back(a->p_B_wrist.x(), a->p_B_wrist.y(), a->p_B_wrist.z());
      ee_B.emplace_back(a->p_B_ee.x(), a->p_B_ee.y(), a->p_B_ee.z());
      if (!log.robot.empty()) {
        const Eigen::Vector3d p = BasePoseAt(log, a->utime) * a->p_B_wrist;
        wrist_W.emplace_back(p.x(), p.y(), p.z());
      }
      ee_W.emplace_back(a->p_W_ee.x(), a->p_W_ee.y(), a->p_W_ee.z());
    }
    if (!w.Write("arm_base_frame.png",
                 ArmFigure("base frame", wrist_B, ee_B, t, {}, nullptr, nullptr, phases, o)))
      return false;
    if (log.robot.empty()) {
      skip("arm_world.png", "no ROBOT_STATE (the wrist is reported in the base frame)");
    } else {
      Series base{"base", {190, 190, 190}, {}, 1};
      for (const RobotSample* r : Thin(log.robot, 0.02))
        base.points.emplace_back(r->p_WB.x(), r->p_WB.y());
      Series target_z{"target z (truth)", kRed, {}, 1};
      for (const TruthSample* s : Thin(log.truth, 0.02)) {
        const int i = s->TargetIndex();
        if (i >= 0) target_z.points.emplace_back(Seconds(s->utime), s->objects[i].p_W.z());
      }
      if (!w.Write("arm_world.png",
                   ArmFigure("world", wrist_W, ee_W, t, ObjectMarkers(log), &base,
                             target_z.points.empty() ? nullptr : &target_z, phases, o)))
        return false;
    }
  }

  if (log.robot.empty()) {
    skip("base_xy.png", "no ROBOT_STATE");
  } else {
    PlotSpec s;
    s.title = "Base in the world: top view, heading every second (ROBOT_STATE)";
    s.x_label = "x [m]";
    s.y_label = "y [m]";
    s.width = o.width;
    s.height = 620;
    s.equal_axes = true;
    s.legend_min_max = false;
    Series path{"base path", kBlue, {}};
    double last_arrow = -1e9;
    double extent = 0.5;
    for (const RobotSample* r : Thin(log.robot, 0.01)) {
      path.points.emplace_back(r->p_WB.x(), r->p_WB.y());
      extent = std::max({extent, std::abs(r->p_WB.x() - log.robot.front().p_WB.x()),
                         std::abs(r->p_WB.y() - log.robot.front().p_WB.y())});
    }
    const double arrow = std::clamp(0.12 * extent, 0.1, 0.5);
    for (const RobotSample* r : Thin(log.robot, 1.0)) {
      const double t = Seconds(r->utime);
      if (t - last_arrow < 0.999) continue;
      last_arrow = t;
      const double yaw = YawOf(r->quat_WB);
      s.arrows.push_back(
          {{r->p_WB.x(), r->p_WB.y()},
           {r->p_WB.x() + arrow * std::cos(yaw), r->p_WB.y() + arrow * std::sin(yaw)},
           kOrange});
    }
    s.series = {path};
    s.markers = ObjectMarkers(log);
    s.markers.push_back(
        {{log.robot.front().p_WB.x(), log.robot.front().p_WB.y()}, {255, 255, 255}, "start"});
    s.markers.push_back({{log.robot.back().p_WB.x(), log.robot.back().p_WB.y()}, kDark, "end"});
    if (!w.Write("base_xy.png", RenderPlot(s))) return false;
  }

  if (log.truth.empty()) {
    skip("target_lift.png", "no SIM_TRUTH");
  } else {
    PlotSpec s = TimeSpec(o, "Target lift above its start and height (SIM_TRUTH)", "[m]", phases);
    Series lift{"target lift", kRed, {}}, z{"target z", kBlue, {}, 1};
    bool any_target = false;
    for (const TruthSample* ts : Thin(log.truth, 0.01)) {
      const double t = Seconds(ts->utime);
      lift.points.emplace_back(t, ts->target_lift);
      const int i = ts->TargetIndex();
      if (i >= 0) {
        any_target = true;
        z.points.emplace_back(t, ts->objects[static_cast<size_t>(i)].p_W.z());
      }
    }
    s.series = {lift, z};
    if (!any_target) report->notes.push_back("target_lift.png: SIM_TRUTH names no target object");
    if (!w.Write("target_lift.png", RenderPlot(s))) return false;
  }
  report->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return true;
}

}  // namespace quadsag::viz
