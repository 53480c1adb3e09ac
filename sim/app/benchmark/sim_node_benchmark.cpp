// The whole simulator process loop on memq: physics, state publication, wrist camera rendering
// at 15 Hz and SIM_TRUTH, with an in-process controller answering every state (lockstep).
// rtf = simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/simnode/sim_node.hpp"

namespace quadsag::simnode {
namespace {

void Run(benchmark::State& bm, bool camera, int width, int height) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o;
  if (!LoadSimNodeOptions(QUADSAG_SOURCE_DIR "/configs/sim/sim.yaml", &o, &error)) {
    bm.SkipWithError(error.c_str());
    return;
  }
  o.participants = {{"arm_controller", "ARM_COMMAND", "period", 1}};
  o.lockstep_start_timeout_s = 0;
  o.camera.enabled = camera;
  o.camera.width = width;
  o.camera.height = height;
  model::RobotDescription desc;
  model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc, &error);
  auto node = SimNode::Create(*bus, desc, o, &error);
  if (!node || !node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                       std::nullopt, &error)) {
    bm.SkipWithError(error.c_str());
    return;
  }
  const model::RobotModel& model = node->world().model();
  bus::Publisher<leg_command_t> legs(*bus, bus::channels::kLegCommand);
  bus::Publisher<arm_command_t> arm(*bus, bus::channels::kArmCommand);
  leg_command_t lc{};
  arm_command_t ac{};
  for (int i = 0; i < 12; ++i) lc.q_des[i] = model.home_leg_q()[i], lc.kp[i] = 400, lc.kd[i] = 26;
  for (int i = 0; i < 7; ++i) ac.q_des[i] = model.arm().home_q()[i], ac.kp[i] = 60, ac.kd[i] = 6;
  bus::Subscriber<robot_state_t> state(*bus, bus::channels::kRobotState, 10,
                                       [&](const robot_state_t& s) {
                                         lc.utime = ac.utime = s.utime;
                                         if (s.utime % 4000 == 0) legs.Publish(lc);
                                         arm.Publish(ac);
                                       });
  int64_t steps = 0;
  for (auto _ : bm) {
    node->StepLockstep();
    ++steps;
  }
  bm.counters["rtf"] = benchmark::Counter(1e-3 * static_cast<double>(steps),
                                          benchmark::Counter::kIsRate);
  bm.counters["frames"] = static_cast<double>(node->counters().frames);
}

void BM_SimulatorNoCamera(benchmark::State& s) { Run(s, false, 424, 240); }
void BM_SimulatorCamera424x240At15Hz(benchmark::State& s) { Run(s, true, 424, 240); }
void BM_SimulatorCamera640x480At15Hz(benchmark::State& s) { Run(s, true, 640, 480); }
BENCHMARK(BM_SimulatorNoCamera)->Unit(benchmark::kMicrosecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_SimulatorCamera424x240At15Hz)->Unit(benchmark::kMicrosecond)->MinTime(3.0)->UseRealTime();
BENCHMARK(BM_SimulatorCamera640x480At15Hz)->Unit(benchmark::kMicrosecond)->MinTime(3.0)->UseRealTime();

}  // namespace
}  // namespace quadsag::simnode

BENCHMARK_MAIN();
