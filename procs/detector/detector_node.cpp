#include "detector_node.hpp"

#include <algorithm>

namespace quadsag::detector {
namespace {

perception::PinholeIntrinsics ToPinhole(const camera_intrinsics_t& k) {
  return {k.width, k.height, k.fx, k.fy, k.cx, k.cy};
}

// A camera frame of 640 x 480 with depth is about 1.5 MB; DETECTIONS are small.
constexpr int kCameraQueue = 4;

}  // namespace

DetectorNode::DetectorNode(bus::Bus& bus, std::unique_ptr<perception::DetectionPipeline> pipeline,
                           const DetectorNodeOptions& options)
    : pipeline_(std::move(pipeline)),
      options_(options),
      detections_pub_(bus, kDetectionsChannel, 8192),
      camera_(bus, kCameraChannel, kCameraQueue,
              [this](const camera_frame_t& frame) { OnFrame(frame); }),
      target_(bus, kTargetChannel, 16,
              [this](const detector_target_t& target) { OnTarget(target); }),
      heartbeat_(bus, "detector", options.heartbeat_hz),
      loop_stats_(1e6 / options.nominal_frame_rate_hz) {
  // The clock comes from CAMERA only: a target sent while the camera stalls is ahead of it.
  target_.SetClockWindow(-1, int64_t{60'000'000});
  if (!options_.target_class.empty()) pipeline_->SetTargetClass(options_.target_class);
  heartbeat_.Track(camera_);
  heartbeat_.Track(target_);
  heartbeat_.Track(detections_pub_);
  heartbeat_.TrackCounter("CAMERA.detector_rejected", &frames_rejected_);
  heartbeat_.TrackCounter("processing_errors", &processing_errors_);
  heartbeat_.TrackCounter("DETECTOR_TARGET.unknown_class", &unknown_target_requests_);
  heartbeat_.TrackLoop(&loop_stats_);
  heartbeat_.SetState(heartbeat_t::RUNNING);
}

void DetectorNode::UpdateHeartbeat(bool force) {
  heartbeat_.Update(latest_utime_, force);
}

bool DetectorNode::CheckFrame(const camera_frame_t& f, std::string* why) const {
  // The bus validator has checked sizes against intrinsics, encodings and the pose; these are
  // what the detector needs on top.
  const auto& c = f.color_intrinsics;
  if (c.width < options_.min_image_side || c.height < options_.min_image_side) {
    *why = "colour image " + std::to_string(c.width) + "x" + std::to_string(c.height) +
           " is smaller than " + std::to_string(options_.min_image_side) + " px";
    return false;
  }
  if (f.color_encoding != camera_frame_t::COLOR_RGB8 &&
      f.color_encoding != camera_frame_t::COLOR_BGR8) {
    *why = "unknown colour encoding " + std::to_string(f.color_encoding);
    return false;
  }
  if (f.depth_encoding != camera_frame_t::DEPTH_U16_MM) {
    *why = "unknown depth encoding " + std::to_string(f.depth_encoding);
    return false;
  }
  if (f.depth_size == 0 || f.depth.empty()) {
    *why = "empty depth image";
    return false;
  }
  if (static_cast<int64_t>(f.color.size()) != int64_t{c.width} * c.height * 3 ||
      static_cast<int64_t>(f.depth.size()) !=
          int64_t{f.depth_intrinsics.width} * f.depth_intrinsics.height * 2) {
    *why = "image buffer sizes do not match the intrinsics";
    return false;
  }
  return true;
}

void DetectorNode::Reject(const std::string& why) {
  ++frames_rejected_;
  last_reject_reason_ = why;
}

void DetectorNode::OnFrame(const camera_frame_t& wire) {
  const bus::ComputeTimer timer;  // processing time only; message time comes from the frame
  latest_utime_ = std::max(latest_utime_, wire.utime);
  // A compressed frame is decoded first (its time counts as processing).
  const camera_frame_t* raw = decoder_.Raw(wire, &why_);
  if (raw == nullptr) {
    Reject("cannot decode the frame: " + why_);
    return;
  }
  const camera_frame_t& frame = *raw;
  if (!CheckFrame(frame, &why_)) {
    Reject(why_);
    return;
  }
  perception::FrameInput in;
  in.color = {frame.color.data(), frame.color_intrinsics.width, frame.color_intrinsics.height,
              frame.color_encoding == camera_frame_t::COLOR_BGR8
                  ? perception::ColorEncoding::kBgr8
                  : perception::ColorEncoding::kRgb8};
  in.color_intrinsics = ToPinhole(frame.color_intrinsics);
  in.depth = {frame.depth.data(), frame.depth_intrinsics.width, frame.depth_intrinsics.height};
  in.depth_intrinsics = ToPinhole(frame.depth_intrinsics);
  in.depth_min = frame.depth_min;
  in.depth_max = frame.depth_max;
  in.p_WC = Eigen::Vector3d(frame.p_WC[0], frame.p_WC[1], frame.p_WC[2]);
  in.quat_WC =
      Eigen::Quaterniond(frame.quat_WC[0], frame.quat_WC[1], frame.quat_WC[2], frame.quat_WC[3]);
  // Ranges from the base, so the nearest object of the class is the robot's, not the wrist's.
  in.has_base_pose = true;
  in.p_BC = Eigen::Vector3d(frame.p_BC[0], frame.p_BC[1], frame.p_BC[2]);
  in.quat_BC =
      Eigen::Quaterniond(frame.quat_BC[0], frame.quat_BC[1], frame.quat_BC[2], frame.quat_BC[3]);
  if (!pipeline_->Process(in, &result_, &why_)) {
    ++processing_errors_;
    last_reject_reason_ = why_;
    return;
  }
  const double compute_us = timer.ElapsedUs();
  FillMessage(frame, compute_us * 1e-3);
  detections_pub_.Publish(message_);
  ++frames_processed_;
  loop_stats_.Record(frame.utime, compute_us);
  heartbeat_.Update(latest_utime_);
}

void DetectorNode::FillMessage(const camera_frame_t& frame, double processing_ms) {
  detections_t& m = message_;
  m.utime = frame.utime;
  m.frame_id = frame.frame_id;
  m.image_width = frame.color_intrinsics.width;
  m.image_height = frame.color_intrinsics.height;
  m.target_class = pipeline_->target_class();
  m.num_detections = static_cast<int32_t>(result_.detections.size());
  m.detections.resize(result_.detections.size());
  for (std::size_t i = 0; i < result_.detections.size(); ++i) {
    const perception::Detection& d = result_.detections[i];
    detection_t& out = m.detections[i];
    out.class_name = d.class_name;
    out.class_id = d.class_id;
    out.confidence = std::clamp(d.confidence, 0.0f, 1.0f);
    out.box[0] = d.x_min, out.box[1] = d.y_min, out.box[2] = d.x_max, out.box[3] = d.y_max;
    out.center_px[0] = d.center_u, out.center_px[1] = d.center_v;
  }
  const perception::TrackResult& t = result_.track;
  m.has_target = t.seen;
  m.target_index = t.seen ? t.index : -1;
  m.track_id = static_cast<int32_t>(t.track_id);
  m.frames_since_seen = t.frames_since_seen;
  for (int i = 0; i < 2; ++i) m.target_center_norm[i] = result_.target_center_norm[i];
  m.target_3d_valid = result_.target_3d_valid;
  m.target_depth = result_.target_depth;
  for (int i = 0; i < 3; ++i) {
    m.p_C_target[i] = result_.p_C_target[i];
    m.p_W_target[i] = result_.p_W_target[i];
  }
  m.processing_time_ms = processing_ms;
}

void DetectorNode::OnTarget(const detector_target_t& target) {
  latest_utime_ = std::max(latest_utime_, target.utime);
  pipeline_->SetTargetClass(target.class_name);
  // Honour the request (DETECTIONS say which class is tracked) but make an unknown class
  // visible: nothing will ever be found.
  if (pipeline_->KnowsClass(target.class_name)) {
    heartbeat_.SetState(heartbeat_t::RUNNING);
  } else {
    ++unknown_target_requests_;
    heartbeat_.SetState(heartbeat_t::DEGRADED,
                        "target class '" + target.class_name + "' is unknown to the detector");
  }
}

}  // namespace quadsag::detector
