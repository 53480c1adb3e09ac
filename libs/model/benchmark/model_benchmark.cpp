// Cost of the model's per-tick functions (arm at 1 kHz, legs at 250 Hz-1 kHz).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "quadsag/model/robot_model.hpp"

namespace quadsag::model {
namespace {

const RobotModel& Robot() {
  static const RobotModel* robot = [] {
    static RobotDescription desc;
    std::string error;
    if (!LoadRobotDescription(std::string(QUADSAG_SOURCE_DIR) + "/configs/robot/robot.yaml", &desc,
                              &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      std::exit(1);
    }
    return new RobotModel(desc);
  }();
  return *robot;
}

ArmVector Q() {
  return Robot().arm().home_q() + ArmVector::Constant(0.1);
}

void BM_ArmForwardKinematics(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  ArmVector q = Q();
  ArmKinematics kin;
  for (auto _ : state) {
    arm.ForwardKinematics(q, &kin);
    benchmark::DoNotOptimize(kin);
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmForwardKinematics);

void BM_ArmJacobian(benchmark::State& state) {  // from a computed FK
  const ArmModel& arm = Robot().arm();
  ArmKinematics kin;
  arm.ForwardKinematics(Q(), &kin);
  ArmJacobian J;
  for (auto _ : state) {
    arm.Jacobian(kin, ArmFrame::kCamera, &J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_ArmJacobian);

void BM_ArmFkPlusJacobian(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  ArmVector q = Q();
  ArmKinematics kin;
  ArmJacobian J;
  for (auto _ : state) {
    arm.ForwardKinematics(q, &kin);
    arm.Jacobian(kin, ArmFrame::kEndEffector, &J);
    benchmark::DoNotOptimize(J);
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmFkPlusJacobian);

void BM_ArmRnea(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  ArmVector q = Q();
  const ArmVector qd = ArmVector::Constant(0.3), qdd = ArmVector::Constant(0.2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.InverseDynamics(q, qd, qdd));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmRnea);

void BM_ArmMassMatrix(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  ArmVector q = Q();
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.MassMatrix(q));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmMassMatrix);

void BM_ArmForwardDynamics(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  ArmVector q = Q();
  const ArmVector qd = ArmVector::Constant(0.3), tau = ArmVector::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.ForwardDynamics(q, qd, tau));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmForwardDynamics);

// Pose IK to a target 5 cm / 0.1 rad from the seed (a typical re-plan).
void BM_ArmPoseIk(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  IkTarget target;
  target.X_AF = arm.FramePose(Q() + ArmVector::Constant(0.05), ArmFrame::kToolCentre);
  long iterations = 0, converged = 0;
  for (auto _ : state) {
    const IkResult r = arm.SolveIk(target, Q());
    iterations += r.iterations;
    converged += r.converged;
    benchmark::DoNotOptimize(r);
  }
  state.counters["ik_iters"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["converged"] =
      benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ArmPoseIk);

void BM_ArmWristPositionIk(benchmark::State& state) {
  const ArmModel& arm = Robot().arm();
  IkTarget target;
  target.frame = ArmFrame::kWrist;
  target.kind = IkTarget::Kind::kPosition;
  target.joints = kWristPlacementJoints;
  ArmVector q_goal = Q();
  q_goal(0) += 0.1;
  q_goal(3) += 0.1;
  target.X_AF.translation() = arm.FramePose(q_goal, ArmFrame::kWrist).translation();
  for (auto _ : state) benchmark::DoNotOptimize(arm.SolveIk(target, Q()));
}
BENCHMARK(BM_ArmWristPositionIk);

void BM_LegForwardKinematics(benchmark::State& state) {
  const LegModel& leg = Robot().leg(LegId::kLF);
  Eigen::Vector3d q = leg.home_q();
  for (auto _ : state) {
    benchmark::DoNotOptimize(leg.FootPosition(q));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_LegForwardKinematics);

void BM_LegJacobian(benchmark::State& state) {
  const LegModel& leg = Robot().leg(LegId::kLF);
  Eigen::Vector3d q = leg.home_q();
  for (auto _ : state) {
    benchmark::DoNotOptimize(leg.FootJacobian(q));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_LegJacobian);

void BM_LegInverseKinematics(benchmark::State& state) {
  const LegModel& leg = Robot().leg(LegId::kLF);
  Eigen::Vector3d p = leg.FootPosition(leg.home_q());
  for (auto _ : state) {
    benchmark::DoNotOptimize(leg.InverseKinematics(p));
    p.x() += 1e-9;
  }
}
BENCHMARK(BM_LegInverseKinematics);

void BM_RobotCenterOfMass(benchmark::State& state) {
  const RobotModel& robot = Robot();
  const LegJointVector q_legs = robot.home_leg_q();
  ArmVector q = Q();
  for (auto _ : state) {
    benchmark::DoNotOptimize(robot.CenterOfMass(q_legs, q));
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_RobotCenterOfMass);

}  // namespace
}  // namespace quadsag::model

BENCHMARK_MAIN();
