#pragma once
// Ground reaction forces for the stance feet that best produce a desired wrench on the base.
//
// Each foot force is a non-negative combination of the four edges of an inscribed friction
// pyramid, e_k = (+-mu, 0, 1) and (0, +-mu, 1) in W, so f_z = sum beta_k and the pyramid holds
// by construction. Normal-force bounds become box bounds beta_k in [f_min / 4, f_max / 4]
// (sufficient: f_min <= f_z <= f_max). Swing feet have beta fixed at 0. The problem
//
//   min 1/2 |S (A beta - w)|^2 + 1/2 alpha |beta|^2   s.t.  lo <= beta <= hi
//
// (S = diag(force_weight, torque_weight)^(1/2), A maps beta to the wrench about the CoM) is a
// strictly convex box-constrained QP. It is solved exactly by a primal active-set method on
// fixed-size matrices: no allocation, finite termination, deterministic. Ceres gives the
// reference solution in the tests.
#include <Eigen/Core>
#include <array>

#include "quadsag/locomotion/config.hpp"

namespace quadsag::locomotion {

inline constexpr int kQpFeet = 4;
inline constexpr int kEdges = 4;
inline constexpr int kQpVars = kQpFeet * kEdges;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using QpVector = Eigen::Matrix<double, kQpVars, 1>;
using QpMatrix = Eigen::Matrix<double, kQpVars, kQpVars>;
using WrenchMatrix = Eigen::Matrix<double, 6, kQpVars>;

struct GrfProblem {
  std::array<bool, kQpFeet> stance{};
  std::array<Eigen::Vector3d, kQpFeet> r_W{};  // foot centre relative to the CoM, in W
  Vector6d wrench_W = Vector6d::Zero();        // desired [force; torque about the CoM] in W
};

enum class GrfStatus {
  kOk,
  kNoStance,       // nothing to push with: all forces zero
  kInvalidInput,   // NaN/inf in the problem: all forces zero
  kMaxIterations,  // best iterate returned (feasible, maybe not optimal)
};
const char* GrfStatusName(GrfStatus status);

struct GrfSolution {
  GrfStatus status = GrfStatus::kNoStance;
  std::array<Eigen::Vector3d, kQpFeet> f_W{};  // ground on foot, in W
  QpVector beta = QpVector::Zero();
  Vector6d achieved_wrench_W = Vector6d::Zero();
  int iterations = 0;
};

class GrfQp {
 public:
  explicit GrfQp(const QpConfig& config) : config_(config) {}

  GrfStatus Solve(const GrfProblem& problem, GrfSolution* solution);

  // The pieces of the QP, for reference solvers in tests.
  WrenchMatrix WrenchMap(const GrfProblem& problem) const;
  void Bounds(const GrfProblem& problem, QpVector* lo, QpVector* hi) const;
  Eigen::Vector3d Edge(int k) const;
  const QpConfig& config() const { return config_; }

 private:
  QpConfig config_;
  // Workspace, kept to avoid large stack frames per tick.
  QpMatrix H_ = QpMatrix::Zero(), M_ = QpMatrix::Zero();
  QpVector g_ = QpVector::Zero();
};

}  // namespace quadsag::locomotion
