#pragma once
// Pinhole camera model, optical-frame poses and per-pixel rays.
//
// Pixel convention (OpenCV/ROS): pixel (u, v) is centred at image coordinates (u, v), so a point
// p_C in the optical frame C (z forward, x right, y down) lands at
//   u = fx * x / z + cx,  v = fy * y / z + cy.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace quadsag::render {

// Everything about a camera that does not change from frame to frame.
struct CameraModel {
  int width = 424;
  int height = 240;
  double fx = 212.0;
  double fy = 212.0;
  double cx = 211.5;
  double cy = 119.5;
  // Surfaces nearer than near_clip or farther than far_clip are not drawn at all (m, along z).
  double near_clip = 0.02;
  double far_clip = 50.0;
  // Depth sensor range: surfaces outside it still show in RGB but read 0 in the depth image.
  double depth_min = 0.18;
  double depth_max = 5.0;

  bool IsValid(std::string* error) const;
  // Same width, height and intrinsics (what the per-pixel rays depend on).
  bool SameIntrinsics(const CameraModel& other) const;
};

// Model with square pixels, the principal point at the image centre and a horizontal field of
// view (rad), for third-person video cameras.
CameraModel ModelFromHorizontalFov(int width, int height, double horizontal_fov);

struct Camera {
  CameraModel model;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  // optical frame in the world
};

// Optical frame at `eye` looking at `target`, image "up" towards `up` (y_C points away from it).
// Returns nullopt (with *error set) when eye == target, up is ~parallel to the view direction, or
// an input is not finite.
std::optional<Eigen::Isometry3d> LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                        const Eigen::Vector3d& up, std::string* error = nullptr);

// Pixel coordinates of p_C, or nullopt when p_C is not in front of the camera (z <= 0).
std::optional<Eigen::Vector2d> Project(const CameraModel& model, const Eigen::Vector3d& p_C);

// Per-pixel rays for one set of intrinsics, expanded once and reused across frames. The ray of
// pixel (u, v) is (x(u), y(v), 1) in the optical frame: a point at parameter t along it has
// depth z = t, which is what the renderer's z-buffer stores.
class PixelRays {
 public:
  // Storage for images up to max_width x max_height (allocates here only).
  PixelRays(int max_width, int max_height);

  // Recomputes the rays when the intrinsics differ from the last call; no allocation. Returns
  // false if the model is bigger than the maximum size.
  bool Update(const CameraModel& model);

  double x(int u) const { return x_[static_cast<size_t>(u)]; }
  double y(int v) const { return y_[static_cast<size_t>(v)]; }
  const double* xs() const { return x_.data(); }
  const double* ys() const { return y_.data(); }
  // Unit-length direction of the ray through pixel (u, v), in the optical frame.
  Eigen::Vector3d UnitDirection(int u, int v) const {
    return Eigen::Vector3d(x(u), y(v), 1.0).normalized();
  }
  int max_width() const { return static_cast<int>(x_.size()); }
  int max_height() const { return static_cast<int>(y_.size()); }

 private:
  std::vector<double> x_;
  std::vector<double> y_;
  CameraModel model_;
  bool valid_ = false;
};

}  // namespace quadsag::render
