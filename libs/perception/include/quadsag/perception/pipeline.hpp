#pragma once
// The whole per-frame step of the detector process, without I/O: detect (colour or YOLO),
// track the requested class, and locate the target in 3D. The process only converts messages.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/perception/color_detector.hpp"
#include "quadsag/perception/config.hpp"
#include "quadsag/perception/depth.hpp"
#include "quadsag/perception/tracker.hpp"
#include "quadsag/perception/types.hpp"
#include "quadsag/perception/yolo_detector.hpp"

namespace quadsag::perception {

struct FrameInput {
  ColorImageView color;
  PinholeIntrinsics color_intrinsics;
  DepthImageView depth;  // registered to colour unless depth_intrinsics differ
  PinholeIntrinsics depth_intrinsics;
  double depth_min = 0;  // m
  double depth_max = 0;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_WC = Eigen::Quaterniond::Identity();
  // Camera in the robot's base frame B (from the joint encoders): ranges are then horizontal
  // distances from the base; without it, distances from the camera.
  bool has_base_pose = false;
  Eigen::Vector3d p_BC = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat_BC = Eigen::Quaterniond::Identity();
};

struct FrameResult {
  std::vector<Detection> detections;
  TrackResult track;
  Eigen::Vector2d target_center_norm = Eigen::Vector2d::Zero();
  bool target_3d_valid = false;
  double target_depth = 0;  // m along the optical axis
  Eigen::Vector3d p_C_target = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_target = Eigen::Vector3d::Zero();
  // Per detection: distance from the robot (m) of those of the target class with a valid depth,
  // -1 otherwise. The tracker takes the nearest.
  std::vector<double> ranges;
};

class DetectionPipeline {
 public:
  // Builds the configured backend (loading the model for yolo); nullptr with *error.
  static std::unique_ptr<DetectionPipeline> Create(const DetectorConfig& config,
                                                   std::string* error);

  void SetTargetClass(const std::string& target_class) { tracker_.SetTargetClass(target_class); }
  const std::string& target_class() const { return tracker_.target_class(); }
  // Names the backend can detect.
  const std::vector<std::string>& class_names() const { return class_names_; }
  bool KnowsClass(const std::string& name) const;

  // Fills *result; false with *error when the frame cannot be processed (the tracker is then
  // left unchanged).
  bool Process(const FrameInput& frame, FrameResult* result, std::string* error);

 private:
  explicit DetectionPipeline(const DetectorConfig& config);

  DetectorConfig config_;
  std::unique_ptr<ColorDetector> color_;
  std::unique_ptr<YoloDetector> yolo_;
  TargetTracker tracker_;
  DepthEstimator depth_;
  std::vector<std::string> class_names_;
  std::vector<double> depths_;             // per detection, m along the axis (0: none)
  std::vector<Eigen::Vector3d> points_C_;  // per detection, the object's centre in C
  std::vector<Eigen::Vector3d> points_W_;  // ... and in the world
};

}  // namespace quadsag::perception
