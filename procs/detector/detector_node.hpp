#pragma once
// The detector process without its main(): per CAMERA frame, run the perception pipeline and
// publish DETECTIONS stamped with the frame's utime and frame_id; DETECTOR_TARGET switches the
// tracked class; HEARTBEAT reports counters. Driven by Bus::Handle, so a test can run it on
// memq:// and a log replay can feed it frames.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/camera_codec/codec.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/detector_target_t.hpp"
#include "quadsag/perception/pipeline.hpp"

namespace quadsag::detector {

inline constexpr const char* kCameraChannel = "CAMERA";
inline constexpr const char* kDetectionsChannel = "DETECTIONS";
inline constexpr const char* kTargetChannel = "DETECTOR_TARGET";

struct DetectorNodeOptions {
  std::string target_class;  // empty: the config's default_target
  int min_image_side = 16;   // px; smaller frames are rejected
  double heartbeat_hz = 2.0;
  double nominal_frame_rate_hz = 30.0;  // for the loop statistics' overrun count
};

class DetectorNode {
 public:
  DetectorNode(bus::Bus& bus, std::unique_ptr<perception::DetectionPipeline> pipeline,
               const DetectorNodeOptions& options);

  // Publishes HEARTBEAT when due on the wall clock (or `force`).
  void UpdateHeartbeat(bool force = false);

  int64_t frames_processed() const { return frames_processed_; }
  // Frames that passed the bus validation but that the detector cannot use.
  int64_t frames_rejected() const { return frames_rejected_; }
  int64_t processing_errors() const { return processing_errors_; }
  int64_t unknown_target_requests() const { return unknown_target_requests_; }
  const std::string& last_reject_reason() const { return last_reject_reason_; }
  const std::string& target_class() const { return pipeline_->target_class(); }
  const bus::Subscriber<camera_frame_t>& camera() const { return camera_; }

 private:
  void OnFrame(const camera_frame_t& frame);
  void OnTarget(const detector_target_t& target);
  bool CheckFrame(const camera_frame_t& frame, std::string* why) const;
  void Reject(const std::string& why);
  void FillMessage(const camera_frame_t& frame, double processing_ms);

  std::unique_ptr<perception::DetectionPipeline> pipeline_;
  DetectorNodeOptions options_;
  bus::Publisher<detections_t> detections_pub_;
  bus::Subscriber<camera_frame_t> camera_;
  bus::Subscriber<detector_target_t> target_;
  bus::HeartbeatPublisher heartbeat_;
  bus::LoopStats loop_stats_;

  perception::FrameResult result_;
  detections_t message_{};
  int64_t latest_utime_ = 0;
  int64_t frames_processed_ = 0;
  int64_t frames_rejected_ = 0;
  int64_t processing_errors_ = 0;
  int64_t unknown_target_requests_ = 0;
  std::string last_reject_reason_;
  std::string why_;  // reused error buffer
  camera_codec::FrameDecoder decoder_;  // compressed CAMERA frames to raw pixels
};

}  // namespace quadsag::detector
