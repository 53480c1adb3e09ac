// Physics cost of the simulated robot: one 1 ms step with the robot standing on joint PD.
// Reports the real-time factor (simulated seconds per wall second) for solver settings.
#include <benchmark/benchmark.h>

#include "quadsag/sim/world.hpp"

namespace quadsag::sim {
namespace {

void BM_StandingStep(benchmark::State& state) {
  model::RobotDescription desc;
  std::string error;
  if (!model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc,
                                   &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  WorldOptions options;
  options.solver_iterations = static_cast<int>(state.range(0));
  World world(desc, options);
  SceneSpec scene;
  scene.X_WB = Eigen::Isometry3d(Eigen::Translation3d(0, 0, desc.trunk.nominal_height));
  world.Load(scene, &error);
  leg_command_t legs{};
  arm_command_t arm{};
  const model::LegJointVector home = world.model().home_leg_q();
  for (int i = 0; i < 12; ++i) legs.q_des[i] = home[i], legs.kp[i] = 400, legs.kd[i] = 26;
  for (int i = 0; i < 7; ++i) arm.q_des[i] = world.model().arm().home_q()[i], arm.kp[i] = 50,
                              arm.kd[i] = 5;
  robot_state_t s;
  int64_t steps = 0;
  for (auto _ : state) {
    world.SetLegCommand(legs);
    world.SetArmCommand(arm);
    world.Step();
    world.GetRobotState(&s);
    ++steps;
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(steps) * options.step,
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StandingStep)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace
}  // namespace quadsag::sim

BENCHMARK_MAIN();
