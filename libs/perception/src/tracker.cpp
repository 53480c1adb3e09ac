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
  last_range_ = -1;
  has_last_p_W_ = false;
}

namespace {
double BoxArea(const Detection& d) {
  return (d.x_max - d.x_min) * (d.y_max - d.y_min);
}

// -1 for an unknown range.
double RangeOf(std::span<const double> ranges, int i) {
  if (i < 0 || i >= static_cast<int>(ranges.size())) return -1;
  const double r = ranges[static_cast<std::size_t>(i)];
  return std::isfinite(r) && r > 0 ? r : -1;
}
}  // namespace

int TargetTracker::NearestInRange(const std::vector<Detection>& detections,
                                  std::span<const double> ranges) const {
  int best = -1;
  double best_range = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(detections.size()); ++i) {
    if (detections[i].class_name != target_class_) continue;
    const double r = RangeOf(ranges, i);
    if (r > 0 && r < best_range) {
      best = i;
      best_range = r;
    }
  }
  return best;
}

int TargetTracker::NearestInSpace(const std::vector<Detection>& detections,
                                  std::span<const double> ranges,
                                  std::span<const Eigen::Vector3d> positions_W) const {
  if (!has_last_p_W_ || config_.gate_m <= 0) return -1;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(detections.size()); ++i) {
    if (detections[i].class_name != target_class_ || RangeOf(ranges, i) < 0 ||
        i >= static_cast<int>(positions_W.size()))
      continue;
    const double distance = (positions_W[static_cast<std::size_t>(i)] - last_p_W_).norm();
    if (distance <= config_.gate_m && distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

void TargetTracker::StartTrack() {
  tracking_ = true;
  track_id_ = next_track_id_++;
  last_range_ = -1;
  has_last_p_W_ = false;
}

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

TrackResult TargetTracker::Update(const std::vector<Detection>& detections,
                                  std::span<const double> ranges,
                                  std::span<const Eigen::Vector3d> positions_W) {
  TrackResult result;
  int index = -1;
  const int nearest = NearestInRange(detections, ranges);
  if (tracking_) {
    index = NearestInGate(detections);
    if (index < 0) index = NearestInSpace(detections, ranges, positions_W);
    // The track's range: this frame's, else the last one (it may be out of view for a moment).
    const double track_range = RangeOf(ranges, index) > 0 ? RangeOf(ranges, index) : last_range_;
    const int best = MostConfident(detections);
    if (nearest >= 0 && nearest != index && track_range > 0 &&
        RangeOf(ranges, nearest) < track_range - config_.nearer_margin) {
      // Another object of the class nearer in 3D: it is the one to grasp.
      tracking_ = false;
    } else if (index >= 0 && best >= 0 && best != index && RangeOf(ranges, index) < 0 &&
               RangeOf(ranges, best) < 0 && config_.nearer_area_ratio > 0 &&
               BoxArea(detections[best]) > config_.nearer_area_ratio * BoxArea(detections[index]) &&
               detections[best].confidence + 1e-3f >= detections[index].confidence) {
      // Without depth, a much larger box of the class elsewhere stands for a nearer object.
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
    index = nearest >= 0 ? nearest : MostConfident(detections);
    if (index >= 0) StartTrack();
  }
  if (index >= 0) {
    frames_since_seen_ = 0;
    last_u_ = detections[index].center_u;
    last_v_ = detections[index].center_v;
    if (RangeOf(ranges, index) > 0) {
      last_range_ = RangeOf(ranges, index);
      if (index < static_cast<int>(positions_W.size())) {
        last_p_W_ = positions_W[static_cast<std::size_t>(index)];
        has_last_p_W_ = true;
      }
    }
  }
  result.seen = index >= 0;
  result.index = index;
  result.range = RangeOf(ranges, index);
  result.tracking = tracking_;
  const bool has_track = tracking_ || result.lost_this_frame;
  result.track_id = has_track ? track_id_ : -1;
  result.frames_since_seen = has_track ? frames_since_seen_ : 0;
  return result;
}

}  // namespace quadsag::perception
