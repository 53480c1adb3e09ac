#include "quadsag/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace quadsag::viz {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTextScale = 0.45;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

// Pads a data range by 5% (and opens an empty or zero-width one).
std::pair<double, double> Padded(const Range& r) {
  if (r.Empty()) return {0.0, 1.0};
  double lo = r.lo, hi = r.hi;
  if (hi - lo < 1e-12) {
    const double d = std::max(1e-3, 0.1 * std::abs(lo));
    return {lo - d, hi + d};
  }
  const double m = 0.05 * (hi - lo);
  return {lo - m, hi + m};
}

cv::Size TextSize(const std::string& text, double scale = kTextScale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline);
}

void Text(cv::Mat* img, const std::string& text, cv::Point at, const cv::Scalar& color,
          double scale = kTextScale) {
  cv::putText(*img, text, at, kFont, scale, color, 1, cv::LINE_AA);
}

// Pixels as int without overflow for far-off points (the line is clipped afterwards).
int ClampPixel(double v) {
  return static_cast<int>(std::clamp(v, -1e6, 1e6));
}

void ClippedLine(cv::Mat* img, const cv::Rect& area, cv::Point a, cv::Point b,
                 const cv::Scalar& color, int thickness) {
  if (cv::clipLine(area, a, b)) cv::line(*img, a, b, color, thickness, cv::LINE_AA);
}

}  // namespace

cv::Point PlotLayout::ToPixel(const cv::Point2d& p) const {
  const double u = area.x + (p.x - x0) / (x1 - x0) * area.width;
  const double v = area.y + area.height - (p.y - y0) / (y1 - y0) * area.height;
  return {ClampPixel(std::round(u)), ClampPixel(std::round(v))};
}

std::vector<double> NiceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || count < 1) return ticks;
  // The round step nearest (in ratio) to the raw one: about `count` ticks, never far off.
  const double raw = (hi - lo) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(std::log(m * power / raw)) < std::abs(std::log(step / raw))) step = m * power;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  if (step > 0 && std::isfinite(step))
    decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

