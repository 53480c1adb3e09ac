// The grasp-generator node on memq://: synthetic CAMERA frames and DETECTIONS in,
// GRASP_CANDIDATES out, one reply per request.
#include "grasp_generator_node.hpp"

#include <gtest/gtest.h>

#include "../../../libs/grasping/test/synthetic_scene.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/sample_messages.hpp"

namespace quadsag::grasp_generator {
namespace {

using grasping::testing::Shape;

template <class Msg>
void PublishRaw(bus::Bus& bus, const std::string& channel, const Msg& msg) {
  std::vector<uint8_t> bytes(msg.getEncodedSize());
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bus.lcm().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

class GraspGeneratorNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    grasping::HandGeometry hand;
    ASSERT_TRUE(grasping::LoadGraspGeneratorConfig(
        std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/grasp_generator.yaml", &config_,
        &hand, &error))
        << error;
    bus_ = bus::Bus::Open("memq://", &error);
    ASSERT_NE(bus_, nullptr) << error;
    auto generator = grasping::GraspGenerator::Create(hand, &error);
    ASSERT_NE(generator, nullptr) << error;
    node_ = std::make_unique<GraspGeneratorNode>(*bus_, std::move(generator), config_);
    replies_ = std::make_unique<bus::Subscriber<grasp_candidates_t>>(
        *bus_, bus::channels::kGraspCandidates);
    // One bus, one clock (the generator's CAMERA): replies carry their requests' stamps, which
    // these tests put far from it on purpose.
    replies_->SetClockWindow(int64_t{60'000'000}, int64_t{60'000'000});
    heartbeats_ = std::make_unique<bus::Subscriber<heartbeat_t>>(*bus_, bus::kHeartbeatChannel);

    // A bottle standing on the ground 0.6 m in front of the wrist camera.
    grasping::testing::SyntheticCamera camera;
    camera.LookAt({0.22, 0.05, 0.38}, {0.75, 0, 0.08});
    Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    X_WS.translation() = Eigen::Vector3d(0.75, 0, 0.10);
    scene_ =
        grasping::testing::Render(camera, {Shape::Cylinder(X_WS, 0.035, 0.20), Shape::Ground()});
    scene_.frame.utime = 5000000;
    scene_.frame.frame_id = 50;
  }

  void Pump() {
    for (int i = 0; i < 3; ++i) bus_->HandleAvailable();
  }

  grasp_request_t Request(int64_t id) {
    grasp_request_t r{};
    r.utime = scene_.frame.utime + 10000;
    r.request_id = id;
    r.target_class = "bottle";
    r.frame_utime = 0;
    r.use_box = true;
    r.box[0] = scene_.box.x_min, r.box[1] = scene_.box.y_min;
    r.box[2] = scene_.box.x_max, r.box[3] = scene_.box.y_max;
    r.max_grasps = 3;
    return r;
  }

  detections_t Detections() {
    detections_t d = bus::samples::Detections(1);
    d.utime = scene_.frame.utime;
    d.frame_id = scene_.frame.frame_id;
    d.detections[0].class_name = "bottle";
    d.detections[0].box[0] = scene_.box.x_min, d.detections[0].box[1] = scene_.box.y_min;
    d.detections[0].box[2] = scene_.box.x_max, d.detections[0].box[3] = scene_.box.y_max;
    d.target_class = "bottle";
    d.has_target = true;
    d.target_index = 0;
    return d;
  }

  grasping::GraspGeneratorConfig config_;
  std::unique_ptr<bus::Bus> bus_;
  std::unique_ptr<GraspGeneratorNode> node_;
  std::unique_ptr<bus::Subscriber<grasp_candidates_t>> replies_;
  std::unique_ptr<bus::Subscriber<heartbeat_t>> heartbeats_;
  grasping::testing::SyntheticFrame scene_;
};

TEST_F(GraspGeneratorNodeTest, RequestWithABoxIsAnsweredWithRankedCandidates) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  PublishRaw(*bus_, bus::channels::kGraspRequest, Request(17));
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  const grasp_candidates_t& m = replies_->latest();
  EXPECT_EQ(m.request_id, 17);
  EXPECT_EQ(m.frame_utime, scene_.frame.utime);
  ASSERT_TRUE(m.success) << m.failure_reason;
  EXPECT_TRUE(m.failure_reason.empty());
  ASSERT_GE(m.num_grasps, 1);
  EXPECT_LE(m.num_grasps, 3);
  EXPECT_EQ(m.num_grasps, static_cast<int>(m.grasps.size()));
  for (int i = 1; i < m.num_grasps; ++i) EXPECT_GE(m.grasps[i - 1].score, m.grasps[i].score);
  const grasp_t& g = m.grasps[0];
  EXPECT_NEAR(std::hypot(g.p_W_tcp[0] - 0.75, g.p_W_tcp[1]), 0.0, 0.02);
  EXPECT_NEAR(g.width, 0.07, 0.012);
  EXPECT_GT(m.compute_time_ms, 0.0);
  EXPECT_EQ(node_->requests_served(), 1);
}

