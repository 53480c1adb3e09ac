// The video from a synthetic log: frame count and size, the detection box at the right pixels of
// the wrist half, a third-person half that shows the robot and follows its motion.
#include "quadsag/viz/video.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "test_log.hpp"

namespace quadsag::viz {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::SyntheticLog;
using testing::WriteSyntheticLog;

VideoOptions Options(const std::string& out) {
  VideoOptions o;
  o.out = out;
  o.robot = QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml";
  o.scenarios_dir = QUADSAG_SOURCE_DIR "/configs/scenarios";
  return o;
}

std::vector<cv::Mat> ReadVideo(const std::string& path, cv::Size* size) {
  cv::VideoCapture cap(path, cv::CAP_OPENCV_MJPEG);
  EXPECT_TRUE(cap.isOpened()) << path;
  size->width = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  size->height = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.read(f)) frames.push_back(f.clone());
  return frames;
}

bool Greenish(const cv::Vec3b& p) {
  return p[1] > 170 && p[1] > p[0] + 80 && p[1] > p[2] + 80;
}
bool Greyish(const cv::Vec3b& p) {
  return std::abs(p[0] - testing::kGrey) < 20 && std::abs(p[1] - testing::kGrey) < 20 &&
         std::abs(p[2] - testing::kGrey) < 20;
}

struct Fixture {
  std::string dir, log_path;
  RunLog log;
  void Make(const std::string& name, const SyntheticLog& spec, bool scenario_beside = true) {
    dir = FreshTempDir(name);
    log_path = dir + "/bus.lcmlog";
    std::string error;
    ASSERT_TRUE(WriteSyntheticLog(log_path, spec, &error)) << error;
    if (scenario_beside) std::ofstream(dir + "/scenario.yaml") << testing::SyntheticScenarioYaml();
    ASSERT_TRUE(LoadRunLog(log_path, &log, &error)) << error;
  }
  ~Fixture() {  // QUADSAG_VIZ_TEST_KEEP=1 keeps the log and the video to look at
    if (!dir.empty() && !std::getenv("QUADSAG_VIZ_TEST_KEEP")) fs::remove_all(dir);
  }
};

TEST(VideoTest, FramesSizeBoxAndThirdPersonView) {
  Fixture fx;
  ASSERT_NO_FATAL_FAILURE(fx.Make("video_full", SyntheticLog{}));
  VideoOptions o = Options(fx.dir + "/out/run.avi");
  VideoReport report;
  std::string error;
  ASSERT_TRUE(MakeVideo(fx.log, o, &report, &error)) << error;
  EXPECT_EQ(report.scenario, fx.dir + "/scenario.yaml");
  EXPECT_EQ(report.frames, 10);  // camera at 0 .. 0.9 s, 10 frames/s of sim time
  EXPECT_DOUBLE_EQ(report.start_s, 0.0);
  EXPECT_NEAR(report.end_s, 0.9, 1e-9);

  cv::Size size;
  const std::vector<cv::Mat> frames = ReadVideo(o.out, &size);
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_EQ(size, cv::Size(424 + 424, 240));
  EXPECT_EQ(frames[0].size(), size);

  // The target box (green, 2 px) on the edges of [100, 180] x [60, 140]; the grey image inside
  // and outside it.
  const cv::Mat& f = frames[4];
  using testing::kBoxXMax, testing::kBoxXMin, testing::kBoxYMax, testing::kBoxYMin;
  const int xm = static_cast<int>(kBoxXMin), xM = static_cast<int>(kBoxXMax);
  const int ym = static_cast<int>(kBoxYMin), yM = static_cast<int>(kBoxYMax);
  EXPECT_TRUE(Greenish(f.at<cv::Vec3b>(ym + 20, xm))) << f.at<cv::Vec3b>(ym + 20, xm);
  EXPECT_TRUE(Greenish(f.at<cv::Vec3b>(ym + 20, xM))) << f.at<cv::Vec3b>(ym + 20, xM);
  EXPECT_TRUE(Greenish(f.at<cv::Vec3b>(yM, xm + 20))) << f.at<cv::Vec3b>(yM, xm + 20);
  EXPECT_TRUE(Greenish(f.at<cv::Vec3b>(ym, xm + 20))) << f.at<cv::Vec3b>(ym, xm + 20);
  EXPECT_TRUE(Greyish(f.at<cv::Vec3b>(ym + 15, xm + 15))) << f.at<cv::Vec3b>(ym + 15, xm + 15);
  EXPECT_TRUE(Greyish(f.at<cv::Vec3b>(ym + 20, xm - 12))) << f.at<cv::Vec3b>(ym + 20, xm - 12);
  EXPECT_TRUE(Greyish(f.at<cv::Vec3b>(ym + 20, xM + 12))) << f.at<cv::Vec3b>(ym + 20, xM + 12);
  EXPECT_TRUE(Greyish(f.at<cv::Vec3b>(yM + 12, xm + 40))) << f.at<cv::Vec3b>(yM + 12, xm + 40);

  // The third-person half shows a scene (not one flat colour) and changes as the robot moves.
  const cv::Rect right(424, 0, 424, 240);
  cv::Scalar mean, stddev;
  cv::meanStdDev(frames[0](right), mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
  cv::Mat diff;
  cv::absdiff(frames[0](right), frames[9](right), diff);
  cv::Mat grey;
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 40), 300) << "third-person view does not follow the robot";
  // The wrist half of two frames of the same synthetic image differs only in the overlay.
  cv::absdiff(frames[0](cv::Rect(0, 60, 424, 120)), frames[9](cv::Rect(0, 60, 424, 120)), diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::countNonZero(grey > 40), 50);
}

