// The only translation unit that includes PCL (slow to compile; keep it that way).
#include "cloud_processing.hpp"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>

namespace quadsag::grasping::internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void ToPcl(const std::vector<Eigen::Vector3f>& in, Cloud* out) {
  out->clear();
  out->reserve(in.size());
  for (const Eigen::Vector3f& p : in) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  out->width = static_cast<uint32_t>(out->size());
  out->height = 1;
  out->is_dense = true;
}

}  // namespace

struct CloudProcessor::Impl {
  Cloud::Ptr raw{new Cloud};
  Cloud::Ptr voxel{new Cloud};
  Cloud::Ptr clean{new Cloud};
  Cloud::Ptr obstacle_raw{new Cloud};
  Cloud::Ptr obstacle_voxel{new Cloud};
  Cloud::Ptr kept{new Cloud};  // points with a valid normal: the kd-tree's cloud
  pcl::PointCloud<pcl::Normal>::Ptr normals{new pcl::PointCloud<pcl::Normal>};
  pcl::VoxelGrid<pcl::PointXYZ> voxel_grid;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> statistical;
  pcl::RadiusOutlierRemoval<pcl::PointXYZ> radius;
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> normal_estimation;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::search::KdTree<pcl::PointXYZ>::Ptr kept_tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::Indices neighbours;
  std::vector<float> distances;

  void Downsample(const Cloud::Ptr& in, double leaf, Cloud::Ptr* out) {
    if (leaf <= 0) {
      *out = in;
      return;
    }
    const float l = static_cast<float>(leaf);
    voxel_grid.setLeafSize(l, l, l);
    voxel_grid.setInputCloud(in);
    voxel_grid.filter(**out);
  }
};

CloudProcessor::CloudProcessor() : impl_(std::make_unique<Impl>()) {}
CloudProcessor::~CloudProcessor() = default;

