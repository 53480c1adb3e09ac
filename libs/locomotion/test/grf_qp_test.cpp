#include "quadsag/locomotion/grf_qp.hpp"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace quadsag::locomotion {
namespace {

using Eigen::Vector3d;

constexpr double kWeight = 94.0 * 9.81;

GrfProblem StandingProblem() {
  GrfProblem p;
  p.stance = {true, true, true, true};
  p.r_W = {Vector3d(0.37, 0.32, -0.58), Vector3d(0.37, -0.32, -0.58), Vector3d(-0.37, 0.32, -0.58),
           Vector3d(-0.37, -0.32, -0.58)};
  p.wrench_W << 0, 0, kWeight, 0, 0, 0;
  return p;
}

void ExpectFeasible(const GrfQp& qp, const GrfProblem& problem, const GrfSolution& s) {
  const QpConfig& c = qp.config();
  for (int foot = 0; foot < kQpFeet; ++foot) {
    const Vector3d& f = s.f_W[foot];
    if (!problem.stance[foot]) {
      EXPECT_LT(f.norm(), 1e-12) << foot;
      continue;
    }
    EXPECT_GE(f.z(), c.min_normal_force - 1e-9) << foot;
    EXPECT_LE(f.z(), c.max_normal_force + 1e-9) << foot;
    // The inscribed pyramid |fx| + |fy| <= mu fz, so also the cone.
    EXPECT_LE(std::abs(f.x()) + std::abs(f.y()), c.friction * f.z() + 1e-9) << foot;
  }
  EXPECT_GE(s.beta.minCoeff(), -1e-12);
}

TEST(GrfQp, StandingSplitsTheWeightAndReproducesTheWrench) {
  GrfQp qp(QpConfig{});
  GrfSolution s;
  const GrfProblem problem = StandingProblem();
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  EXPECT_LT((s.achieved_wrench_W - problem.wrench_W).norm(), 0.5);
  for (int foot = 0; foot < kQpFeet; ++foot) EXPECT_NEAR(s.f_W[foot].z(), kWeight / 4, 1.0);
}

TEST(GrfQp, FeasibleWrenchWithTangentialForceAndTorqueIsReproduced) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.wrench_W << 60, -40, kWeight, 20, -35, 15;
  GrfSolution s;
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  EXPECT_LT((s.achieved_wrench_W - problem.wrench_W).norm(), 0.5);
}

TEST(GrfQp, InfeasibleTangentialForceIsLimitedByFriction) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.wrench_W << 2000, 0, kWeight, 0, 0, 0;  // far beyond mu * weight
  GrfSolution s;
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  double fx = 0;
  for (const Vector3d& f : s.f_W) fx += f.x();
  EXPECT_GT(fx, 0.5 * qp.config().friction * kWeight);
}

TEST(GrfQp, NormalForceBoundsHold) {
  QpConfig config;
  config.max_normal_force = 150;  // total capacity 600 N < weight
  GrfQp qp(config);
  const GrfProblem problem = StandingProblem();
  GrfSolution s;
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  for (const Vector3d& f : s.f_W) EXPECT_NEAR(f.z(), 150, 1e-6);
}

TEST(GrfQp, DiagonalPairCarriesTheRobotWhenTheCoMIsOnTheDiagonal) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.stance = {true, false, false, true};  // trot pair LF + RH
  GrfSolution s;
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  EXPECT_NEAR(s.f_W[0].z() + s.f_W[3].z(), kWeight, 1.0);
  EXPECT_LT((s.achieved_wrench_W - problem.wrench_W).norm(), 1.0);
}

TEST(GrfQp, OneStanceFootDoesItsBest) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.stance = {false, false, true, false};
  GrfSolution s;
  ASSERT_EQ(qp.Solve(problem, &s), GrfStatus::kOk);
  ExpectFeasible(qp, problem, s);
  EXPECT_GT(s.f_W[2].z(), 0.0);
  EXPECT_TRUE(s.f_W[2].allFinite());
}

TEST(GrfQp, NoStanceFootGivesZeroForces) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.stance = {false, false, false, false};
  GrfSolution s;
  EXPECT_EQ(qp.Solve(problem, &s), GrfStatus::kNoStance);
  for (const Vector3d& f : s.f_W) EXPECT_EQ(f.norm(), 0.0);
}

TEST(GrfQp, NanInputGivesZeroForces) {
  GrfQp qp(QpConfig{});
  GrfProblem problem = StandingProblem();
  problem.wrench_W[4] = std::nan("");
  GrfSolution s;
  EXPECT_EQ(qp.Solve(problem, &s), GrfStatus::kInvalidInput);
  for (const Vector3d& f : s.f_W) EXPECT_EQ(f.norm(), 0.0);
  problem = StandingProblem();
  problem.r_W[1].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(qp.Solve(problem, &s), GrfStatus::kInvalidInput);
  for (const Vector3d& f : s.f_W) EXPECT_TRUE(f.allFinite());
}

// Ceres reference: the same objective as a bounded least-squares problem, one parameter block
// per foot (swing feet held constant at zero).
struct WrenchResidual {
  WrenchMatrix A;
  Vector6d w, sqrt_weights;
  double sqrt_alpha;
  template <class T>
  bool operator()(const T* b0, const T* b1, const T* b2, const T* b3, T* residual) const {
    const T* blocks[4] = {b0, b1, b2, b3};
    for (int r = 0; r < 6; ++r) {
      T sum = T(-w[r]);
      for (int foot = 0; foot < 4; ++foot) {
        for (int k = 0; k < 4; ++k) sum += A(r, 4 * foot + k) * blocks[foot][k];
      }
      residual[r] = sqrt_weights[r] * sum;
    }
    for (int foot = 0; foot < 4; ++foot) {
      for (int k = 0; k < 4; ++k) residual[6 + 4 * foot + k] = sqrt_alpha * blocks[foot][k];
    }
    return true;
  }
};

