#include "batch_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "quadsag/viz/plot.hpp"

namespace quadsag::run {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string RateLabel(const Rate& r) {
  return r.name + " (" + std::to_string(r.k) + "/" + std::to_string(r.n) + ")";
}

}  // namespace

bool DrawSuccessByCategory(const BatchStats& stats, const std::string& png, std::string* error) {
  std::vector<Rate> rates = stats.categories;
  rates.insert(rates.begin(), stats.overall);
  viz::PlotSpec spec;
  spec.title = "Success by category (bars: rate; whiskers: 95 % Wilson interval)";
  spec.x_label = "success rate (%)";
  spec.width = 900;
  spec.height = std::max(260, 90 + 34 * static_cast<int>(rates.size()));
  spec.x_range = {0.0, 100.0};
  const double top = static_cast<double>(rates.size());
  spec.y_range = {0.4, top + 0.6};
  spec.legend_min_max = false;
  viz::Series whiskers{"", {0, 0, 0}, {}, 2, false};
  for (std::size_t j = 0; j < rates.size(); ++j) {
    const Rate& r = rates[j];
    const double y = top - static_cast<double>(j);
    spec.y_ticks.push_back({y, RateLabel(r)});
    if (r.n == 0) continue;
    const double rate = 100.0 * r.k / r.n;
    spec.bands.push_back({0.0, std::max(rate, 0.3), y - 0.32, y + 0.32,
                          j == 0 ? cv::Scalar(150, 110, 40) : cv::Scalar(210, 160, 90)});
    if (!r.ci) continue;
    const double lo = 100.0 * r.ci->lo, hi = 100.0 * r.ci->hi;
    for (const auto& p :
         {cv::Point2d(lo, y), cv::Point2d(hi, y), cv::Point2d(kNaN, kNaN),
          cv::Point2d(lo, y - 0.15), cv::Point2d(lo, y + 0.15), cv::Point2d(kNaN, kNaN),
          cv::Point2d(hi, y - 0.15), cv::Point2d(hi, y + 0.15), cv::Point2d(kNaN, kNaN)})
      whiskers.points.push_back(p);
  }
  spec.series.push_back(whiskers);
  return viz::SavePlot(png, spec, error);
}

bool DrawTimeToGrasp(const std::vector<BatchRow>& rows, const std::string& png,
                     std::string* error) {
  std::vector<double> t;
  for (const BatchRow& r : rows)
    if (r.run.result == "grasped" && r.run.t_grasped) t.push_back(*r.run.t_grasped);
  viz::PlotSpec spec;
  spec.x_label = "t_grasped (s of sim time)";
  spec.y_label = "runs";
  spec.legend_min_max = false;
  const double hi = t.empty() ? 60.0 : *std::max_element(t.begin(), t.end());
  const std::vector<double> ticks = viz::NiceTicks(0.0, std::max(hi, 1.0), 12);
  const double width = ticks.size() > 1 ? ticks[1] - ticks[0] : 5.0;
  const int bins = std::max(1, static_cast<int>(std::floor(hi / width)) + 1);
  std::vector<int> count(bins, 0);
  for (const double v : t)
    ++count[std::clamp(static_cast<int>(std::floor(v / width)), 0, bins - 1)];
  int most = 1;
  for (int b = 0; b < bins; ++b) {
    most = std::max(most, count[b]);
    if (count[b] > 0)
      spec.bands.push_back({b * width, (b + 1) * width - 0.04 * width, 0.0,
                            static_cast<double>(count[b]), cv::Scalar(120, 170, 90)});
  }
  spec.x_range = {0.0, bins * width};
  spec.y_range = {0.0, most + 0.5};
  for (const double v : viz::NiceTicks(0.0, most, 6))  // whole runs only
    if (std::abs(v - std::round(v)) < 1e-9)
      spec.y_ticks.push_back({v, std::to_string(std::lround(v))});
  char title[160];
  std::snprintf(title, sizeof(title), "Time to grasp over the %zu grasped runs (bins of %g s)",
                t.size(), width);
  spec.title = title;
  const auto median = Percentile(t, 0.5);
  if (median) {
    char name[64];
    std::snprintf(name, sizeof(name), "median %.1f s", *median);
    spec.series.push_back({name, {40, 40, 200}, {{*median, 0.0}, {*median, most + 0.5}}, 2, false});
  }
  return viz::SavePlot(png, spec, error);
}

}  // namespace quadsag::run