// The frame a request names is decoded from JPEG colour and PNG depth: the same grasps as from
// the raw frame (the depth is lossless).
TEST_F(GraspGeneratorNodeTest, ACompressedFrameGivesTheGraspsOfTheRawOne) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  PublishRaw(*bus_, bus::channels::kGraspRequest, Request(1));
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  const grasp_candidates_t from_raw = replies_->latest();
  ASSERT_TRUE(from_raw.success) << from_raw.failure_reason;

  const auto compressed = camera_codec::EncodeOptions::JpegAndPng();
  camera_frame_t wire;
  std::string why;
  scene_.frame.utime += 66'000;
  ASSERT_TRUE(camera_codec::EncodeFrame(scene_.frame, compressed, &wire, &why)) << why;
  PublishRaw(*bus_, bus::channels::kCamera, wire);
  grasp_request_t request = Request(2);
  request.frame_utime = wire.utime;
  PublishRaw(*bus_, bus::channels::kGraspRequest, request);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 2u);
  const grasp_candidates_t& m = replies_->latest();
  ASSERT_TRUE(m.success) << m.failure_reason;
  EXPECT_EQ(m.frame_utime, wire.utime);
  ASSERT_EQ(m.num_grasps, from_raw.num_grasps);
  for (int i = 0; i < m.num_grasps; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(m.grasps[i].p_W_tcp[k], from_raw.grasps[i].p_W_tcp[k], 1e-6) << i << " " << k;

  camera_frame_t cut = wire;  // a PNG whose data ends early: a failure reply with the reason
  cut.utime += 66'000;
  cut.depth.resize(cut.depth.size() / 2);
  cut.depth_size = static_cast<int32_t>(cut.depth.size());
  PublishRaw(*bus_, bus::channels::kCamera, cut);
  request = Request(3);
  request.frame_utime = cut.utime;
  PublishRaw(*bus_, bus::channels::kGraspRequest, request);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 3u);
  EXPECT_FALSE(replies_->latest().success);
  EXPECT_EQ(replies_->latest().failure_reason,
            "cannot decode the frame: depth: the PNG does not decode to its header's image");
}

TEST_F(GraspGeneratorNodeTest, RequestByClassUsesTheDetectionsOfThatFrame) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  PublishRaw(*bus_, bus::channels::kDetections, Detections());
  grasp_request_t r = Request(3);
  r.use_box = false;
  r.frame_utime = scene_.frame.utime;
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  EXPECT_TRUE(replies_->latest().success) << replies_->latest().failure_reason;
  EXPECT_EQ(replies_->latest().request_id, 3);
}

TEST_F(GraspGeneratorNodeTest, RequestWithoutAFrameGetsAFailureReply) {
  PublishRaw(*bus_, bus::channels::kGraspRequest, Request(4));
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  const grasp_candidates_t& m = replies_->latest();
  EXPECT_EQ(m.request_id, 4);
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.num_grasps, 0);
  EXPECT_EQ(m.failure_reason, "no camera frame received yet");
  EXPECT_EQ(node_->requests_failed(), 1);

  // A frame named by utime that the ring does not hold.
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  grasp_request_t r = Request(5);
  r.frame_utime = 123;
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 2u);
  EXPECT_FALSE(replies_->latest().success);
  EXPECT_NE(replies_->latest().failure_reason.find("not among the last 1 frames"),
            std::string::npos)
      << replies_->latest().failure_reason;

  // A latest frame much older than the request.
  r = Request(6);
  r.utime = scene_.frame.utime + 10000000;
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 3u);
  EXPECT_NE(replies_->latest().failure_reason.find("s old"), std::string::npos)
      << replies_->latest().failure_reason;
}

TEST_F(GraspGeneratorNodeTest, UnknownClassGetsAFailureReply) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  PublishRaw(*bus_, bus::channels::kDetections, Detections());
  grasp_request_t r = Request(8);
  r.use_box = false;
  r.target_class = "unicorn";
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  // And a class request for a frame without DETECTIONS.
  camera_frame_t later = scene_.frame;
  later.utime += 33000;
  PublishRaw(*bus_, bus::channels::kCamera, later);
  grasp_request_t r2 = Request(9);
  r2.use_box = false;
  r2.utime = later.utime;
  Pump();
  PublishRaw(*bus_, bus::channels::kGraspRequest, r2);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 2u);
  EXPECT_EQ(replies_->latest().request_id, 9);
  EXPECT_NE(replies_->latest().failure_reason.find("no DETECTIONS for camera frame"),
            std::string::npos)
      << replies_->latest().failure_reason;
  EXPECT_EQ(node_->requests_failed(), 2);
  EXPECT_NE(node_->last_result().failure_reason.find("no DETECTIONS"), std::string::npos);
}

TEST_F(GraspGeneratorNodeTest, UnknownClassReasonNamesTheClass) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  PublishRaw(*bus_, bus::channels::kDetections, Detections());
  grasp_request_t r = Request(8);
  r.use_box = false;
  r.target_class = "unicorn";
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  EXPECT_FALSE(replies_->latest().success);
  EXPECT_EQ(replies_->latest().failure_reason,
            "no detection of class 'unicorn' in camera frame 5000000");
}

TEST_F(GraspGeneratorNodeTest, EmptyCropAndHeartbeat) {
  PublishRaw(*bus_, bus::channels::kCamera, scene_.frame);
  grasp_request_t r = Request(11);
  r.box[0] = 0, r.box[1] = 0, r.box[2] = 15, r.box[3] = 15;  // only ground there
  PublishRaw(*bus_, bus::channels::kGraspRequest, r);
  Pump();
  ASSERT_EQ(replies_->counters().messages, 1u);
  EXPECT_FALSE(replies_->latest().success);
  EXPECT_NE(replies_->latest().failure_reason.find("too few object points in the box (0 < 30)"),
            std::string::npos)
      << replies_->latest().failure_reason;

  node_->UpdateHeartbeat(/*force=*/true);
  Pump();
  ASSERT_TRUE(heartbeats_->has_message());
  const heartbeat_t& h = heartbeats_->latest();
  EXPECT_EQ(h.process, "grasp_generator");
  bool found = false;
  for (int i = 0; i < h.num_counters; ++i)
    if (h.counter_names[i] == "requests_failed") {
      found = true;
      EXPECT_EQ(h.counter_values[i], 1);
    }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace quadsag::grasp_generator
