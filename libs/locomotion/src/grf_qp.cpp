#include "quadsag/locomotion/grf_qp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadsag::locomotion {
namespace {

enum class Bound : int8_t { kFree, kLower, kUpper };

}  // namespace

const char* GrfStatusName(GrfStatus status) {
  switch (status) {
    case GrfStatus::kOk:
      return "ok";
    case GrfStatus::kNoStance:
      return "no stance foot";
    case GrfStatus::kInvalidInput:
      return "invalid input";
    case GrfStatus::kMaxIterations:
      return "iteration limit";
  }
  return "unknown";
}

Eigen::Vector3d GrfQp::Edge(int k) const {
  const double mu = config_.friction;
  switch (k) {
    case 0:
      return {mu, 0, 1};
    case 1:
      return {-mu, 0, 1};
    case 2:
      return {0, mu, 1};
    default:
      return {0, -mu, 1};
  }
}

WrenchMatrix GrfQp::WrenchMap(const GrfProblem& problem) const {
  WrenchMatrix A = WrenchMatrix::Zero();
  for (int foot = 0; foot < kQpFeet; ++foot) {
    for (int k = 0; k < kEdges; ++k) {
      const Eigen::Vector3d e = Edge(k);
      A.block<3, 1>(0, kEdges * foot + k) = e;
      A.block<3, 1>(3, kEdges * foot + k) = problem.r_W[foot].cross(e);
    }
  }
  return A;
}

void GrfQp::Bounds(const GrfProblem& problem, QpVector* lo, QpVector* hi) const {
  for (int foot = 0; foot < kQpFeet; ++foot) {
    const bool on = problem.stance[foot];
    lo->segment<kEdges>(kEdges * foot).setConstant(on ? config_.min_normal_force / kEdges : 0.0);
    hi->segment<kEdges>(kEdges * foot).setConstant(on ? config_.max_normal_force / kEdges : 0.0);
  }
}

GrfStatus GrfQp::Solve(const GrfProblem& problem, GrfSolution* solution) {
  *solution = GrfSolution{};
  for (Eigen::Vector3d& f : solution->f_W) f.setZero();
  bool finite = problem.wrench_W.allFinite();
  int stance_count = 0;
  for (int foot = 0; foot < kQpFeet; ++foot) {
    finite = finite && problem.r_W[foot].allFinite();
    stance_count += problem.stance[foot] ? 1 : 0;
  }
  if (!finite) return solution->status = GrfStatus::kInvalidInput;
  if (stance_count == 0) return solution->status = GrfStatus::kNoStance;

  const WrenchMatrix A = WrenchMap(problem);
  Vector6d weights;
  weights << Eigen::Vector3d::Constant(config_.force_weight),
      Eigen::Vector3d::Constant(config_.torque_weight);
  H_.noalias() = A.transpose() * weights.asDiagonal() * A;
  H_.diagonal().array() += config_.regularization;
  g_.noalias() = -A.transpose() * (weights.asDiagonal() * problem.wrench_W);

  QpVector lo, hi;
  Bounds(problem, &lo, &hi);

  // Start at the lower-bound vertex (feasible); every variable starts in the working set.
  QpVector x = lo;
  std::array<Bound, kQpVars> state;
  state.fill(Bound::kLower);
  GrfStatus status = GrfStatus::kMaxIterations;
  int iteration = 0;
  for (; iteration < config_.max_iterations; ++iteration) {
    // Minimiser over the free variables with the others held at their bounds: the system with
    // identity rows for the fixed ones stays positive definite and fixed-size.
    QpVector rhs;
    M_ = H_;
    for (int i = 0; i < kQpVars; ++i) {
      if (state[i] == Bound::kFree) {
        rhs[i] = -g_[i];
        for (int j = 0; j < kQpVars; ++j) {
          if (state[j] != Bound::kFree) rhs[i] -= H_(i, j) * x[j];
        }
      } else {
        M_.row(i).setZero();
        M_.col(i).setZero();
        M_(i, i) = 1.0;
        rhs[i] = x[i];
      }
    }
    const Eigen::LLT<QpMatrix> llt(M_);
    const QpVector target = llt.solve(rhs);
    const QpVector step = target - x;
    if (step.cwiseAbs().maxCoeff() < 1e-10) {
      // Optimal on this working set: release the bound with the most negative multiplier.
      const QpVector gradient = H_ * x + g_;
      int release = -1;
      double worst = -1e-9;
      for (int i = 0; i < kQpVars; ++i) {
        if (lo[i] == hi[i] || state[i] == Bound::kFree) continue;
        const double multiplier = state[i] == Bound::kLower ? gradient[i] : -gradient[i];
        if (multiplier < worst) {
          worst = multiplier;
          release = i;
        }
      }
      if (release < 0) {
        status = GrfStatus::kOk;
        break;
      }
      state[release] = Bound::kFree;
      continue;
    }
    // Longest feasible step towards the target; the first bound it hits joins the working set.
    double alpha = 1.0;
    int blocking = -1;
    Bound blocking_bound = Bound::kFree;
    for (int i = 0; i < kQpVars; ++i) {
      if (state[i] != Bound::kFree) continue;
      if (step[i] < 0 && x[i] + step[i] < lo[i]) {
        const double a = (lo[i] - x[i]) / step[i];
        if (a < alpha) {
          alpha = a;
          blocking = i;
          blocking_bound = Bound::kLower;
        }
      } else if (step[i] > 0 && x[i] + step[i] > hi[i]) {
        const double a = (hi[i] - x[i]) / step[i];
        if (a < alpha) {
          alpha = a;
          blocking = i;
          blocking_bound = Bound::kUpper;
        }
      }
    }
    x += alpha * step;
    if (blocking >= 0) {
      state[blocking] = blocking_bound;
      x[blocking] = blocking_bound == Bound::kLower ? lo[blocking] : hi[blocking];
    }
  }
  x = x.cwiseMax(lo).cwiseMin(hi);
  if (!x.allFinite()) {
    *solution = GrfSolution{};
    for (Eigen::Vector3d& f : solution->f_W) f.setZero();
    return solution->status = GrfStatus::kInvalidInput;
  }

  solution->beta = x;
  solution->iterations = iteration;
  for (int foot = 0; foot < kQpFeet; ++foot) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int k = 0; k < kEdges; ++k) f += x[kEdges * foot + k] * Edge(k);
    solution->f_W[foot] = f;
  }
  solution->achieved_wrench_W = A * x;
  return solution->status = status;
}

}  // namespace quadsag::locomotion
