// The plot module: ticks, and that the data land at the right pixels.
#include "quadsag/viz/plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "test_log.hpp"

namespace quadsag::viz {
namespace {

TEST(PlotTest, NiceTicksAreRoundAndCoverTheRange) {
  const auto t = NiceTicks(0.0, 10.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[1], 2.0);
  EXPECT_DOUBLE_EQ(t.back(), 10.0);
  const auto u = NiceTicks(-0.13, 0.42, 5);  // step 0.11 -> 0.1
  ASSERT_EQ(u.size(), 6u);
  EXPECT_NEAR(u.front(), -0.1, 1e-12);
  EXPECT_NEAR(u[1] - u[0], 0.1, 1e-12);
  EXPECT_NEAR(u.back(), 0.4, 1e-12);
  const auto w = NiceTicks(0.06, 0.94, 4);  // 0.22 -> 0.2, not 0.5
  ASSERT_EQ(w.size(), 4u);
  EXPECT_NEAR(w.front(), 0.2, 1e-12);
  EXPECT_NEAR(w.back(), 0.8, 1e-12);
  EXPECT_TRUE(NiceTicks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(NiceTicks(0.0, NAN, 5).empty());
  EXPECT_EQ(FormatTick(0.5, 0.1), "0.5");
  EXPECT_EQ(FormatTick(20, 5), "20");
  EXPECT_EQ(FormatTick(0.025, 0.005), "0.025");
}

int CountColour(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c, int tolerance) {
  int n = 0;
  for (int v = r.y; v < r.y + r.height; ++v)
    for (int u = r.x; u < r.x + r.width; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      if (std::abs(p[0] - c[0]) <= tolerance && std::abs(p[1] - c[1]) <= tolerance &&
          std::abs(p[2] - c[2]) <= tolerance)
        ++n;
    }
  return n;
}

TEST(PlotTest, SeriesBandsAndMarkersLandWhereTheLayoutSays) {
  PlotSpec s;
  s.title = "test";
  s.width = 600;
  s.height = 400;
  s.x_range = std::make_pair(0.0, 10.0);
  s.y_range = std::make_pair(0.0, 10.0);
  const cv::Scalar red(0, 0, 255), blue(255, 0, 0);
  s.series.push_back({"diagonal", red, {{0, 0}, {10, 10}}, 1});
  s.bands.push_back({6, 8, 1, 3, blue});
  PlotLayout layout;
  const cv::Mat img = RenderPlot(s, &layout);
  ASSERT_EQ(img.cols, 600);
  ASSERT_EQ(img.rows, 400);
  EXPECT_GT(layout.area.width, 400);
  // The diagonal passes through (5, 5).
  const cv::Point mid = layout.ToPixel({5, 5});
  EXPECT_GT(CountColour(img, cv::Rect(mid.x - 2, mid.y - 2, 5, 5), red, 80), 0);
  // Nothing red far off the diagonal (below it, right of the band's data).
  const cv::Point off = layout.ToPixel({4, 1});
  EXPECT_EQ(CountColour(img, cv::Rect(off.x - 3, off.y - 3, 7, 7), red, 80), 0);
  // The band fills (7, 2) and not (7, 5).
  const cv::Point in = layout.ToPixel({7, 2}), out = layout.ToPixel({7, 5});
  EXPECT_EQ(CountColour(img, cv::Rect(in.x - 2, in.y - 2, 5, 5), blue, 5), 25);
  EXPECT_EQ(CountColour(img, cv::Rect(out.x - 2, out.y - 2, 5, 5), blue, 5), 0);
}

TEST(PlotTest, GapsBreakTheLineAndEqualAxesKeepTheScale) {
  PlotSpec s;
  s.width = 500;
  s.height = 300;
  s.equal_axes = true;
  const double nan = std::nan("");
  const cv::Scalar green(0, 200, 0);
  s.series.push_back({"", green, {{0, 0}, {1, 0}, {nan, nan}, {3, 0}, {4, 0}}, 1});
  s.markers.push_back({{2, 1}, {0, 0, 0}, ""});
  PlotLayout layout;
  const cv::Mat img = RenderPlot(s, &layout);
  const double mx = (layout.x1 - layout.x0) / layout.area.width;
  const double my = (layout.y1 - layout.y0) / layout.area.height;
  EXPECT_NEAR(mx, my, 1e-9);
  const cv::Point a = layout.ToPixel({0.5, 0}), gap = layout.ToPixel({2, 0});
  EXPECT_GT(CountColour(img, cv::Rect(a.x - 1, a.y - 1, 3, 3), green, 60), 0);
  EXPECT_EQ(CountColour(img, cv::Rect(gap.x - 1, gap.y - 1, 3, 3), green, 60), 0);
}

TEST(PlotTest, SavePlotWritesAPngAndReportsAnUnwritablePath) {
  const std::string dir = testing::FreshTempDir("save_plot");
  PlotSpec s;
  s.series.push_back({"a", {0, 0, 0}, {{0, 0}, {1, 1}}});
  std::string error;
  ASSERT_TRUE(SavePlot(dir + "/a.png", s, &error)) << error;
  const cv::Mat back = cv::imread(dir + "/a.png");
  EXPECT_EQ(back.cols, s.width);
  EXPECT_EQ(back.rows, s.height);
  EXPECT_FALSE(SavePlot(dir + "/no/such/folder/a.png", s, &error));
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace quadsag::viz
