#include "quadsag/perception/pipeline.hpp"

#include <algorithm>

namespace quadsag::perception {

DetectionPipeline::DetectionPipeline(const DetectorConfig& config)
    : config_(config), tracker_(config.tracker, config.default_target), depth_(config.depth) {}

std::unique_ptr<DetectionPipeline> DetectionPipeline::Create(const DetectorConfig& config,
                                                             std::string* error) {
  std::string why;
  if (!config.IsValid(&why)) {
    if (error) *error = "detector config: " + why;
    return nullptr;
  }
  std::unique_ptr<DetectionPipeline> pipeline(new DetectionPipeline(config));
  if (config.backend == "yolo") {
    pipeline->yolo_ = YoloDetector::Load(*config.yolo, error);
    if (!pipeline->yolo_) return nullptr;
    pipeline->class_names_ = pipeline->yolo_->class_names();
  } else {
    pipeline->color_ = ColorDetector::Create(config.color, error);
    if (!pipeline->color_) return nullptr;
    for (const auto& c : config.color.classes) pipeline->class_names_.push_back(c.name);
  }
  return pipeline;
}

bool DetectionPipeline::KnowsClass(const std::string& name) const {
  return std::find(class_names_.begin(), class_names_.end(), name) != class_names_.end();
}

bool DetectionPipeline::Process(const FrameInput& frame, FrameResult* result, std::string* error) {
  const bool detected = color_ ? color_->Detect(frame.color, &result->detections, error)
                               : yolo_->Detect(frame.color, &result->detections, error);
  if (!detected) return false;
  // Every detection of the target class is located, so the tracker can take the nearest.
  const std::size_t n = result->detections.size();
  result->ranges.assign(n, -1.0);
  depths_.assign(n, 0.0);
  points_C_.resize(n);
  points_W_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Detection& d = result->detections[i];
    if (d.class_name != tracker_.target_class()) continue;
    const auto depth = depth_.Estimate(frame.depth, frame.depth_intrinsics, frame.color_intrinsics,
                                       d, frame.depth_min, frame.depth_max);
    if (!depth) continue;
    // The box centre, not the blob centroid: it is what IBVS servoes and what the box core
    // around it measures.
    const double u = 0.5 * (d.x_min + d.x_max);
    const double v = 0.5 * (d.y_min + d.y_max);
    Eigen::Vector3d p_C = BackProject(frame.color_intrinsics, u, v, depth->depth);
    // The camera sees the near surface; push the point along the ray to the object's centre by
    // the class's configured half-thickness (0 when unknown).
    const auto offset = config_.depth.surface_to_centre.find(d.class_name);
    if (offset != config_.depth.surface_to_centre.end() && p_C.norm() > 0)
      p_C += offset->second * p_C.normalized();
    depths_[i] = depth->depth;
    points_C_[i] = p_C;
    points_W_[i] = CameraToWorld(frame.p_WC, frame.quat_WC, p_C);
    // Horizontal distance from the base: what the robot walks; from the camera without B.
    result->ranges[i] = frame.has_base_pose
                            ? (frame.p_BC + frame.quat_BC.normalized() * p_C).head<2>().norm()
                            : p_C.norm();
  }
  result->track = tracker_.Update(result->detections, result->ranges, points_W_);
  result->target_3d_valid = false;
  result->target_depth = 0;
  result->target_center_norm.setZero();
  result->p_C_target.setZero();
  result->p_W_target.setZero();
  if (!result->track.seen) return true;

  const auto i = static_cast<std::size_t>(result->track.index);
  const Detection& target = result->detections[i];
  result->target_center_norm =
      NormalisedCoordinates(frame.color_intrinsics, 0.5 * (target.x_min + target.x_max),
                            0.5 * (target.y_min + target.y_max));
  if (depths_[i] <= 0) return true;
  result->target_3d_valid = true;
  result->target_depth = depths_[i];
  result->p_C_target = points_C_[i];
  result->p_W_target = points_W_[i];
  return true;
}

}  // namespace quadsag::perception
