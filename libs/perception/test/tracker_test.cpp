#include "quadsag/perception/tracker.hpp"

#include <gtest/gtest.h>

#include "quadsag/perception/color_detector.hpp"
#include "synthetic.hpp"

namespace quadsag::perception {
namespace {

Detection Make(const std::string& name, double u, double v, float confidence) {
  Detection d;
  d.class_name = name;
  d.confidence = confidence;
  d.center_u = u, d.center_v = v;
  d.x_min = u - 10, d.x_max = u + 10, d.y_min = v - 10, d.y_max = v + 10;
  return d;
}

TrackerConfig Config(double gate = 50, int lost_after = 3) {
  TrackerConfig c;
  c.gate_px = gate;
  c.lost_after_frames = lost_after;
  return c;
}

TEST(TargetTrackerTest, StartsOnTheMostConfidentOfTheRequestedClass) {
  TargetTracker tracker(Config(), "bottle");
  const auto r = tracker.Update(
      {Make("box", 10, 10, 0.99f), Make("bottle", 100, 100, 0.4f), Make("bottle", 300, 50, 0.7f)});
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.index, 2);
  EXPECT_EQ(r.track_id, 1);
  EXPECT_EQ(r.frames_since_seen, 0);
}

TEST(TargetTrackerTest, AmongEquallyConfidentOnesStartsOnTheLargest) {
  TargetTracker tracker(Config(), "bottle");
  Detection near = Make("bottle", 300, 150, 1.0f);
  near.x_min -= 15, near.x_max += 15, near.y_min -= 30, near.y_max += 30;  // nearer: larger box
  const auto r = tracker.Update({Make("bottle", 100, 100, 1.0f), near});
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.index, 1);
}

TEST(TargetTrackerTest, MovesToAMuchLargerBoxOfTheClass) {
  TargetTracker tracker(Config(), "bottle");
  const auto first = tracker.Update({Make("bottle", 100, 100, 1.0f)});  // 20x20 px, far away
  ASSERT_TRUE(first.seen);
  Detection near = Make("bottle", 300, 200, 1.0f);
  near.x_min -= 20, near.x_max += 20, near.y_min -= 20, near.y_max += 20;  // 60x60: 9x the area
  const auto r = tracker.Update({Make("bottle", 102, 100, 1.0f), near});
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.index, 1);
  EXPECT_NE(r.track_id, first.track_id);
  // Only twice as large: the track stays.
  TargetTracker steady(Config(), "bottle");
  steady.Update({Make("bottle", 100, 100, 1.0f)});
  Detection bigger = Make("bottle", 300, 200, 1.0f);
  bigger.x_min -= 4, bigger.x_max += 4, bigger.y_min -= 4, bigger.y_max += 4;  // 28x28
  EXPECT_EQ(steady.Update({Make("bottle", 101, 100, 1.0f), bigger}).index, 0);
}

TEST(TargetTrackerTest, NothingOfTheClassMeansNoTrack) {
  TargetTracker tracker(Config(), "bottle");
  const auto r = tracker.Update({Make("box", 10, 10, 0.99f)});
  EXPECT_FALSE(r.seen);
  EXPECT_FALSE(r.tracking);
  EXPECT_EQ(r.track_id, -1);
}

TEST(TargetTrackerTest, KeepsItsTargetWhenAMoreConfidentOneAppearsFarther) {
  TargetTracker tracker(Config(), "bottle");
  ASSERT_TRUE(tracker.Update({Make("bottle", 100, 100, 0.5f)}).seen);
  const auto r = tracker.Update({Make("bottle", 300, 100, 0.95f), Make("bottle", 108, 104, 0.5f)});
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.index, 1);
  EXPECT_EQ(r.track_id, 1);
}

TEST(TargetTrackerTest, FollowsTheNearestWithinTheGate) {
  TargetTracker tracker(Config(50), "bottle");
  tracker.Update({Make("bottle", 100, 100, 0.5f)});
  // Both inside the gate: the nearer wins, whatever the confidence.
  auto r = tracker.Update({Make("bottle", 140, 100, 0.9f), Make("bottle", 90, 95, 0.3f)});
  EXPECT_EQ(r.index, 1);
  // The track moves with the object: 40 px per frame stays within a 50 px gate.
  for (int i = 1; i <= 5; ++i) {
    r = tracker.Update({Make("bottle", 90 + 40 * i, 95, 0.5f)});
    ASSERT_TRUE(r.seen) << i;
    EXPECT_EQ(r.track_id, 1);
  }
}

