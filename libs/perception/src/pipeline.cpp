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
  result->track = tracker_.Update(result->detections);
  result->target_3d_valid = false;
  result->target_depth = 0;
  result->target_center_norm.setZero();
  result->p_C_target.setZero();
  result->p_W_target.setZero();
  if (!result->track.seen) return true;

  const Detection& target = result->detections[result->track.index];
  // The box centre, not the blob centroid: it is what IBVS servoes and what the box core
  // around it measures.
  const double u = 0.5 * (target.x_min + target.x_max);
  const double v = 0.5 * (target.y_min + target.y_max);
  result->target_center_norm = NormalisedCoordinates(frame.color_intrinsics, u, v);
  const auto depth = depth_.Estimate(frame.depth, frame.depth_intrinsics, frame.color_intrinsics,
                                     target, frame.depth_min, frame.depth_max);
  if (!depth) return true;
  result->target_3d_valid = true;
  result->target_depth = depth->depth;
  result->p_C_target = BackProject(frame.color_intrinsics, u, v, depth->depth);
  // The camera sees the near surface; push the point along the ray to the object's centre by
  // the class's configured half-thickness (0 when unknown).
  const auto offset = config_.depth.surface_to_centre.find(target.class_name);
  if (offset != config_.depth.surface_to_centre.end() && result->p_C_target.norm() > 0)
    result->p_C_target += offset->second * result->p_C_target.normalized();
  result->p_W_target = CameraToWorld(frame.p_WC, frame.quat_WC, result->p_C_target);
  return true;
}

}  // namespace quadsag::perception