QpVector SolveWithCeres(const GrfQp& qp, const GrfProblem& problem) {
  const QpConfig& c = qp.config();
  auto* functor = new WrenchResidual;
  functor->A = qp.WrenchMap(problem);
  functor->w = problem.wrench_W;
  functor->sqrt_weights << Vector3d::Constant(std::sqrt(c.force_weight)),
      Vector3d::Constant(std::sqrt(c.torque_weight));
  functor->sqrt_alpha = std::sqrt(c.regularization);
  QpVector lo, hi;
  qp.Bounds(problem, &lo, &hi);
  QpVector beta = 0.5 * (lo + hi);
  ceres::Problem cp;
  cp.AddResidualBlock(new ceres::AutoDiffCostFunction<WrenchResidual, 22, 4, 4, 4, 4>(functor),
                      nullptr, beta.data(), beta.data() + 4, beta.data() + 8, beta.data() + 12);
  for (int foot = 0; foot < 4; ++foot) {
    double* block = beta.data() + 4 * foot;
    if (!problem.stance[foot]) {
      cp.SetParameterBlockConstant(block);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      cp.SetParameterLowerBound(block, k, lo[4 * foot + k]);
      cp.SetParameterUpperBound(block, k, hi[4 * foot + k]);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 500;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &cp, &summary);
  return beta;
}

// Brute-force reference: projected gradient descent with step 1/L, run far past convergence.
QpVector SolveByProjectedGradient(const GrfQp& qp, const GrfProblem& problem) {
  const QpConfig& c = qp.config();
  const WrenchMatrix A = qp.WrenchMap(problem);
  Vector6d weights;
  weights << Vector3d::Constant(c.force_weight), Vector3d::Constant(c.torque_weight);
  QpMatrix H = A.transpose() * weights.asDiagonal() * A;
  H.diagonal().array() += c.regularization;
  const QpVector g = -A.transpose() * (weights.asDiagonal() * problem.wrench_W);
  QpVector lo, hi;
  qp.Bounds(problem, &lo, &hi);
  const double L = Eigen::SelfAdjointEigenSolver<QpMatrix>(H).eigenvalues().maxCoeff();
  QpVector x = lo, y = lo, x_prev = lo;
  // Nesterov acceleration; the problem is strongly convex so this converges linearly.
  for (int it = 0; it < 200000; ++it) {
    x_prev = x;
    x = (y - (H * y + g) / L).cwiseMax(lo).cwiseMin(hi);
    y = x + (static_cast<double>(it) / (it + 3)) * (x - x_prev);
  }
  return x;
}

double Objective(const GrfQp& qp, const GrfProblem& problem, const QpVector& beta) {
  const QpConfig& c = qp.config();
  const Vector6d e = qp.WrenchMap(problem) * beta - problem.wrench_W;
  return 0.5 *
         (c.force_weight * e.head<3>().squaredNorm() + c.torque_weight * e.tail<3>().squaredNorm() +
          c.regularization * beta.squaredNorm());
}

// With the default (tiny) regularization the objective is nearly flat along internal forces, so
// only the objective value is compared; a stronger regularization makes the minimiser well
// conditioned and the forces themselves are compared.
class GrfQpVsCeres : public ::testing::TestWithParam<double> {};

TEST_P(GrfQpVsCeres, AgreesOnRandomProblems) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  QpConfig config;
  config.regularization = GetParam();
  const bool compare_forces = config.regularization >= 1e-3;
  GrfQp qp(config);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    GrfProblem problem = StandingProblem();
    for (int foot = 0; foot < 4; ++foot) {
      problem.r_W[foot] += Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng));
      problem.stance[foot] = u(rng) > -0.6;
    }
    problem.wrench_W << 300 * u(rng), 300 * u(rng), kWeight * (1 + 0.5 * u(rng)), 80 * u(rng),
        80 * u(rng), 40 * u(rng);
    GrfSolution s;
    const GrfStatus status = qp.Solve(problem, &s);
    if (status == GrfStatus::kNoStance) continue;
    ASSERT_EQ(status, GrfStatus::kOk) << trial;
    ExpectFeasible(qp, problem, s);
    // Ceres' bounded trust region stops early on these flat problems, so it can only be
    // matched or beaten; the projected-gradient reference is run to convergence and matched.
    const double ours = Objective(qp, problem, s.beta);
    const double ceres = Objective(qp, problem, SolveWithCeres(qp, problem));
    EXPECT_LE(ours, ceres * (1 + 1e-6) + 1e-6) << trial;
    const QpVector reference = SolveByProjectedGradient(qp, problem);
    const double theirs = Objective(qp, problem, reference);
    EXPECT_NEAR(ours, theirs, 1e-6 * theirs + 1e-6) << trial;
    for (int foot = 0; foot < 4 && compare_forces; ++foot) {
      Vector3d f_ref = Vector3d::Zero();
      for (int k = 0; k < 4; ++k) f_ref += reference[4 * foot + k] * qp.Edge(k);
      EXPECT_LT((s.f_W[foot] - f_ref).norm(), 0.5) << trial << " foot " << foot;
    }
    ++compared;
  }
  EXPECT_GT(compared, 40);
}

INSTANTIATE_TEST_SUITE_P(Regularization, GrfQpVsCeres, ::testing::Values(1e-4, 1e-2));

}  // namespace
}  // namespace quadsag::locomotion
