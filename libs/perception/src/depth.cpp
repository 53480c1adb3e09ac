#include "quadsag/perception/depth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace quadsag::perception {

std::optional<BoxDepth> DepthEstimator::Estimate(const DepthImageView& depth,
                                                 const PinholeIntrinsics& depth_intrinsics,
                                                 const PinholeIntrinsics& color_intrinsics,
                                                 const Detection& box, double depth_min,
                                                 double depth_max) {
  if (depth.data == nullptr || depth.width <= 0 || depth.height <= 0) return std::nullopt;
  if (color_intrinsics.fx <= 0 || color_intrinsics.fy <= 0) return std::nullopt;
  // Colour pixel -> ray -> depth pixel (both cameras share the optical frame when registered).
  const auto to_depth_u = [&](double u) {
    return (u - color_intrinsics.cx) / color_intrinsics.fx * depth_intrinsics.fx +
           depth_intrinsics.cx;
  };
  const auto to_depth_v = [&](double v) {
    return (v - color_intrinsics.cy) / color_intrinsics.fy * depth_intrinsics.fy +
           depth_intrinsics.cy;
  };
  const double cu = 0.5 * (box.x_min + box.x_max), cv = 0.5 * (box.y_min + box.y_max);
  const double half_w = 0.5 * config_.core_fraction * (box.x_max - box.x_min);
  const double half_h = 0.5 * config_.core_fraction * (box.y_max - box.y_min);
  const int u0 = std::max(0, static_cast<int>(std::lround(to_depth_u(cu - half_w))));
  const int u1 = std::min(depth.width - 1, static_cast<int>(std::lround(to_depth_u(cu + half_w))));
  const int v0 = std::max(0, static_cast<int>(std::lround(to_depth_v(cv - half_h))));
  const int v1 = std::min(depth.height - 1, static_cast<int>(std::lround(to_depth_v(cv + half_h))));
  if (u1 < u0 || v1 < v0) return std::nullopt;

  const auto lo = static_cast<uint16_t>(std::clamp(std::ceil(depth_min * 1000), 1.0, 65535.0));
  const auto hi = static_cast<uint16_t>(std::clamp(std::floor(depth_max * 1000), 0.0, 65535.0));
  samples_.clear();
  for (int v = v0; v <= v1; ++v) {
    const uint8_t* row = depth.data + static_cast<std::size_t>(v) * depth.width * 2;
    for (int u = u0; u <= u1; ++u) {
      const uint16_t mm = static_cast<uint16_t>(row[2 * u] | (row[2 * u + 1] << 8));
      if (mm >= lo && mm <= hi) samples_.push_back(mm);
    }
  }
  BoxDepth result;
  result.core_pixels = (u1 - u0 + 1) * (v1 - v0 + 1);
  result.valid_pixels = static_cast<int>(samples_.size());
  if (samples_.empty() || result.valid_pixels < config_.min_valid_fraction * result.core_pixels)
    return std::nullopt;
  const auto middle = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.size() / 2);
  std::nth_element(samples_.begin(), middle, samples_.end());
  result.depth = 1e-3 * *middle;
  return result;
}

Eigen::Vector3d BackProject(const PinholeIntrinsics& k, double u, double v, double z) {
  const Eigen::Vector2d xy = NormalisedCoordinates(k, u, v);
  return Eigen::Vector3d(xy.x() * z, xy.y() * z, z);
}

Eigen::Vector2d NormalisedCoordinates(const PinholeIntrinsics& k, double u, double v) {
  return Eigen::Vector2d((u - k.cx) / k.fx, (v - k.cy) / k.fy);
}

Eigen::Vector3d CameraToWorld(const Eigen::Vector3d& p_WC, const Eigen::Quaterniond& quat_WC,
                              const Eigen::Vector3d& p_C) {
  return p_WC + quat_WC.normalized() * p_C;
}

}  // namespace quadsag::perception
