#include "refine.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

namespace quadsag::grasping::internal {
namespace {

// A contact normal n (in the unrefined G frame) seen from the refined frame G' = G exp(w):
// n' = exp(-w) n should be parallel to G' y, so its x and z components are the residual.
struct NormalAlignment {
  NormalAlignment(const Eigen::Vector3d& n_G, double weight) : n(n_G), w(weight) {}
  template <class T>
  bool operator()(const T* rotation, T* residual) const {
    const T minus[3] = {-rotation[0], -rotation[1], -rotation[2]};
    const T in[3] = {T(n.x()), T(n.y()), T(n.z())};
    T rotated[3];
    ceres::AngleAxisRotatePoint(minus, in, rotated);
    residual[0] = T(w) * rotated[0];
    residual[1] = T(w) * rotated[2];
    return true;
  }
  Eigen::Vector3d n;
  double w;
};

// Keeps the rotation small (about 0.2 rad before it costs as much as one misaligned side).
struct SmallRotation {
  template <class T>
  bool operator()(const T* rotation, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = rotation[i] / T(0.2);
    return true;
  }
};

}  // namespace

bool RefineOrientation(const std::vector<Contact>& contacts, int max_iterations,
                       Eigen::Matrix3d* R_WG) {
  if (contacts.empty()) return false;
  int count[2] = {0, 0};
  for (const Contact& c : contacts) ++count[c.side > 0 ? 1 : 0];
  double rotation[3] = {0, 0, 0};
  ceres::Problem problem;
  for (const Contact& c : contacts) {
    const int side = c.side > 0 ? 1 : 0;
    // Each side weighs the same however many contacts it has.
    const double weight = 1.0 / std::sqrt(static_cast<double>(count[side]));
    const Eigen::Vector3d n_G = R_WG->transpose() * c.normal_W;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<NormalAlignment, 2, 3>(new NormalAlignment(n_G, weight)),
        new ceres::HuberLoss(0.3), rotation);
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SmallRotation, 3, 3>(new SmallRotation),
                           nullptr, rotation);
  ceres::Solver::Options options;
  options.max_num_iterations = max_iterations;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  const Eigen::Vector3d w(rotation[0], rotation[1], rotation[2]);
  if (!w.allFinite()) return false;
  const double angle = w.norm();
  if (angle < 1e-12) return true;
  *R_WG = *R_WG * Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  return true;
}

}  // namespace quadsag::grasping::internal
