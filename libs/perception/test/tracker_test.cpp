#include "quadsag/perception/tracker.hpp"

#include <gtest/gtest.h>

#include "quadsag/perception/color_detector.hpp"
#include "quadsag/perception/pipeline.hpp"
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

// Item 7 of issue 16: with depth, the nearest object of the class in 3D is the target.
Detection Sized(const std::string& name, double u, double v, double half, float confidence) {
  Detection d = Make(name, u, v, confidence);
  d.x_min = u - half, d.x_max = u + half, d.y_min = v - 2 * half, d.y_max = v + 2 * half;
  return d;
}

TEST(TargetTrackerTest, StartsOnTheNearestInRangeNotTheLargestOrMostConfident) {
  TargetTracker tracker(Config(), "bottle");
  // A big, confident far bottle (3.1 m), a small near one (1.6 m) with a less confident box and a
  // box nearer still (another class does not count).
  const std::vector<Detection> d = {Sized("bottle", 100, 100, 30, 1.0f),
                                    Sized("bottle", 300, 120, 8, 0.6f),
                                    Sized("box", 200, 200, 10, 1.0f)};
  const std::vector<double> ranges = {3.1, 1.6, 0.9};
  const auto r = tracker.Update(d, ranges);
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.index, 1);
  EXPECT_DOUBLE_EQ(r.range, 1.6);
  // One without a range does not beat one with a range.
  TargetTracker other(Config(), "bottle");
  EXPECT_EQ(other.Update(d, std::vector<double>{3.1, -1, -1}).index, 0);
}

TEST(TargetTrackerTest, AFartherOneSeenFirstGivesWayToTheNearerOneAndTheNearerOneIsKept) {
  TargetTracker tracker(Config(50, 3), "bottle");
  // Only the far one (2.9 m) in view: it is the track for now.
  const auto first = tracker.Update({Sized("bottle", 200, 60, 10, 1.0f)}, std::vector<double>{2.9});
  ASSERT_TRUE(first.seen);
  // The near one (1.7 m) comes into view below it, smaller and less confident than the far one:
  // the track moves to it at once, with a new id.
  const auto moved =
      tracker.Update({Sized("bottle", 202, 60, 14, 1.0f), Sized("bottle", 210, 200, 9, 0.7f)},
                     std::vector<double>{2.85, 1.7});
  ASSERT_TRUE(moved.seen);
  EXPECT_EQ(moved.index, 1);
  EXPECT_NE(moved.track_id, first.track_id);
  // Kept while the far one grows 9-fold in area and becomes more confident.
  for (int i = 0; i < 10; ++i) {
    const auto r =
        tracker.Update({Sized("bottle", 204, 60, 30, 1.0f), Sized("bottle", 212 + i, 200, 9, 0.7f)},
                       std::vector<double>{2.8, 1.7 - 0.02 * i});
    ASSERT_TRUE(r.seen) << i;
    EXPECT_EQ(r.index, 1) << i;
    EXPECT_EQ(r.track_id, moved.track_id) << i;
  }
  // The near one out of view for two frames (fewer than lost_after_frames): the far one alone
  // does not take the track.
  for (int i = 0; i < 2; ++i) {
    const auto r = tracker.Update({Sized("bottle", 204, 60, 30, 1.0f)}, std::vector<double>{2.8});
    EXPECT_FALSE(r.seen) << i;
    EXPECT_EQ(r.track_id, moved.track_id) << i;
  }
  // Back in view: the same track.
  const auto back =
      tracker.Update({Sized("bottle", 204, 60, 30, 1.0f), Sized("bottle", 225, 200, 9, 0.7f)},
                     std::vector<double>{2.8, 1.5});
  EXPECT_EQ(back.index, 1);
  EXPECT_EQ(back.track_id, moved.track_id);
}

TEST(TargetTrackerTest, NearerByLessThanTheMarginDoesNotTakeTheTrack) {
  TrackerConfig c = Config(50, 3);
  c.nearer_margin = 0.15;
  TargetTracker tracker(c, "bottle");
  ASSERT_TRUE(tracker.Update({Sized("bottle", 100, 100, 10, 1.0f)}, std::vector<double>{2.0}).seen);
  // 0.10 m nearer: the same object seen twice (a split blob) or noise; the track stays.
  auto r =
      tracker.Update({Sized("bottle", 101, 100, 10, 1.0f), Sized("bottle", 300, 100, 10, 1.0f)},
                     std::vector<double>{2.0, 1.9});
  EXPECT_EQ(r.index, 0);
  EXPECT_EQ(r.track_id, 1);
  // 0.30 m nearer: it takes the track.
  r = tracker.Update({Sized("bottle", 102, 100, 10, 1.0f), Sized("bottle", 300, 100, 10, 1.0f)},
                     std::vector<double>{2.0, 1.7});
  EXPECT_EQ(r.index, 1);
  EXPECT_EQ(r.track_id, 2);
}