TEST(VideoTest, RangeFpsScaledCameraAndBgrFrames) {
  Fixture fx;
  SyntheticLog spec;
  spec.camera_width = 212;  // drawn at twice the size beside a 424x240 view
  spec.camera_height = 120;
  spec.bgr = true;
  ASSERT_NO_FATAL_FAILURE(fx.Make("video_range", spec, /*scenario_beside=*/false));
  VideoOptions o = Options(fx.dir + "/run.avi");
  o.fps = 20;
  o.from_s = 0.2;
  o.to_s = 0.6;
  VideoReport report;
  std::string error;
  ASSERT_TRUE(MakeVideo(fx.log, o, &report, &error)) << error;
  EXPECT_EQ(report.frames, 9);     // 0.2, 0.25, ..., 0.6
  EXPECT_EQ(report.scenario, "");  // no scenario anywhere: robot only, and it says so
  bool warned = false;
  for (const auto& n : report.notes) warned |= n.find("robot only") != std::string::npos;
  EXPECT_TRUE(warned);
  cv::Size size;
  const auto frames = ReadVideo(o.out, &size);
  ASSERT_EQ(frames.size(), 9u);
  EXPECT_EQ(size, cv::Size(424 + 424, 240));
  // The box scaled by 2: left edge at u = 200.
  EXPECT_TRUE(Greenish(frames[0].at<cv::Vec3b>(160, 200))) << frames[0].at<cv::Vec3b>(160, 200);
  EXPECT_TRUE(Greyish(frames[0].at<cv::Vec3b>(160, 230))) << frames[0].at<cv::Vec3b>(160, 230);
}

TEST(VideoTest, NoCameraFramesIsAClearError) {
  Fixture fx;
  SyntheticLog spec;
  spec.camera = false;
  ASSERT_NO_FATAL_FAILURE(fx.Make("video_nocamera", spec));
  VideoReport report;
  std::string error;
  EXPECT_FALSE(MakeVideo(fx.log, Options(fx.dir + "/run.avi"), &report, &error));
  EXPECT_NE(error.find("no CAMERA frames"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(fx.dir + "/run.avi"));
}

TEST(VideoTest, UndecodableCameraEventsAreNamedAsSuch) {
  const std::string dir = FreshTempDir("video_badcamera");
  const std::string path = dir + "/bus.lcmlog";
  {
    lcm::LogFile file(path, "w");
    uint8_t junk[64] = {9, 9, 9};
    lcm::LogEvent e;
    e.timestamp = 0;
    e.channel = "CAMERA";
    e.datalen = sizeof junk;
    e.data = junk;
    ASSERT_EQ(file.writeEvent(&e), 0);
  }
  RunLog log;
  std::string error;
  ASSERT_TRUE(LoadRunLog(path, &log, &error)) << error;
  VideoReport report;
  EXPECT_FALSE(MakeVideo(log, Options(dir + "/run.avi"), &report, &error));
  EXPECT_NE(error.find("none of the 1 CAMERA events"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(VideoTest, BadScenarioRangeAndOutputAreErrors) {
  Fixture fx;
  ASSERT_NO_FATAL_FAILURE(fx.Make("video_bad", SyntheticLog{}));
  VideoReport report;
  std::string error;
  VideoOptions o = Options(fx.dir + "/run.avi");
  o.scenario = fx.dir + "/missing.yaml";
  EXPECT_FALSE(MakeVideo(fx.log, o, &report, &error));
  EXPECT_NE(error.find("scenario"), std::string::npos) << error;

  o = Options(fx.dir + "/run.avi");
  o.from_s = 5.0;  // after the last frame
  EXPECT_FALSE(MakeVideo(fx.log, o, &report, &error));
  EXPECT_NE(error.find("holds no camera frames"), std::string::npos) << error;

  o = Options("/proc/quadsag_viz_cannot_write_here/run.avi");
  EXPECT_FALSE(MakeVideo(fx.log, o, &report, &error));
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
}

TEST(VideoTest, ScenarioResolution) {
  const std::string dir = FreshTempDir("video_resolve");
  const std::string scenarios = QUADSAG_SOURCE_DIR "/configs/scenarios";
  std::string note;
  EXPECT_EQ(ResolveScenario("bottle_ground", dir + "/bus.lcmlog", "", scenarios, &note),
            scenarios + "/bottle_ground.yaml");
  EXPECT_EQ(ResolveScenario("", dir + "/bus.lcmlog", "bottle_ground", scenarios, &note),
            scenarios + "/bottle_ground.yaml");
  EXPECT_NE(note.find("named by SIM_TRUTH"), std::string::npos) << note;
  std::ofstream(dir + "/scenario.yaml") << "x";
  EXPECT_EQ(ResolveScenario("", dir + "/bus.lcmlog", "bottle_ground", scenarios, &note),
            dir + "/scenario.yaml");
  EXPECT_EQ(ResolveScenario("", "/nonexistent/bus.lcmlog", "", scenarios, &note), "");
  EXPECT_NE(note.find("WARNING"), std::string::npos) << note;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadsag::viz
