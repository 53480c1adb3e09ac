#pragma once
// A recorded run: an lcm-logger log read with lcm::LogFile and decoded with the generated message
// types into the compact time series that videos and plots need. Camera images are not kept in
// memory (a 90 s run carries ~700 MB of them); their positions in the file are, and
// CameraFrameReader fetches one frame at a time.
//
// Every series is sorted by utime (the robot clock; sim time in simulation). A log holding two
// runs of a reset simulator would interleave them; the viewer assumes one run per log.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/camera_frame_t.hpp"

namespace lcm {
class LogFile;
}

namespace quadsag::viz {

// ROBOT_STATE: what the third-person view and the base plots need.
struct RobotSample {
  int64_t utime = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_WB = Eigen::Quaterniond::Identity();
  std::array<double, 12> leg_q{};
  std::array<double, 7> arm_q{};
  double gripper_opening = 0;
};

// CAMERA: where the frame is in the file, not its pixels.
struct CameraIndexEntry {
  int64_t utime = 0;
  int64_t frame_id = 0;
  int64_t file_offset = 0;  // of the log event
  int width = 0;
  int height = 0;
};

struct Box {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // pixels
};

// DETECTIONS: the tracked target's box and the other boxes of one frame.
struct DetectionSample {
  int64_t utime = 0;  // of the camera frame
  int64_t frame_id = 0;
  int image_width = 0;
  int image_height = 0;
  std::string target_class;  // the class asked for
  bool has_target = false;   // a tracked target exists (it may not be seen in this frame)
  bool target_seen = false;  // has_target and frames_since_seen == 0 and its box is valid
  Box target_box;
  std::string target_label;  // class of the target's detection
  double target_confidence = 0;
  std::vector<Box> other_boxes;
};

struct PhaseSample {
  int64_t utime = 0;
  std::string phase;
};

// ARM_STATUS.
struct ArmSample {
  int64_t utime = 0;
  bool target_visible = false;
  Eigen::Vector2d image_error_px = Eigen::Vector2d::Zero();
  double image_error_norm = 0;
  Eigen::Vector3d p_B_wrist = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_ee = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_ee = Eigen::Vector3d::Zero();
  double ee_object_distance = 0;
  double yaw_error = 0;
};

struct ObjectPose {
  std::string name;
  std::string class_name;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_W = Eigen::Quaterniond::Identity();
  bool is_static = false;
};

// SIM_TRUTH (simulation only).
struct TruthSample {
  int64_t utime = 0;
  std::vector<ObjectPose> objects;
  std::string target_name;
  double target_lift = 0;
  bool object_lifted = false;
  bool object_held = false;
  bool robot_fallen = false;
  // Index of the target in objects, or -1.
  int TargetIndex() const;
};

struct SagSample {
  int64_t utime = 0;
  int32_t arm_units = 0;
  int32_t base_units = 0;
};

struct ChannelCount {
  int64_t events = 0;
  int64_t decode_errors = 0;  // events that did not decode as the channel's type
};

struct RunLog {
  std::string path;
  std::vector<RobotSample> robot;
  std::vector<CameraIndexEntry> camera;
  std::vector<DetectionSample> detections;
  std::vector<PhaseSample> phases;
  std::vector<ArmSample> arm;
  std::vector<TruthSample> truth;
  std::vector<SagSample> sag;
  std::map<std::string, ChannelCount> channels;  // every channel in the log
  std::string scenario_name;                     // as SIM_TRUTH reports it, if any
  int64_t events = 0;
  // The file did not end on an event boundary (a log cut short, e.g. lcm-logger killed hard):
  // reading stopped at byte truncated_at of file_size. What came before is usable.
  bool truncated = false;
  int64_t truncated_at = 0;
  int64_t file_size = 0;

  // First and last utime over every decoded message (0, 0 when there is none).
  int64_t FirstUtime() const;
  int64_t LastUtime() const;
  // Human-readable summary of the decode problems and truncation (empty when there are none).
  std::string Warnings() const;
};

// Reads and decodes the whole log. Returns false with *error set when the file is missing, not
// readable, empty or not an LCM log; a log cut short is read up to the cut (RunLog::truncated).
bool LoadRunLog(const std::string& path, RunLog* log, std::string* error);

// Random access to the CAMERA frames of a log (one lcm::LogFile of its own).
class CameraFrameReader {
 public:
  CameraFrameReader();
  ~CameraFrameReader();
  bool Open(const std::string& path, std::string* error);
  // Decodes the frame at entry.file_offset into *frame.
  bool Read(const CameraIndexEntry& entry, camera_frame_t* frame, std::string* error);

 private:
  std::unique_ptr<lcm::LogFile> file_;
};

// Index of the sample whose utime is nearest to `utime` in a utime-sorted series, or -1 if empty.
template <class T>
int NearestIndex(const std::vector<T>& series, int64_t utime) {
  if (series.empty()) return -1;
  size_t lo = 0, hi = series.size();
  while (lo < hi) {  // first sample with utime >= the query
    const size_t mid = (lo + hi) / 2;
    if (series[mid].utime < utime)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == series.size()) return static_cast<int>(lo - 1);
  if (lo > 0 && utime - series[lo - 1].utime <= series[lo].utime - utime)
    return static_cast<int>(lo - 1);
  return static_cast<int>(lo);
}

// Index of the last sample with utime <= `utime`, or -1 when there is none.
template <class T>
int LatestIndexAtOrBefore(const std::vector<T>& series, int64_t utime) {
  size_t lo = 0, hi = series.size();
  while (lo < hi) {  // first sample with utime > the query
    const size_t mid = (lo + hi) / 2;
    if (series[mid].utime <= utime)
      lo = mid + 1;
    else
      hi = mid;
  }
  return static_cast<int>(lo) - 1;
}

}  // namespace quadsag::viz
