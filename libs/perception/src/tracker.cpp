#include "quadsag/perception/tracker.hpp"

#include <cmath>
#include <limits>

namespace quadsag::perception {

TargetTracker::TargetTracker(TrackerConfig config, std::string target_class)
    : config_(config), target_class_(std::move(target_class)) {}

void TargetTracker::SetTargetClass(const std::string& target_class) {
  if (target_class == target_class_) return;
  target_class_ = target_class;
  Reset();
}

void TargetTracker::Reset() {
  tracking_ = false;
  frames_since_seen_ = 0;
}

namespace {
double BoxArea(const Detection& d) {
  return (d.x_max - d.x_min) * (d.y_max - d.y_min);
}
}  // namespace

int TargetTracker::MostConfident(const std::vector<Detection>& detections) const {
  // Confidence saturates (the colour backend's at full_confidence_area_px), so among equally
  // confident detections the largest box wins: the nearest object of its class, the one to
  // grasp first when same-class objects stand farther away.
  constexpr float kSameConfidence = 1e-3f;
  int best = -1;
  for (int i = 0; i < static_cast<int>(detections.size()); ++i) {
    const Detection& d = detections[i];
    if (d.class_name != target_class_) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const Detection& b = detections[best];
    if (d.confidence > b.confidence + kSameConfidence ||
        (std::abs(d.confidence - b.confidence) <= kSameConfidence && BoxArea(d) > BoxArea(b))) {
      best = i;
    }
  }
  return best;
}

int TargetTracker::NearestInGate(const std::vector<Detection>& detections) const {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(detections.size()); ++i) {
    const Detection& d = detections[i];
    if (d.class_name != target_class_) continue;
    const double distance = std::hypot(d.center_u - last_u_, d.center_v - last_v_);
    if (distance <= config_.gate_px && distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

TrackResult TargetTracker::Update(const std::vector<Detection>& detections) {
  TrackResult result;
  int index = -1;
  if (tracking_) {
    index = NearestInGate(detections);
    // A much larger box of the class elsewhere: a nearer object came into view; start over on it.
    const int best = MostConfident(detections);
    if (index >= 0 && best >= 0 && best != index && config_.nearer_area_ratio > 0 &&
        BoxArea(detections[best]) > config_.nearer_area_ratio * BoxArea(detections[index]) &&
        detections[best].confidence + 1e-3f >= detections[index].confidence) {
      tracking_ = false;
    }
  }
  if (tracking_) {
    if (index < 0 && ++frames_since_seen_ >= config_.lost_after_frames) {
      tracking_ = false;
      result.lost_this_frame = true;
    }
  }
  if (!tracking_) {
    index = MostConfident(detections);
    if (index >= 0) {
      tracking_ = true;
      track_id_ = next_track_id_++;
    }
  }
  if (index >= 0) {
    frames_since_seen_ = 0;
    last_u_ = detections[index].center_u;
    last_v_ = detections[index].center_v;
  }
  result.seen = index >= 0;
  result.index = index;
  result.tracking = tracking_;
  const bool has_track = tracking_ || result.lost_this_frame;
  result.track_id = has_track ? track_id_ : -1;
  result.frames_since_seen = has_track ? frames_since_seen_ : 0;
  return result;
}

}  // namespace quadsag::perception