TEST(TargetTrackerTest, LostAfterNFramesThenANewTrack) {
  TargetTracker tracker(Config(50, 3), "bottle");
  tracker.Update({Make("bottle", 100, 100, 0.5f)});
  // A same-class object outside the gate does not continue the track.
  const std::vector<Detection> far = {Make("bottle", 300, 200, 0.9f)};
  auto r = tracker.Update(far);
  EXPECT_FALSE(r.seen);
  EXPECT_TRUE(r.tracking);
  EXPECT_EQ(r.track_id, 1);
  EXPECT_EQ(r.frames_since_seen, 1);
  r = tracker.Update({});
  EXPECT_TRUE(r.tracking);
  EXPECT_EQ(r.frames_since_seen, 2);
  r = tracker.Update({});
  EXPECT_FALSE(r.tracking);
  EXPECT_TRUE(r.lost_this_frame);
  EXPECT_EQ(r.track_id, 1);
  EXPECT_EQ(r.frames_since_seen, 3);
  r = tracker.Update({});
  EXPECT_EQ(r.track_id, -1);
  r = tracker.Update(far);
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.track_id, 2);
}

TEST(TargetTrackerTest, ReacquiresInTheFrameItIsLost) {
  TargetTracker tracker(Config(50, 1), "bottle");
  tracker.Update({Make("bottle", 100, 100, 0.5f)});
  const auto r = tracker.Update({Make("bottle", 300, 200, 0.9f)});
  EXPECT_TRUE(r.lost_this_frame);
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.track_id, 2);
}

TEST(TargetTrackerTest, SwitchingClassStartsANewTrack) {
  TargetTracker tracker(Config(), "bottle");
  const std::vector<Detection> both = {Make("bottle", 100, 100, 0.5f), Make("box", 105, 100, 0.5f)};
  EXPECT_EQ(tracker.Update(both).index, 0);
  tracker.SetTargetClass("box");
  const auto r = tracker.Update(both);
  EXPECT_EQ(r.index, 1);
  EXPECT_EQ(r.track_id, 2);
}

// Through the colour detector: a second red object of about the same size elsewhere does not
// steal the track; one many times larger (a nearer object of the class) does.
TEST(TargetTrackerTest, WithTheColourDetectorOnSyntheticFrames) {
  std::string error;
  auto detector = ColorDetector::Create(testing::ProjectConfig().color, &error);
  ASSERT_NE(detector, nullptr) << error;
  TargetTracker tracker(Config(60, 3), "bottle");
  std::vector<Detection> detections;
  cv::Mat frame1 = testing::Background();
  testing::DrawRect(&frame1, 60, 100, 80, 130, testing::kRed);
  ASSERT_TRUE(detector->Detect({frame1.data, frame1.cols, frame1.rows}, &detections, &error));
  const auto r1 = tracker.Update(detections);
  ASSERT_TRUE(r1.seen);

  cv::Mat frame2 = testing::Background();
  testing::DrawRect(&frame2, 66, 102, 86, 132, testing::kRed);
  testing::DrawRect(&frame2, 250, 40, 275, 75, testing::kRed);  // about the same size
  ASSERT_TRUE(detector->Detect({frame2.data, frame2.cols, frame2.rows}, &detections, &error));
  ASSERT_EQ(detections.size(), 2u);
  const auto r2 = tracker.Update(detections);
  ASSERT_TRUE(r2.seen);
  EXPECT_EQ(r2.track_id, r1.track_id);
  EXPECT_NEAR(detections[r2.index].x_min, 66, 2);

  cv::Mat frame3 = testing::Background();
  testing::DrawRect(&frame3, 68, 102, 88, 132, testing::kRed);
  testing::DrawRect(&frame3, 250, 40, 330, 200, testing::kRed);  // 20 times the area
  ASSERT_TRUE(detector->Detect({frame3.data, frame3.cols, frame3.rows}, &detections, &error));
  ASSERT_EQ(detections.size(), 2u);
  const auto r3 = tracker.Update(detections);
  ASSERT_TRUE(r3.seen);
  EXPECT_NE(r3.track_id, r1.track_id);
  EXPECT_NEAR(detections[r3.index].x_min, 250, 2);
}

}  // namespace
}  // namespace quadsag::perception
