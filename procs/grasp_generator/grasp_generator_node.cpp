#include "grasp_generator_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "quadsag/bus/channels.hpp"

namespace quadsag::grasp_generator {
namespace {

// A 640x480 RGBD frame is about 1.5 MB: a short LCM queue, the ring keeps the history.
constexpr int kCameraQueue = 4;
constexpr int kMaxReplyGrasps = 100;

}  // namespace

GraspGeneratorNode::GraspGeneratorNode(bus::Bus& bus,
                                       std::unique_ptr<grasping::GraspGenerator> generator,
                                       const grasping::GraspGeneratorConfig& config)
    : generator_(std::move(generator)),
      config_(config),
      candidates_pub_(bus, bus::channels::kGraspCandidates, 16384),
      camera_(bus, bus::channels::kCamera, kCameraQueue,
              [this](const camera_frame_t& f) { OnFrame(f); }),
      detections_(bus, bus::channels::kDetections, 32,
                  [this](const detections_t& d) { OnDetections(d); }),
      requests_(bus, bus::channels::kGraspRequest, 32,
                [this](const grasp_request_t& r) { OnRequest(r); }),
      heartbeat_(bus, "grasp_generator", config.heartbeat_hz),
      loop_stats_(1e6),  // requests are sporadic; "overrun" = longer than 1 s
      frames_(config.frame_ring_size),
      detection_ring_(config.frame_ring_size * 2),
      params_(config.params) {
  // This process's clock comes from CAMERA only: with the camera stalled, a request on the
  // supervisor's clock is ahead of it, and deserves its reply ("the latest frame is N s old").
  requests_.SetClockWindow(-1, int64_t{60'000'000});
  heartbeat_.Track(camera_);
  heartbeat_.Track(detections_);
  heartbeat_.Track(requests_);
  heartbeat_.Track(candidates_pub_);
  heartbeat_.TrackCounter("requests_served", &requests_served_);
  heartbeat_.TrackCounter("requests_failed", &requests_failed_);
  heartbeat_.TrackLoop(&loop_stats_);
  heartbeat_.SetState(heartbeat_t::RUNNING);
  reply_.grasps.reserve(kMaxReplyGrasps);
}

void GraspGeneratorNode::UpdateHeartbeat(bool force) {
  heartbeat_.Update(latest_utime_, force);
}

void GraspGeneratorNode::OnFrame(const camera_frame_t& frame) {
  latest_utime_ = std::max(latest_utime_, frame.utime);
  frames_[next_frame_] = frame;  // copy into a slot whose buffers are already sized
  latest_frame_ = next_frame_;
  next_frame_ = (next_frame_ + 1) % static_cast<int>(frames_.size());
  num_frames_ = std::min<int>(num_frames_ + 1, frames_.size());
  ++frames_received_;
}

void GraspGeneratorNode::OnDetections(const detections_t& detections) {
  latest_utime_ = std::max(latest_utime_, detections.utime);
  detection_ring_[next_detections_] = detections;
  next_detections_ = (next_detections_ + 1) % static_cast<int>(detection_ring_.size());
  num_detections_ = std::min<int>(num_detections_ + 1, detection_ring_.size());
}

const camera_frame_t* GraspGeneratorNode::FindFrame(const grasp_request_t& request,
                                                    std::string* why) const {
  if (num_frames_ == 0) {
    *why = "no camera frame received yet";
    return nullptr;
  }
  if (request.frame_utime == 0) {
    const camera_frame_t& latest = frames_[latest_frame_];
    const double age_s = (request.utime - latest.utime) * 1e-6;
    if (request.utime > 0 && age_s > config_.max_frame_age_s) {
      char text[160];
      std::snprintf(text, sizeof(text), "latest camera frame is %.2f s old (limit %.2f s)", age_s,
                    config_.max_frame_age_s);
      *why = text;
      return nullptr;
    }
    return &latest;
  }
  for (int i = 0; i < num_frames_; ++i)
    if (frames_[i].utime == request.frame_utime) return &frames_[i];
  *why = "camera frame " + std::to_string(request.frame_utime) + " is not among the last " +
         std::to_string(num_frames_) + " frames";
  return nullptr;
}

bool GraspGeneratorNode::FindBox(const grasp_request_t& request, const camera_frame_t& frame,
                                 grasping::Box* box, std::string* why) const {
  const detections_t* stamped = nullptr;
  for (int i = 0; i < num_detections_; ++i)
    if (detection_ring_[i].utime == frame.utime) stamped = &detection_ring_[i];
  if (stamped == nullptr) {
    *why = "no DETECTIONS for camera frame " + std::to_string(frame.utime);
    return false;
  }
  const detection_t* best = nullptr;
  // The tracked target when it is the requested class, else the most confident one.
  const int target = stamped->target_index;
  if (stamped->has_target && target >= 0 && target < static_cast<int>(stamped->detections.size()) &&
      stamped->detections[target].class_name == request.target_class) {
    best = &stamped->detections[target];
  } else {
    for (const detection_t& d : stamped->detections)
      if (d.class_name == request.target_class &&
          (best == nullptr || d.confidence > best->confidence))
        best = &d;
  }
  if (best == nullptr) {
    *why = "no detection of class '" + request.target_class + "' in camera frame " +
           std::to_string(frame.utime);
    return false;
  }
  *box = {best->box[0], best->box[1], best->box[2], best->box[3]};
  return true;
}

void GraspGeneratorNode::OnRequest(const grasp_request_t& request) {
  const auto start = std::chrono::steady_clock::now();
  latest_utime_ = std::max(latest_utime_, request.utime);
  result_.success = false;
  result_.grasps.clear();
  result_.failure_reason.clear();
  std::string why;
  int64_t frame_utime = request.frame_utime;
  const camera_frame_t* frame = FindFrame(request, &why);
  if (frame != nullptr) {  // the ring keeps frames as sent: the one chosen is decoded now
    frame_utime = frame->utime;
    frame = decoder_.Raw(*frame, &why);
    if (frame == nullptr) why = "cannot decode the frame: " + why;
  }
  grasping::Box box;
  if (frame != nullptr) {
    frame_utime = frame->utime;
    bool have_box = true;
    if (request.use_box)
      box = {request.box[0], request.box[1], request.box[2], request.box[3]};
    else
      have_box = FindBox(request, *frame, &box, &why);
    if (have_box) {
      params_.max_grasps_override = std::min(request.max_grasps, kMaxReplyGrasps);
      params_.target_class.assign(request.target_class);
      generator_->Generate(*frame, box, params_, &result_);
      why = result_.failure_reason;
    }
  }
  if (!result_.success && why.empty()) why = "grasp generation failed";
  result_.failure_reason = why;
  const double compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  Reply(request, frame_utime, compute_ms);
  loop_stats_.Record(request.utime, compute_ms * 1e3);
  heartbeat_.Update(latest_utime_);
}

void GraspGeneratorNode::Reply(const grasp_request_t& request, int64_t frame_utime,
                               double compute_ms) {
  grasp_candidates_t& m = reply_;
  m.utime = request.utime > 0 ? request.utime : latest_utime_;
  m.request_id = request.request_id;
  m.frame_utime = frame_utime;
  m.success = result_.success;
  m.failure_reason = result_.success ? "" : result_.failure_reason;
  m.grasps.clear();
  for (const grasping::Grasp& g : result_.grasps) {
    grasp_t out{};
    for (int i = 0; i < 3; ++i) {
      out.p_W_tcp[i] = g.p_W_tcp(i);
      out.p_W_pregrasp[i] = g.p_W_pregrasp(i);
    }
    out.quat_WG[0] = g.quat_WG.w(), out.quat_WG[1] = g.quat_WG.x();
    out.quat_WG[2] = g.quat_WG.y(), out.quat_WG[3] = g.quat_WG.z();
    out.width = g.width;
    out.score = g.score;
    m.grasps.push_back(out);
  }
  m.num_grasps = static_cast<int32_t>(m.grasps.size());
  m.compute_time_ms = compute_ms;
  if (m.success)
    ++requests_served_;
  else
    ++requests_failed_;
  if (!candidates_pub_.Publish(m)) {
    // Never silence: a reply the validator refuses goes out as a failure that says why.
    m.success = false;
    m.failure_reason = "internal error: reply rejected (" + candidates_pub_.last_error() + ")";
    m.grasps.clear();
    m.num_grasps = 0;
    candidates_pub_.Publish(m);
  }
}

}  // namespace quadsag::grasp_generator
