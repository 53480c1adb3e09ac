#pragma once
// The grasp-generator process without its main(): keeps a ring of recent CAMERA frames and
// DETECTIONS; on GRASP_REQUEST picks the frame (latest, or the one named by frame_utime) and the
// target box (the request's, or the best detection of the requested class in that frame), runs
// grasping::GraspGenerator and publishes GRASP_CANDIDATES. Every request gets a reply: a failure
// carries its reason. HEARTBEAT "grasp_generator" reports the counters.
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
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/grasping/grasp_generator.hpp"
#include "quadsag/grasping/params.hpp"

namespace quadsag::grasp_generator {

class GraspGeneratorNode {
 public:
  GraspGeneratorNode(bus::Bus& bus, std::unique_ptr<grasping::GraspGenerator> generator,
                     const grasping::GraspGeneratorConfig& config);

  // Publishes HEARTBEAT when due on the wall clock (or `force`).
  void UpdateHeartbeat(bool force = false);

  int64_t requests_served() const { return requests_served_; }
  int64_t requests_failed() const { return requests_failed_; }
  int64_t frames_received() const { return frames_received_; }
  const grasping::GraspResult& last_result() const { return result_; }

 private:
  void OnFrame(const camera_frame_t& frame);
  void OnDetections(const detections_t& detections);
  void OnRequest(const grasp_request_t& request);
  // The frame a request names, or nullptr with *why.
  const camera_frame_t* FindFrame(const grasp_request_t& request, std::string* why) const;
  // The box of the requested class in `frame`, from the DETECTIONS stamped with its utime.
  bool FindBox(const grasp_request_t& request, const camera_frame_t& frame, grasping::Box* box,
               std::string* why) const;
  void Reply(const grasp_request_t& request, int64_t frame_utime, double compute_ms);

  std::unique_ptr<grasping::GraspGenerator> generator_;
  grasping::GraspGeneratorConfig config_;
  bus::Publisher<grasp_candidates_t> candidates_pub_;
  bus::Subscriber<camera_frame_t> camera_;
  bus::Subscriber<detections_t> detections_;
  bus::Subscriber<grasp_request_t> requests_;
  bus::HeartbeatPublisher heartbeat_;
  bus::LoopStats loop_stats_;

  std::vector<camera_frame_t> frames_;  // ring, slots reused (their buffers keep capacity)
  camera_codec::FrameDecoder decoder_;  // the frame a request uses, compressed to raw pixels
  std::vector<detections_t> detection_ring_;
  int next_frame_ = 0, next_detections_ = 0;
  int num_frames_ = 0, num_detections_ = 0;
  int latest_frame_ = -1;

  grasping::GraspParams params_;
  grasping::GraspResult result_;
  grasp_candidates_t reply_{};
  int64_t latest_utime_ = 0;
  int64_t requests_served_ = 0;
  int64_t requests_failed_ = 0;
  int64_t frames_received_ = 0;
};

}  // namespace quadsag::grasp_generator
