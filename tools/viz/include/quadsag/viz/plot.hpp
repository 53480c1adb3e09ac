#pragma once
// Line plots into PNG with OpenCV drawing: axes with round-number ticks and labels, a title,
// axis labels, a legend (with each series' min/max), filled bands (e.g. a phase timeline),
// shaded x spans (phases behind a time series), arrows (headings) and point markers.
// Plain data in, an image out; no state.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace quadsag::viz {

// A polyline in data coordinates; a non-finite point breaks the line (a gap in the data).
struct Series {
  std::string name;           // legend text; empty: not in the legend
  cv::Scalar color{0, 0, 0};  // BGR
  std::vector<cv::Point2d> points;
  int thickness = 2;
  bool markers = false;  // a dot at every point instead of lines
};

// A filled rectangle in data coordinates.
struct Band {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  cv::Scalar color{200, 200, 200};
};

// A shaded stripe over the whole plot height from x0 to x1, labelled at the top if it fits.
struct Span {
  double x0 = 0, x1 = 0;
  cv::Scalar color{235, 235, 235};
  std::string label;
};

struct Arrow {
  cv::Point2d from, to;  // data coordinates
  cv::Scalar color{0, 0, 0};
};

// A labelled point (start/end of a trajectory, an object).
struct Marker {
  cv::Point2d at;
  cv::Scalar color{0, 0, 0};
  std::string label;
};

struct Tick {
  double value = 0;
  std::string label;
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 900;
  int height = 520;
  bool equal_axes = false;                           // same metres per pixel on x and y (top views)
  std::optional<std::pair<double, double>> x_range;  // instead of the data's range
  std::optional<std::pair<double, double>> y_range;
  std::vector<Tick> y_ticks;  // categorical y axis (e.g. phase names) instead of numbers
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<Span> spans;
  std::vector<Arrow> arrows;
  std::vector<Marker> markers;
  bool legend_min_max = true;  // append "[min .. max]" of y to each legend entry
};

// Where the data went: the plot area in pixels and the data range it shows.
struct PlotLayout {
  cv::Rect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  cv::Point ToPixel(const cv::Point2d& p) const;
};

// Renders the plot (8-bit BGR, spec.width x spec.height, white background).
cv::Mat RenderPlot(const PlotSpec& spec, PlotLayout* layout = nullptr);
// Stacks images of equal width top to bottom (several panels in one PNG).
cv::Mat StackVertically(const std::vector<cv::Mat>& panels);
// Writes a PNG; false with *error set when it cannot be written.
bool WritePng(const std::string& file, const cv::Mat& image, std::string* error);
// Convenience: RenderPlot + WritePng.
bool SavePlot(const std::string& file, const PlotSpec& spec, std::string* error);

// About `count` round tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int count);
// Tick label with as many decimals as the tick step needs.
std::string FormatTick(double value, double step);

}  // namespace quadsag::viz
