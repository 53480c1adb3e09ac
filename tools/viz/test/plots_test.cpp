// The run's figures from a synthetic log: every PNG, its size and that it shows data.
#include "quadsag/viz/plots.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "test_log.hpp"

namespace quadsag::viz {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::SyntheticLog;
using testing::WriteSyntheticLog;

// Strongly coloured pixels inside the image, away from the margins (where the axes' labels are).
int ColouredPixels(const cv::Mat& img) {
  int n = 0;
  for (int v = 40; v < img.rows - 55; ++v)
    for (int u = 110; u < img.cols - 25; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi - lo > 80) ++n;
    }
  return n;
}

RunLog Load(const std::string& path, const SyntheticLog& spec) {
  std::string error;
  EXPECT_TRUE(WriteSyntheticLog(path, spec, &error)) << error;
  RunLog log;
  EXPECT_TRUE(LoadRunLog(path, &log, &error)) << error;
  return log;
}

TEST(PlotsTest, EveryFigureOfAFullRun) {
  const std::string dir = FreshTempDir("plots_full");
  const RunLog log = Load(dir + "/bus.lcmlog", SyntheticLog{});
  PlotsReport report;
  std::string error;
  ASSERT_TRUE(MakePlots(log, PlotsOptions{dir + "/plots"}, &report, &error)) << error;
  EXPECT_TRUE(report.notes.empty());
  const std::vector<std::pair<std::string, int>> expected{{"phases.png", 110 + 40 * 5},
                                                          {"image_error.png", 400 + 320},
                                                          {"arm_base_frame.png", 560 + 360},
                                                          {"arm_world.png", 560 + 360},
                                                          {"base_xy.png", 620},
                                                          {"target_lift.png", 400}};
  ASSERT_EQ(report.files.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto& [name, height] = expected[i];
    EXPECT_EQ(report.files[i], dir + "/plots/" + name);
    const cv::Mat img = cv::imread(report.files[i]);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.cols, 900) << name;
    EXPECT_EQ(img.rows, height) << name;
    EXPECT_GT(ColouredPixels(img), 400) << name;
  }
  fs::remove_all(dir);
}

TEST(PlotsTest, MissingChannelsSkipTheirFiguresOnly) {
  const std::string dir = FreshTempDir("plots_partial");
  SyntheticLog spec;
  spec.camera = false;  // plots never need the camera
  spec.arm = false;
  spec.phases = false;
  const RunLog log = Load(dir + "/bus.lcmlog", spec);
  PlotsReport report;
  std::string error;
  ASSERT_TRUE(MakePlots(log, PlotsOptions{dir}, &report, &error)) << error;
  ASSERT_EQ(report.files.size(), 2u);
  EXPECT_EQ(report.files[0], dir + "/base_xy.png");
  EXPECT_EQ(report.files[1], dir + "/target_lift.png");
  ASSERT_EQ(report.notes.size(), 4u);
  EXPECT_EQ(report.notes[0], "skipped phases.png: no BT_STATUS");
  EXPECT_EQ(report.notes[1], "skipped image_error.png: no ARM_STATUS");
  EXPECT_FALSE(fs::exists(dir + "/phases.png"));
  fs::remove_all(dir);
}

TEST(PlotsTest, LogWithNothingToPlotIsAnError) {
  const std::string dir = FreshTempDir("plots_none");
  SyntheticLog spec;
  spec.arm = spec.phases = spec.robot = spec.truth = false;  // camera and detections only
  const RunLog log = Load(dir + "/bus.lcmlog", spec);
  PlotsReport report;
  std::string error;
  EXPECT_FALSE(MakePlots(log, PlotsOptions{dir}, &report, &error));
  EXPECT_NE(error.find("nothing to plot"), std::string::npos) << error;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadsag::viz