// The camera turns 150 px between two frames (the near look, a fast servo): the object's world
// position from depth, 2 cm from where it was, continues the track; another object 0.5 m away does
// not, and without positions the track is not seen until it is lost.
TEST(TargetTrackerTest, AWorldPositionNearTheTrackContinuesItOutsideTheImageGate) {
  TrackerConfig c = Config(60, 3);
  c.gate_m = 0.15;
  TargetTracker tracker(c, "ball");
  const Eigen::Vector3d p(1.0, 0.3, 0.03);
  const std::vector<Eigen::Vector3d> first_p = {p};
  const auto first =
      tracker.Update({Sized("ball", 200, 220, 8, 1.0f)}, std::vector<double>{1.0}, first_p);
  ASSERT_TRUE(first.seen);
  const std::vector<Eigen::Vector3d> moved = {p + Eigen::Vector3d(0.02, 0, 0)};
  auto r = tracker.Update({Sized("ball", 200, 70, 8, 1.0f)}, std::vector<double>{1.0}, moved);
  ASSERT_TRUE(r.seen);
  EXPECT_EQ(r.track_id, first.track_id);
  EXPECT_EQ(r.frames_since_seen, 0);
  // Another ball, 0.5 m from the track's last position and out of the image gate: not the track.
  const std::vector<Eigen::Vector3d> other = {p + Eigen::Vector3d(0.5, 0, 0)};
  r = tracker.Update({Sized("ball", 380, 200, 8, 1.0f)}, std::vector<double>{1.0}, other);
  EXPECT_FALSE(r.seen);
  EXPECT_EQ(r.track_id, first.track_id);
  // Image rules only: the jump is not the track.
  TargetTracker image_only(c, "ball");
  image_only.Update({Sized("ball", 200, 220, 8, 1.0f)}, std::vector<double>{1.0});
  EXPECT_FALSE(image_only.Update({Sized("ball", 200, 70, 8, 1.0f)}, std::vector<double>{1.0}).seen);
}

// The whole detector step on a synthetic RGBD frame: two red bottles, the farther one (3.0 m)
// larger in the image and seen alone first; ranges come from depth through the camera's pose in
// the base frame, and the near one (1.4 m) is chosen as soon as it is in the frame.
TEST(PipelineTest, ChoosesTheNearerOfTwoSameClassObjectsFromDepth) {
  std::string error;
  auto pipeline = DetectionPipeline::Create(testing::ProjectConfig(), &error);
  ASSERT_NE(pipeline, nullptr) << error;
  const PinholeIntrinsics k{424, 240, 314.625, 314.625, 212.26, 120.86};
  auto frame = [&](bool with_near, cv::Mat* rgb, std::vector<uint8_t>* depth) {
    *rgb = testing::Background();
    depth->assign(static_cast<std::size_t>(k.width) * k.height * 2, 0);
    auto fill = [&](int x0, int y0, int x1, int y1, uint16_t mm) {
      testing::DrawRect(rgb, x0, y0, x1, y1, testing::kRed);
      for (int v = y0; v <= y1; ++v)
        for (int u = x0; u <= x1; ++u) {
          const std::size_t i = 2 * (static_cast<std::size_t>(v) * k.width + u);
          (*depth)[i] = static_cast<uint8_t>(mm & 0xff);
          (*depth)[i + 1] = static_cast<uint8_t>(mm >> 8);
        }
    };
    fill(60, 40, 130, 150, 3000);                   // far, 71 x 111 px
    if (with_near) fill(260, 150, 290, 215, 1400);  // near, 31 x 66 px
  };
  // Camera 0.45 m ahead of and 0.45 m above B, looking along B's x axis.
  Eigen::Matrix3d R_BC;
  R_BC << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  FrameInput in;
  in.color_intrinsics = k;
  in.depth_intrinsics = k;
  in.depth_min = 0.18;
  in.depth_max = 5;
  in.has_base_pose = true;
  in.p_BC = Eigen::Vector3d(0.45, 0, 0.45);
  in.quat_BC = Eigen::Quaterniond(R_BC);
  in.p_WC = in.p_BC;  // B at the world origin
  in.quat_WC = in.quat_BC;
  // Expected ranges: the box centre back-projected at its depth plus the bottle's offset.
  const double offset = testing::ProjectConfig().depth.surface_to_centre.at("bottle");
  auto range_of = [&](double u, double v, double z) {
    const Eigen::Vector3d p_C = BackProject(k, u, v, z);
    return (in.p_BC + R_BC * (p_C + offset * p_C.normalized())).head<2>().norm();
  };
  cv::Mat rgb;
  std::vector<uint8_t> depth;
  FrameResult out;
  frame(false, &rgb, &depth);
  in.color = {rgb.data, rgb.cols, rgb.rows, ColorEncoding::kRgb8};
  in.depth = {depth.data(), k.width, k.height};
  ASSERT_TRUE(pipeline->Process(in, &out, &error)) << error;
  ASSERT_TRUE(out.track.seen);
  const int64_t far_track = out.track.track_id;
  EXPECT_NEAR(out.track.range, range_of(95, 95, 3.0), 1e-6);
  EXPECT_NEAR(out.p_W_target.head<2>().norm(), range_of(95, 95, 3.0), 1e-6);
  for (int i = 0; i < 3; ++i) {
    frame(true, &rgb, &depth);
    in.color = {rgb.data, rgb.cols, rgb.rows, ColorEncoding::kRgb8};
    in.depth = {depth.data(), k.width, k.height};
    ASSERT_TRUE(pipeline->Process(in, &out, &error)) << error;
    ASSERT_EQ(out.detections.size(), 2u);
    ASSERT_TRUE(out.track.seen);
    const Detection& t = out.detections[static_cast<std::size_t>(out.track.index)];
    EXPECT_NEAR(t.x_min, 260, 2) << i;
    EXPECT_NE(out.track.track_id, far_track);
    ASSERT_TRUE(out.target_3d_valid);
    EXPECT_NEAR(out.target_depth, 1.4, 1e-6);
    // Horizontal distances from B of the bottles' centres: 1.91 m and 3.66 m.
    EXPECT_NEAR(out.track.range, range_of(275, 182.5, 1.4), 1e-6);
    EXPECT_NEAR(out.ranges[1 - static_cast<std::size_t>(out.track.index)], range_of(95, 95, 3.0),
                1e-6);
  }
}

}  // namespace
}  // namespace quadsag::perception
