#pragma once
// From a box and a registered depth image to a 3D target: a robust depth (median of the valid
// measurements in the box core, which ignores missing pixels and a minority of background), then
// pinhole back-projection of the box centre into the optical frame C (z forward, x right,
// y down), then into the world with the frame's camera pose X_WC.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "quadsag/perception/config.hpp"
#include "quadsag/perception/types.hpp"

namespace quadsag::perception {

struct BoxDepth {
  double depth = 0;  // m along the optical axis
  int valid_pixels = 0;
  int core_pixels = 0;
};

class DepthEstimator {
 public:
  explicit DepthEstimator(DepthConfig config) : config_(config) {}

  // Median depth in the centred `core_fraction` of `box` (colour-image pixels). The box is
  // mapped into the depth image through both intrinsics, so depth may have another resolution.
  // Measurements outside [depth_min, depth_max] (m) are invalid. nullopt when too few are valid.
  std::optional<BoxDepth> Estimate(const DepthImageView& depth,
                                   const PinholeIntrinsics& depth_intrinsics,
                                   const PinholeIntrinsics& color_intrinsics, const Detection& box,
                                   double depth_min, double depth_max);

 private:
  DepthConfig config_;
  std::vector<uint16_t> samples_;  // reused
};

// p_C of the pixel (u, v) at optical-axis depth z.
Eigen::Vector3d BackProject(const PinholeIntrinsics& k, double u, double v, double z);

// Normalised image coordinates ((u - cx) / fx, (v - cy) / fy).
Eigen::Vector2d NormalisedCoordinates(const PinholeIntrinsics& k, double u, double v);

// p_W = p_WC + R_WC p_C, with quat_WC as w, x, y, z.
Eigen::Vector3d CameraToWorld(const Eigen::Vector3d& p_WC, const Eigen::Quaterniond& quat_WC,
                              const Eigen::Vector3d& p_C);

}  // namespace quadsag::perception
