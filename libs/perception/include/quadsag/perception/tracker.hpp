#pragma once
// Keeps one target across frames (the thesis' rule): among detections of the requested class,
// the first frame picks the most confident; afterwards the detection whose centre is nearest to
// the track's last centre, within a gate, continues the track. A track with no detection in its
// gate for `lost_after_frames` frames is lost, and the next detection starts a new track id.
//
// With ranges (each detection's distance from the robot, from depth), the nearest object of the
// class is the target: a new track starts on the nearest one with a range, and a tracked object
// gives way to another one nearer by more than `nearer_margin`, never to a farther one, however
// large, confident or early it was. With world positions too, a detection within `gate_m` of the
// track's last position continues the track when none is in the image gate (the camera turns
// faster than the gate allows while searching or servoing).
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "quadsag/perception/config.hpp"
#include "quadsag/perception/types.hpp"

namespace quadsag::perception {

struct TrackResult {
  bool seen = false;  // the target is in this frame's detections, at `index`
  int index = -1;
  bool tracking = false;      // a track exists (seen now or within the last frames)
  int64_t track_id = -1;      // -1 before the first track
  int frames_since_seen = 0;  // 0 when seen in this frame
  bool lost_this_frame = false;
  double range = -1;  // m, the target's range when seen with one, else -1
};

class TargetTracker {
 public:
  explicit TargetTracker(TrackerConfig config, std::string target_class = "");

  // Switching class ends the current track (a new id starts with the next detection).
  void SetTargetClass(const std::string& target_class);
  const std::string& target_class() const { return target_class_; }
  void Reset();

  // ranges[i]: distance of detections[i] from the robot (m); <= 0 or not finite, or i past the
  // end: unknown (no valid depth). Empty: image rules only. positions_W[i]: its position in the
  // world, used where its range is known (may be empty).
  TrackResult Update(const std::vector<Detection>& detections, std::span<const double> ranges = {},
                     std::span<const Eigen::Vector3d> positions_W = {});

  const TrackerConfig& config() const { return config_; }

 private:
  int MostConfident(const std::vector<Detection>& detections) const;
  // The detection of the class with the smallest known range, -1 when none has one.
  int NearestInRange(const std::vector<Detection>& detections,
                     std::span<const double> ranges) const;
  int NearestInGate(const std::vector<Detection>& detections) const;
  // The detection of the class with a known position nearest to the track's last one, within
  // gate_m; -1 when none.
  int NearestInSpace(const std::vector<Detection>& detections, std::span<const double> ranges,
                     std::span<const Eigen::Vector3d> positions_W) const;
  void StartTrack();

  TrackerConfig config_;
  std::string target_class_;
  bool tracking_ = false;
  int64_t track_id_ = -1;
  int64_t next_track_id_ = 1;
  int frames_since_seen_ = 0;
  double last_u_ = 0;
  double last_v_ = 0;
  double last_range_ = -1;  // m, the track's last known range (-1: none)
  bool has_last_p_W_ = false;
  Eigen::Vector3d last_p_W_ = Eigen::Vector3d::Zero();
};

}  // namespace quadsag::perception
