// Reading run logs: every channel the viewer needs, and clear errors for bad files.
#include "quadsag/viz/run_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>

#include "test_log.hpp"

namespace quadsag::viz {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::SyntheticLog;
using testing::WriteSyntheticLog;

TEST(RunLogTest, ReadsEveryChannelOfASyntheticRun) {
  const std::string dir = FreshTempDir("reads");
  const std::string path = dir + "/bus.lcmlog";
  std::string error;
  ASSERT_TRUE(WriteSyntheticLog(path, SyntheticLog{}, &error)) << error;
  RunLog log;
  ASSERT_TRUE(LoadRunLog(path, &log, &error)) << error;
  EXPECT_EQ(log.robot.size(), 1000u);
  EXPECT_EQ(log.camera.size(), 10u);
  EXPECT_EQ(log.detections.size(), 10u);
  EXPECT_EQ(log.phases.size(), 2u);
  EXPECT_EQ(log.arm.size(), 100u);
  EXPECT_EQ(log.truth.size(), 100u);
  EXPECT_FALSE(log.truncated);
  EXPECT_EQ(log.Warnings(), "");
  EXPECT_EQ(log.scenario_name, "synthetic");
  EXPECT_EQ(log.FirstUtime(), 0);
  EXPECT_EQ(log.LastUtime(), 999000);
  EXPECT_EQ(log.phases[1].phase, "approach");
  EXPECT_TRUE(log.detections[3].target_seen);
  EXPECT_DOUBLE_EQ(log.detections[3].target_box.x_min, testing::kBoxXMin);
  EXPECT_DOUBLE_EQ(log.detections[3].target_box.y_max, testing::kBoxYMax);
  EXPECT_EQ(log.truth[0].TargetIndex(), 0);
  EXPECT_NEAR(log.robot[500].p_WB.x(), 0.1, 1e-12);

  // Random access to one camera frame.
  CameraFrameReader reader;
  ASSERT_TRUE(reader.Open(path, &error)) << error;
  camera_frame_t frame;
  ASSERT_TRUE(reader.Read(log.camera[7], &frame, &error)) << error;
  EXPECT_EQ(frame.frame_id, 7);
  EXPECT_EQ(frame.color_intrinsics.width, 424);
  EXPECT_EQ(frame.color[0], testing::kGrey);
  ASSERT_TRUE(reader.Read(log.camera[2], &frame, &error)) << error;  // backwards too
  EXPECT_EQ(frame.frame_id, 2);
  fs::remove_all(dir);
}

TEST(RunLogTest, MissingEmptyAndForeignFilesAreClearErrors) {
  const std::string dir = FreshTempDir("errors");
  RunLog log;
  std::string error;
  EXPECT_FALSE(LoadRunLog(dir + "/nope.lcmlog", &log, &error));
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;

  EXPECT_FALSE(LoadRunLog(dir, &log, &error));
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;

  std::ofstream(dir + "/empty.lcmlog").close();
  EXPECT_FALSE(LoadRunLog(dir + "/empty.lcmlog", &log, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;

  std::ofstream(dir + "/text.lcmlog") << "name: not a log\n";
  EXPECT_FALSE(LoadRunLog(dir + "/text.lcmlog", &log, &error));
  EXPECT_NE(error.find("not an LCM log"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(RunLogTest, TruncatedLogIsReadUpToTheCut) {
  const std::string dir = FreshTempDir("truncated");
  const std::string path = dir + "/bus.lcmlog";
  std::string error;
  ASSERT_TRUE(WriteSyntheticLog(path, SyntheticLog{}, &error)) << error;
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 100000);  // cuts into the last camera frame
  RunLog log;
  ASSERT_TRUE(LoadRunLog(path, &log, &error)) << error;
  EXPECT_TRUE(log.truncated);
  EXPECT_LT(log.truncated_at, static_cast<int64_t>(size - 100000));
  EXPECT_NE(log.Warnings().find("ends inside an event"), std::string::npos);
  EXPECT_EQ(log.camera.size(), 9u);
  EXPECT_GT(log.robot.size(), 800u);

  fs::resize_file(path, 10);  // not even one event
  EXPECT_FALSE(LoadRunLog(path, &log, &error));
  EXPECT_NE(error.find("no complete LCM event"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(RunLogTest, UndecodableEventsAreCountedAndSkipped) {
  const std::string dir = FreshTempDir("undecodable");
  const std::string path = dir + "/bus.lcmlog";
  {
    lcm::LogFile file(path, "w");
    uint8_t junk[16] = {1, 2, 3};
    lcm::LogEvent e;
    e.timestamp = 0;
    e.channel = "ARM_STATUS";  // wrong fingerprint and far too short
    e.datalen = sizeof junk;
    e.data = junk;
    ASSERT_EQ(file.writeEvent(&e), 0);
    e.channel = "SOMETHING_ELSE";
    ASSERT_EQ(file.writeEvent(&e), 0);
  }
  RunLog log;
  std::string error;
  ASSERT_TRUE(LoadRunLog(path, &log, &error)) << error;
  EXPECT_EQ(log.events, 2);
  EXPECT_TRUE(log.arm.empty());
  EXPECT_EQ(log.channels["ARM_STATUS"].decode_errors, 1);
  EXPECT_EQ(log.channels["SOMETHING_ELSE"].events, 1);
  EXPECT_NE(log.Warnings().find("1 of 1 events on ARM_STATUS did not decode"), std::string::npos)
      << log.Warnings();
  fs::remove_all(dir);
}

TEST(RunLogTest, NearestAndLatestLookups) {
  struct S {
    int64_t utime;
  };
  const std::vector<S> v{{0}, {10}, {20}, {30}};
  EXPECT_EQ(NearestIndex(v, -5), 0);
  EXPECT_EQ(NearestIndex(v, 4), 0);
  EXPECT_EQ(NearestIndex(v, 6), 1);
  EXPECT_EQ(NearestIndex(v, 15), 1);  // a tie goes to the earlier sample
  EXPECT_EQ(NearestIndex(v, 99), 3);
  EXPECT_EQ(NearestIndex(std::vector<S>{}, 5), -1);
  EXPECT_EQ(LatestIndexAtOrBefore(v, -1), -1);
  EXPECT_EQ(LatestIndexAtOrBefore(v, 10), 1);
  EXPECT_EQ(LatestIndexAtOrBefore(v, 29), 2);
  EXPECT_EQ(LatestIndexAtOrBefore(v, 31), 3);
}

}  // namespace
}  // namespace quadsag::viz