bool CloudProcessor::Process(const std::vector<Eigen::Vector3f>& object_W,
                             const std::vector<Eigen::Vector3f>& obstacles_W,
                             const Eigen::Vector3d& p_W_camera, const FilterParams& filter,
                             const NormalParams& normal_params, int min_points, ProcessedCloud* out,
                             double* filter_ms, double* normals_ms, std::string* why) {
  Impl& s = *impl_;
  const auto start = std::chrono::steady_clock::now();
  ToPcl(object_W, s.raw.get());
  Cloud::Ptr downsampled = s.voxel;
  s.Downsample(s.raw, filter.voxel_size, &downsampled);
  Cloud::Ptr cleaned = downsampled;
  if (filter.outlier_method == "statistical" &&
      static_cast<int>(downsampled->size()) > filter.statistical_neighbours) {
    s.statistical.setInputCloud(downsampled);
    s.statistical.setMeanK(filter.statistical_neighbours);
    s.statistical.setStddevMulThresh(filter.statistical_std_ratio);
    s.statistical.filter(*s.clean);
    cleaned = s.clean;
  } else if (filter.outlier_method == "radius" && !downsampled->empty()) {
    s.radius.setInputCloud(downsampled);
    s.radius.setRadiusSearch(filter.radius);
    s.radius.setMinNeighborsInRadius(filter.radius_min_neighbours);
    s.radius.filter(*s.clean);
    cleaned = s.clean;
  }
  ToPcl(obstacles_W, s.obstacle_raw.get());
  Cloud::Ptr obstacles = s.obstacle_voxel;
  if (!s.obstacle_raw->empty())
    s.Downsample(s.obstacle_raw, filter.obstacle_voxel_size, &obstacles);
  else
    obstacles = s.obstacle_raw;
  *filter_ms = MsSince(start);

  const auto normals_start = std::chrono::steady_clock::now();
  if (static_cast<int>(cleaned->size()) < min_points) {
    *normals_ms = 0;
    if (why)
      *why = "too few object points after filtering (" + std::to_string(cleaned->size()) + " < " +
             std::to_string(min_points) + ")";
    return false;
  }
  s.tree->setInputCloud(cleaned);
  s.normal_estimation.setInputCloud(cleaned);
  s.normal_estimation.setSearchMethod(s.tree);
  s.normal_estimation.setRadiusSearch(normal_params.radius);
  s.normal_estimation.setNumberOfThreads(static_cast<unsigned>(normal_params.threads));
  s.normal_estimation.setViewPoint(static_cast<float>(p_W_camera.x()),
                                   static_cast<float>(p_W_camera.y()),
                                   static_cast<float>(p_W_camera.z()));
  s.normal_estimation.compute(*s.normals);

  // Keep the points whose neighbourhood gave a normal.
  int count = 0;
  for (const pcl::Normal& n : s.normals->points)
    if (std::isfinite(n.normal_x) && std::isfinite(n.normal_y) && std::isfinite(n.normal_z))
      ++count;
  out->points.resize(3, count);
  out->normals.resize(3, count);
  s.kept->clear();
  s.kept->reserve(count);
  int j = 0;
  for (std::size_t i = 0; i < cleaned->size(); ++i) {
    const pcl::Normal& n = s.normals->points[i];
    if (!(std::isfinite(n.normal_x) && std::isfinite(n.normal_y) && std::isfinite(n.normal_z)))
      continue;
    const pcl::PointXYZ& p = cleaned->points[i];
    out->points.col(j) << p.x, p.y, p.z;
    out->normals.col(j) = Eigen::Vector3f(n.normal_x, n.normal_y, n.normal_z).normalized();
    s.kept->push_back(p);
    ++j;
  }
  s.kept->width = static_cast<uint32_t>(s.kept->size());
  s.kept->height = 1;
  out->obstacles.resize(3, static_cast<Eigen::Index>(obstacles->size()));
  for (std::size_t i = 0; i < obstacles->size(); ++i) {
    const pcl::PointXYZ& p = obstacles->points[i];
    out->obstacles.col(static_cast<Eigen::Index>(i)) << p.x, p.y, p.z;
  }
  if (count < min_points) {
    *normals_ms = MsSince(normals_start);
    if (why)
      *why = "too few object points with a normal (" + std::to_string(count) + " < " +
             std::to_string(min_points) + ")";
    return false;
  }
  s.kept_tree->setInputCloud(s.kept);
  *normals_ms = MsSince(normals_start);
  return true;
}

void CloudProcessor::Frames(const ProcessedCloud& cloud, const std::vector<int>& samples,
                            double radius, std::vector<LocalFrame>* frames) {
  Impl& s = *impl_;
  frames->resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const int index = samples[k];
    LocalFrame& f = (*frames)[k];
    f.point = cloud.points.col(index).cast<double>();
    s.kept_tree->radiusSearch(s.kept->points[index], radius, s.neighbours, s.distances);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto i : s.neighbours) {
      const Eigen::Vector3d n = cloud.normals.col(i).cast<double>();
      scatter += n * n.transpose();
      mean += n;
    }
    if (s.neighbours.empty()) {
      mean = cloud.normals.col(index).cast<double>();
      scatter = mean * mean.transpose();
    }
    f.normal = mean.normalized();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    // Eigenvalues ascending: the smallest belongs to the direction the normals never take.
    const Eigen::Vector3d values = eig.eigenvalues() / std::max(1.0, scatter.trace());
    Eigen::Vector3d axis = eig.eigenvectors().col(0);
    f.planar = values(1) < 0.01;
    if (f.planar) {
      // Arbitrary in the tangent plane: prefer the world's vertical, else the world's x.
      axis = Eigen::Vector3d::UnitZ();
      if (std::abs(axis.dot(f.normal)) > 0.9) axis = Eigen::Vector3d::UnitX();
    }
    axis -= axis.dot(f.normal) * f.normal;
    f.axis = axis.normalized();
  }
}

}  // namespace quadsag::grasping::internal
