#pragma once
// Point-cloud stages that use PCL (voxel grid, outlier removal, normals, kd-tree neighbourhoods).
// PCL types stay inside cloud_processing.cpp: this header speaks Eigen only.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/grasping/params.hpp"

namespace quadsag::grasping::internal {

struct ProcessedCloud {
  Eigen::Matrix3Xf points;     // object, filtered, in W
  Eigen::Matrix3Xf normals;    // unit, oriented towards the camera
  Eigen::Matrix3Xf obstacles;  // downsampled obstacle points in W
};

// Local reference frame at a sample point (GPD's): the averaged normal, the curvature axis (the
// direction along which the normals vary least: a cylinder's axis) and their cross product.
struct LocalFrame {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  bool planar = false;  // normals barely vary: the axis is arbitrary in the tangent plane
};

class CloudProcessor {
 public:
  CloudProcessor();
  ~CloudProcessor();
  CloudProcessor(const CloudProcessor&) = delete;
  CloudProcessor& operator=(const CloudProcessor&) = delete;

  // Filters the object and obstacle clouds and estimates the object's normals. Returns false
  // with *why when fewer than `min_points` object points with a normal remain.
  bool Process(const std::vector<Eigen::Vector3f>& object_W,
               const std::vector<Eigen::Vector3f>& obstacles_W, const Eigen::Vector3d& p_W_camera,
               const FilterParams& filter, const NormalParams& normals, int min_points,
               ProcessedCloud* out, double* filter_ms, double* normals_ms, std::string* why);

  // Local frames at the given indices of the last processed cloud.
  void Frames(const ProcessedCloud& cloud, const std::vector<int>& samples, double radius,
              std::vector<LocalFrame>* frames);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsag::grasping::internal
