#include "quadsag/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"

namespace quadsag::render {

using internal::Fail;
using internal::Num;

namespace {

// Largest depth the uint16 millimetre image can hold.
constexpr double kMaxEncodableDepth = 65.535;

}  // namespace

bool CameraModel::IsValid(std::string* error) const {
  if (width <= 0 || height <= 0) {
    return Fail(error, "camera image size must be positive, got " + std::to_string(width) + "x" +
                           std::to_string(height));
  }
  if (!std::isfinite(fx) || fx <= 0.0 || !std::isfinite(fy) || fy <= 0.0) {
    return Fail(error, "camera focal lengths must be positive and finite, got fx " + Num(fx) +
                           ", fy " + Num(fy));
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    return Fail(error,
                "camera principal point must be finite, got cx " + Num(cx) + ", cy " + Num(cy));
  }
  if (!std::isfinite(near_clip) || near_clip <= 0.0) {
    return Fail(error, "camera near clip must be positive and finite, got " + Num(near_clip));
  }
  if (!std::isfinite(far_clip) || far_clip <= near_clip) {
    return Fail(error, "camera far clip must be finite and greater than the near clip " +
                           Num(near_clip) + ", got " + Num(far_clip));
  }
  if (!std::isfinite(depth_min) || depth_min < 0.0) {
    return Fail(error, "camera depth_min must be non-negative and finite, got " + Num(depth_min));
  }
  if (!std::isfinite(depth_max) || depth_max <= depth_min) {
    return Fail(error, "camera depth_max must be finite and greater than depth_min " +
                           Num(depth_min) + ", got " + Num(depth_max));
  }
  if (depth_max > kMaxEncodableDepth) {
    return Fail(error, "camera depth_max " + Num(depth_max) +
                           " m does not fit the uint16 millimetre depth image (at most 65.535)");
  }
  return true;
}

bool CameraModel::SameIntrinsics(const CameraModel& other) const {
  return width == other.width && height == other.height && fx == other.fx && fy == other.fy &&
         cx == other.cx && cy == other.cy;
}

CameraModel ModelFromHorizontalFov(int width, int height, double horizontal_fov) {
  CameraModel model;
  model.width = width;
  model.height = height;
  model.fx = 0.5 * width / std::tan(0.5 * horizontal_fov);
  model.fy = model.fx;
  model.cx = 0.5 * (width - 1);
  model.cy = 0.5 * (height - 1);
  return model;
}

std::optional<Eigen::Isometry3d> LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                        const Eigen::Vector3d& up, std::string* error) {
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite()) {
    Fail(error, "LookAt: eye, target and up must be finite");
    return std::nullopt;
  }
  const Eigen::Vector3d forward = target - eye;
  if (!forward.allFinite() || forward.stableNorm() > 1e150) {
    Fail(error, "LookAt: eye and target are too far apart");
    return std::nullopt;
  }
  if (forward.norm() < 1e-9) {
    Fail(error, "LookAt: eye and target coincide");
    return std::nullopt;
  }
  const Eigen::Vector3d z_C = forward.normalized();
  const Eigen::Vector3d right = z_C.cross(up);
  // sin(angle between up and the view direction) below ~1e-6: the roll is undefined.
  if (up.stableNorm() < 1e-9 || up.stableNorm() > 1e150 ||
      right.stableNorm() < 1e-6 * up.stableNorm()) {
    Fail(error, "LookAt: up is zero, huge or parallel to the view direction");
    return std::nullopt;
  }
  const Eigen::Vector3d x_C = right.stableNormalized();
  const Eigen::Vector3d y_C = z_C.cross(x_C);  // points "down" in the image
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x_C;
  X_WC.linear().col(1) = y_C;
  X_WC.linear().col(2) = z_C;
  X_WC.translation() = eye;
  return X_WC;
}

std::optional<Eigen::Vector2d> Project(const CameraModel& model, const Eigen::Vector3d& p_C) {
  if (!(p_C.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(model.fx * p_C.x() / p_C.z() + model.cx,
                         model.fy * p_C.y() / p_C.z() + model.cy);
}

PixelRays::PixelRays(int max_width, int max_height)
    : x_(static_cast<size_t>(std::max(max_width, 0)), 0.0),
      y_(static_cast<size_t>(std::max(max_height, 0)), 0.0) {}

bool PixelRays::Update(const CameraModel& model) {
  if (model.width > max_width() || model.height > max_height()) return false;
  if (valid_ && model_.SameIntrinsics(model)) return true;
  for (int u = 0; u < model.width; ++u) x_[static_cast<size_t>(u)] = (u - model.cx) / model.fx;
  for (int v = 0; v < model.height; ++v) y_[static_cast<size_t>(v)] = (v - model.cy) / model.fy;
  model_ = model;
  valid_ = true;
  return true;
}

}  // namespace quadsag::render
