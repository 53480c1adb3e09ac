// The detector node on memq://: synthetic CAMERA frames in, DETECTIONS out.
#include "detector_node.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/perception/config.hpp"

namespace quadsag::detector {
namespace {

constexpr int kW = 424, kH = 240;

perception::DetectorConfig ProjectConfig() {
  perception::DetectorConfig config;
  std::string error;
  EXPECT_TRUE(perception::LoadDetectorConfig(
      std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/detector.yaml", &config, &error))
      << error;
  return config;
}

// A grey scene with a red bottle at columns 250..290, rows 80..160, 1.2 m away (4 m behind).
camera_frame_t BottleFrame(int seed) {
  camera_frame_t f = bus::samples::CameraFrame(kW, kH, seed);
  cv::Mat rgb(kH, kW, CV_8UC3, f.color.data());
  rgb.setTo(cv::Scalar(110, 110, 100));
  cv::rectangle(rgb, cv::Point(250, 80), cv::Point(290, 160), cv::Scalar(200, 30, 30), cv::FILLED);
  cv::Mat depth(kH, kW, CV_16U, f.depth.data());  // little-endian host
  depth.setTo(4000);
  depth(cv::Rect(250, 80, 41, 81)).setTo(1200);
  f.p_WC[0] = 1.0, f.p_WC[1] = 0.0, f.p_WC[2] = 0.5;
  return f;
}

template <class Msg>
void PublishRaw(bus::Bus& bus, const std::string& channel, const Msg& msg) {
  std::vector<uint8_t> bytes(msg.getEncodedSize());
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bus.lcm().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

class DetectorNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    bus_ = bus::Bus::Open("memq://", &error);
    ASSERT_NE(bus_, nullptr) << error;
    auto pipeline = perception::DetectionPipeline::Create(ProjectConfig(), &error);
    ASSERT_NE(pipeline, nullptr) << error;
    node_ = std::make_unique<DetectorNode>(*bus_, std::move(pipeline), DetectorNodeOptions{});
    detections_ = std::make_unique<bus::Subscriber<detections_t>>(*bus_, kDetectionsChannel);
    heartbeats_ = std::make_unique<bus::Subscriber<heartbeat_t>>(*bus_, bus::kHeartbeatChannel);
  }

  // Delivers what is queued, then what the node published in reply.
  void Pump() {
    for (int i = 0; i < 3; ++i) bus_->HandleAvailable();
  }

  int64_t Counter(const std::string& name) {
    const heartbeat_t& m = heartbeats_->latest();
    for (int i = 0; i < m.num_counters; ++i)
      if (m.counter_names[i] == name) return m.counter_values[i];
    ADD_FAILURE() << "no counter " << name;
    return -1;
  }

  std::unique_ptr<bus::Bus> bus_;
  std::unique_ptr<DetectorNode> node_;
  std::unique_ptr<bus::Subscriber<detections_t>> detections_;
  std::unique_ptr<bus::Subscriber<heartbeat_t>> heartbeats_;
};

TEST_F(DetectorNodeTest, AnswersAFrameWithItsStampAndTheTargetIn3d) {
  camera_frame_t frame = BottleFrame(5);
  frame.utime = 123456789;
  frame.frame_id = 42;
  PublishRaw(*bus_, kCameraChannel, frame);
  Pump();
  ASSERT_EQ(detections_->counters().messages, 1u);
  const detections_t& d = detections_->latest();
  EXPECT_EQ(d.utime, 123456789);
  EXPECT_EQ(d.frame_id, 42);
  EXPECT_EQ(d.image_width, kW);
  EXPECT_EQ(d.target_class, "bottle");
  ASSERT_EQ(d.num_detections, 1);
  EXPECT_EQ(d.detections[0].class_name, "bottle");
  EXPECT_NEAR(d.detections[0].box[0], 250, 2);
  EXPECT_NEAR(d.detections[0].box[3], 160, 2);
  ASSERT_TRUE(d.has_target);
  EXPECT_EQ(d.target_index, 0);
  EXPECT_EQ(d.track_id, 1);
  EXPECT_EQ(d.frames_since_seen, 0);
  ASSERT_TRUE(d.target_3d_valid);
  EXPECT_NEAR(d.target_depth, 1.2, 1e-9);
  const auto& k = frame.color_intrinsics;
  EXPECT_NEAR(d.p_C_target[0], (270 - k.cx) / k.fx * 1.2, 0.01);
  EXPECT_NEAR(d.p_C_target[1], (120 - k.cy) / k.fy * 1.2, 0.01);
  EXPECT_NEAR(d.p_W_target[0], 1.0 + d.p_C_target[0], 1e-9);  // identity quat_WC
  EXPECT_NEAR(d.p_W_target[2], 0.5 + d.p_C_target[2], 1e-9);
  // The 3D point lies on the ray through the box centre (moved to the bottle's centre along it).
  EXPECT_NEAR(d.target_center_norm[0], d.p_C_target[0] / d.p_C_target[2], 1e-3);
  EXPECT_GE(d.processing_time_ms, 0.0);
  EXPECT_EQ(node_->frames_processed(), 1);
}

TEST_F(DetectorNodeTest, BgrFramesAreDetectedToo) {
  camera_frame_t frame = BottleFrame(2);
  cv::Mat rgb(kH, kW, CV_8UC3, frame.color.data());
  cv::cvtColor(rgb, rgb, cv::COLOR_RGB2BGR);
  frame.color_encoding = camera_frame_t::COLOR_BGR8;
  PublishRaw(*bus_, kCameraChannel, frame);
  Pump();
  ASSERT_EQ(detections_->counters().messages, 1u);
  EXPECT_TRUE(detections_->latest().has_target);
}

// JPEG colour and PNG depth (sim/DRIVER_CONTRACT.md "Camera encodings"): the same detection,
// the same depth (PNG is lossless); a frame that does not decode is a counted reject.
TEST_F(DetectorNodeTest, CompressedFramesAreDecodedAndDetectedTheSame) {
  const auto compressed = camera_codec::EncodeOptions::JpegAndPng();
  camera_frame_t wire;
  std::string why;
  ASSERT_TRUE(camera_codec::EncodeFrame(BottleFrame(5), compressed, &wire, &why)) << why;
  PublishRaw(*bus_, kCameraChannel, wire);
  Pump();
  ASSERT_EQ(detections_->counters().messages, 1u);
  const detections_t& d = detections_->latest();
  ASSERT_EQ(d.num_detections, 1);
  EXPECT_NEAR(d.detections[0].box[0], 250, 2);
  EXPECT_NEAR(d.detections[0].box[3], 160, 2);
  ASSERT_TRUE(d.target_3d_valid);
  EXPECT_NEAR(d.target_depth, 1.2, 1e-9);

  camera_frame_t cut = wire;  // the PNG's header is fine (the bus passes it), its data ends
  cut.utime += 66'000;
  cut.depth.resize(cut.depth.size() / 2);
  cut.depth_size = static_cast<int32_t>(cut.depth.size());
  PublishRaw(*bus_, kCameraChannel, cut);
  Pump();
  EXPECT_EQ(detections_->counters().messages, 1u);
  EXPECT_EQ(node_->frames_rejected(), 1);
  EXPECT_EQ(node_->last_reject_reason(),
            "cannot decode the frame: depth: the PNG does not decode to its header's image");
}

TEST_F(DetectorNodeTest, MalformedFramesAreCountedAndAnsweredByNothing) {
  // Size inconsistent with the intrinsics: the bus subscriber rejects it.
  camera_frame_t wrong_size = BottleFrame(1);
  wrong_size.color.resize(100);
  wrong_size.color_size = 100;
  PublishRaw(*bus_, kCameraChannel, wrong_size);
  // Unknown encoding.
  camera_frame_t unknown_encoding = BottleFrame(2);
  unknown_encoding.color_encoding = 7;
  PublishRaw(*bus_, kCameraChannel, unknown_encoding);
  // Not even a camera_frame_t.
  const uint8_t garbage[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  bus_->lcm().publish(kCameraChannel, garbage, sizeof(garbage));
  // Valid for the bus, too small for the detector.
  camera_frame_t tiny = bus::samples::CameraFrame(8, 8, 3);
  PublishRaw(*bus_, kCameraChannel, tiny);
  Pump();

  EXPECT_EQ(detections_->counters().messages, 0u);
  EXPECT_EQ(node_->camera().counters().rejected, 2u);
  EXPECT_EQ(node_->camera().counters().decode_errors, 1u);
  EXPECT_EQ(node_->frames_rejected(), 1);
  EXPECT_NE(node_->last_reject_reason().find("smaller than"), std::string::npos)
      << node_->last_reject_reason();
  EXPECT_EQ(node_->frames_processed(), 0);

  node_->UpdateHeartbeat(/*force=*/true);
  Pump();
  ASSERT_TRUE(heartbeats_->has_message());
  EXPECT_EQ(heartbeats_->latest().process, "detector");
  EXPECT_EQ(Counter("CAMERA.rejected"), 2);
  EXPECT_EQ(Counter("CAMERA.decode_errors"), 1);
  EXPECT_EQ(Counter("CAMERA.detector_rejected"), 1);

  // A good frame afterwards is still answered.
  PublishRaw(*bus_, kCameraChannel, BottleFrame(4));
  Pump();
  EXPECT_EQ(detections_->counters().messages, 1u);
}

TEST_F(DetectorNodeTest, DetectorTargetSwitchesTheClass) {
  PublishRaw(*bus_, kCameraChannel, BottleFrame(1));
  Pump();
  ASSERT_TRUE(detections_->latest().has_target);

  detector_target_t target = bus::samples::DetectorTarget(2);
  target.class_name = "box";
  PublishRaw(*bus_, kTargetChannel, target);
  PublishRaw(*bus_, kCameraChannel, BottleFrame(2));
  Pump();
  const detections_t& d = detections_->latest();
  EXPECT_EQ(d.utime, BottleFrame(2).utime);
  EXPECT_EQ(d.target_class, "box");
  EXPECT_EQ(d.num_detections, 1);  // the bottle is still reported
  EXPECT_FALSE(d.has_target);
  EXPECT_FALSE(d.target_3d_valid);
  EXPECT_EQ(node_->unknown_target_requests(), 0);

  target.class_name = "unicorn";
  PublishRaw(*bus_, kTargetChannel, target);
  Pump();
  EXPECT_EQ(node_->target_class(), "unicorn");
  EXPECT_EQ(node_->unknown_target_requests(), 1);
  node_->UpdateHeartbeat(/*force=*/true);
  Pump();
  EXPECT_EQ(heartbeats_->latest().state, int8_t{heartbeat_t::DEGRADED});
  EXPECT_NE(heartbeats_->latest().detail.find("unicorn"), std::string::npos);
}

TEST_F(DetectorNodeTest, KeepsTheTrackAcrossFrames) {
  for (int i = 1; i <= 3; ++i) {
    PublishRaw(*bus_, kCameraChannel, BottleFrame(i));
    Pump();
    ASSERT_EQ(detections_->counters().messages, static_cast<uint64_t>(i));
    EXPECT_EQ(detections_->latest().track_id, 1);
  }
  // Frames without the bottle: not seen, then lost (lost_after_frames in the config).
  camera_frame_t empty = BottleFrame(10);
  cv::Mat(kH, kW, CV_8UC3, empty.color.data()).setTo(cv::Scalar(110, 110, 100));
  PublishRaw(*bus_, kCameraChannel, empty);
  Pump();
  EXPECT_FALSE(detections_->latest().has_target);
  EXPECT_EQ(detections_->latest().track_id, 1);
  EXPECT_EQ(detections_->latest().frames_since_seen, 1);
}

}  // namespace
}  // namespace quadsag::detector