cv::Mat RenderPlot(const PlotSpec& spec, PlotLayout* layout_out) {
  const int W = std::max(spec.width, 200), H = std::max(spec.height, 150);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));

  // Data range.
  Range xr, yr;
  for (const auto& s : spec.series)
    for (const auto& p : s.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) xr.Add(p.x), yr.Add(p.y);
  for (const auto& b : spec.bands) xr.Add(b.x0), xr.Add(b.x1), yr.Add(b.y0), yr.Add(b.y1);
  for (const auto& a : spec.arrows)
    xr.Add(a.from.x), xr.Add(a.to.x), yr.Add(a.from.y), yr.Add(a.to.y);
  for (const auto& m : spec.markers) xr.Add(m.at.x), yr.Add(m.at.y);
  for (const auto& s : spec.spans) xr.Add(s.x0), xr.Add(s.x1);
  auto [x0, x1] = spec.x_range ? *spec.x_range : Padded(xr);
  auto [y0, y1] = spec.y_range ? *spec.y_range : Padded(yr);
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;

  // Margins: room for the widest y tick label.
  int label_width = 40;
  for (const auto& t : spec.y_ticks) label_width = std::max(label_width, TextSize(t.label).width);
  const int y_label_room = spec.y_label.empty() ? 0 : 22;  // the y label runs up the left side
  const int L = label_width + 22 + y_label_room, R = 20, T = 36, B = 52;
  PlotLayout layout;
  layout.area = cv::Rect(L, T, std::max(10, W - L - R), std::max(10, H - T - B));
  if (spec.equal_axes) {
    const double sx = (x1 - x0) / layout.area.width, sy = (y1 - y0) / layout.area.height;
    const double s = std::max(sx, sy), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * layout.area.width, x1 = cx + 0.5 * s * layout.area.width;
    y0 = cy - 0.5 * s * layout.area.height, y1 = cy + 0.5 * s * layout.area.height;
  }
  layout.x0 = x0, layout.x1 = x1, layout.y0 = y0, layout.y1 = y1;
  const cv::Rect& area = layout.area;
  auto px = [&](const cv::Point2d& p) { return layout.ToPixel(p); };

  // Spans behind everything.
  for (const auto& s : spec.spans) {
    const int u0 = std::clamp(px({s.x0, y0}).x, area.x, area.x + area.width);
    const int u1 = std::clamp(px({s.x1, y0}).x, area.x, area.x + area.width);
    if (u1 <= u0) continue;
    cv::rectangle(img, cv::Rect(u0, area.y, u1 - u0, area.height), s.color, cv::FILLED);
    if (!s.label.empty() && TextSize(s.label, 0.4).width + 4 < u1 - u0)
      Text(&img, s.label, {u0 + 2, area.y + 13}, {90, 90, 90}, 0.4);
  }

  // Grid and ticks.
  const std::vector<double> xt = NiceTicks(x0, x1, std::max(2, area.width / 90));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : x1 - x0;
  for (const double t : xt) {
    const int u = px({t, y0}).x;
    cv::line(img, {u, area.y}, {u, area.y + area.height}, kGrid, 1);
    cv::line(img, {u, area.y + area.height}, {u, area.y + area.height + 5}, kBlack, 1);
    const std::string label = FormatTick(t, xstep);
    Text(&img, label, {u - TextSize(label).width / 2, area.y + area.height + 19}, kBlack);
  }
  std::vector<Tick> yt = spec.y_ticks;
  if (yt.empty()) {
    const std::vector<double> v = NiceTicks(y0, y1, std::max(2, area.height / 60));
    const double ystep = v.size() > 1 ? v[1] - v[0] : y1 - y0;
    for (const double t : v) yt.push_back({t, FormatTick(t, ystep)});
  }
  for (const auto& t : yt) {
    const int v = px({x0, t.value}).y;
    if (v < area.y - 1 || v > area.y + area.height + 1) continue;
    cv::line(img, {area.x, v}, {area.x + area.width, v}, kGrid, 1);
    cv::line(img, {area.x - 5, v}, {area.x, v}, kBlack, 1);
    Text(&img, t.label, {area.x - 8 - TextSize(t.label).width, v + 5}, kBlack);
  }

  // Data.
  for (const auto& b : spec.bands) {
    cv::Point a = px({b.x0, b.y1}), c = px({b.x1, b.y0});
    cv::Rect r(cv::Point(std::min(a.x, c.x), std::min(a.y, c.y)),
               cv::Point(std::max(a.x, c.x) + 1, std::max(a.y, c.y) + 1));
    r &= area;
    if (r.area() > 0) cv::rectangle(img, r, b.color, cv::FILLED);
  }
  for (const auto& s : spec.series) {
    const cv::Point2d* prev = nullptr;
    for (const auto& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        prev = nullptr;
        continue;
      }
      if (s.markers) {
        if (area.contains(px(p))) cv::circle(img, px(p), s.thickness + 1, s.color, cv::FILLED);
      } else if (prev) {
        ClippedLine(&img, area, px(*prev), px(p), s.color, s.thickness);
      } else if (area.contains(px(p))) {
        cv::circle(img, px(p), std::max(1, s.thickness / 2), s.color, cv::FILLED);
      }
      prev = &p;
    }
  }
  for (const auto& a : spec.arrows) {
    cv::Point p = px(a.from), q = px(a.to);
    if (area.contains(p) && area.contains(q))
      cv::arrowedLine(img, p, q, a.color, 1, cv::LINE_AA, 0, 0.3);
  }
  for (const auto& m : spec.markers) {
    const cv::Point p = px(m.at);
    if (!area.contains(p)) continue;
    cv::circle(img, p, 5, m.color, cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, 5, kBlack, 1, cv::LINE_AA);
    if (m.label.empty()) continue;
    const int tw = TextSize(m.label, 0.4).width;  // left of the point near the right edge
    Text(&img, m.label, {p.x + 8 + tw < W ? p.x + 8 : p.x - 8 - tw, p.y - 6}, kBlack, 0.4);
  }

  // Frame, titles, legend.
  cv::rectangle(img, area, kBlack, 1);
  Text(&img, spec.title, {L, 24}, kBlack, 0.6);
  Text(&img, spec.x_label, {area.x + area.width / 2 - TextSize(spec.x_label).width / 2, H - 10},
       kBlack);
  if (!spec.y_label.empty()) {
    const cv::Size ts = TextSize(spec.y_label);
    cv::Mat label(ts.height + 8, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    Text(&label, spec.y_label, {2, ts.height + 2}, kBlack);
    cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int top = std::max(0, area.y + area.height / 2 - label.rows / 2);
    if (top + label.rows <= H && label.cols + 2 <= W)
      label.copyTo(img(cv::Rect(2, top, label.cols, label.rows)));
  }
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (const auto& s : spec.series) {
    if (s.name.empty()) continue;
    std::string entry = s.name;
    if (spec.legend_min_max) {
      Range r;
      for (const auto& p : s.points)
        if (std::isfinite(p.x)) r.Add(p.y);
      if (!r.Empty()) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "  [%.3g .. %.3g]", r.lo, r.hi);
        entry += buf;
      }
    }
    legend.emplace_back(entry, s.color);
  }
  if (!legend.empty()) {
    int lw = 0;
    for (const auto& [text, color] : legend) lw = std::max(lw, TextSize(text).width);
    // In the corner of the plot area that covers the fewest data points.
    const int bw = lw + 38, bh = 18 * static_cast<int>(legend.size()) + 8;
    const cv::Rect corners[] = {
        {area.x + area.width - bw - 6, area.y + 6, bw, bh},
        {area.x + 6, area.y + 6, bw, bh},
        {area.x + area.width - bw - 6, area.y + area.height - bh - 6, bw, bh},
        {area.x + 6, area.y + area.height - bh - 6, bw, bh}};
    cv::Rect box = corners[0];
    int fewest = INT32_MAX;
    for (const cv::Rect& c : corners) {
      int n = 0;
      for (const auto& sr : spec.series) {  // segments crossing the box, not just points in it
        const cv::Point2d* prev = nullptr;
        for (const auto& p : sr.points) {
          if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
            prev = nullptr;
            continue;
          }
          cv::Point a = px(p), b = prev ? px(*prev) : a;
          if (cv::clipLine(c, a, b)) ++n;
          prev = &p;
        }
      }
      for (const auto& m : spec.markers) n += c.contains(px(m.at)) ? 50 : 0;
      if (n < fewest) fewest = n, box = c;
    }
    cv::Mat roi = img(box & area);
    cv::addWeighted(roi, 0.25, cv::Mat(roi.size(), roi.type(), cv::Scalar(255, 255, 255)), 0.75, 0,
                    roi);
    cv::rectangle(img, box & area, {160, 160, 160}, 1);
    int y = box.y + 17;
    for (const auto& [text, color] : legend) {
      cv::line(img, {box.x + 6, y - 5}, {box.x + 26, y - 5}, color, 3);
      Text(&img, text, {box.x + 32, y}, kBlack);
      y += 18;
    }
  }
  if (layout_out) *layout_out = layout;
  return img;
}

cv::Mat StackVertically(const std::vector<cv::Mat>& panels) {
  cv::Mat out;
  if (!panels.empty()) cv::vconcat(panels, out);
  return out;
}

bool WritePng(const std::string& file, const cv::Mat& image, std::string* error) {
  bool ok = false;
  try {
    ok = !image.empty() && cv::imwrite(file, image);
  } catch (const cv::Exception& e) {
    if (error) *error = "cannot write '" + file + "': " + e.what();
    return false;
  }
  if (!ok && error) *error = "cannot write '" + file + "'";
  return ok;
}

bool SavePlot(const std::string& file, const PlotSpec& spec, std::string* error) {
  return WritePng(file, RenderPlot(spec), error);
}

}  // namespace quadsag::viz
