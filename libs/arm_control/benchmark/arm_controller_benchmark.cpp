// ArmController::Step tick time for the unit sets the SAG tree uses. Prints mean and p99 of
// per-tick wall time (steady_clock) besides Google Benchmark's own mean.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "quadsag/arm_control/arm_controller.hpp"
#include "quadsag/model/description.hpp"

namespace {

using quadsag::sag_command_t;
using Cmd = quadsag::sag_command_t;

struct Fixture {
  Fixture() {
    std::string error;
    quadsag::model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc,
                                         &error);
    arm = std::make_unique<quadsag::model::ArmModel>(desc);
    controller = std::make_unique<quadsag::arm_control::ArmController>(*arm, config);
    state.quat_WB[0] = 1;
    state.p_WB[2] = 0.596;
    for (int i = 0; i < 7; ++i) state.arm_q[i] = config.home_q[i];
    det.has_target = true;
    det.target_index = 0;
    det.num_detections = 1;
    det.detections.resize(1);
    det.image_width = 424;
    det.image_height = 240;
    det.target_center_norm[0] = 0.1;
    det.target_center_norm[1] = -0.05;
    det.target_3d_valid = true;
    det.target_depth = 1.2;
    det.p_W_target[0] = 1.6;
    det.p_W_target[1] = 0.8;
    det.p_W_target[2] = 0.11;
  }
  quadsag::model::RobotDescription desc;
  std::unique_ptr<quadsag::model::ArmModel> arm;
  quadsag::arm_control::ArmControlConfig config;
  std::unique_ptr<quadsag::arm_control::ArmController> controller;
  quadsag::robot_state_t state{};
  quadsag::detections_t det{};
};

void Run(benchmark::State& bench, int32_t arm_units, int32_t base_units, bool grasp) {
  Fixture f;
  sag_command_t sag{};
  sag.sequence = 1;
  sag.arm_units = arm_units;
  sag.base_units = base_units;
  sag.side = 1;
  sag.ee_object_distance = 0.6;
  if (grasp) {
    sag.has_grasp = true;
    sag.grasp.p_W_tcp[0] = 1.2;
    sag.grasp.p_W_pregrasp[0] = 1.1;
    sag.grasp.quat_WG[0] = 1;
  }
  std::vector<double> ticks_us;
  ticks_us.reserve(1 << 20);
  int64_t utime = 1000;
  for (auto _ : bench) {
    f.state.utime = utime;
    f.det.utime = utime;
    sag.utime = utime;
    f.state.arm_q[0] = 0.001 * static_cast<double>(utime % 100);  // vary the configuration
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(f.controller->Step(f.state, &f.det, sag, utime));
    const auto t1 = std::chrono::steady_clock::now();
    if (ticks_us.size() < ticks_us.capacity())
      ticks_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    utime += 1000;
  }
  std::sort(ticks_us.begin(), ticks_us.end());
  double sum = 0;
  for (double t : ticks_us) sum += t;
  if (!ticks_us.empty()) {
    bench.counters["mean_us"] = sum / static_cast<double>(ticks_us.size());
    bench.counters["p99_us"] = ticks_us[static_cast<std::size_t>(0.99 * (ticks_us.size() - 1))];
  }
}

void BM_Search(benchmark::State& s) {
  Run(s, Cmd::ARM_WRIST_CIRCLE, 0, false);
}
void BM_ServoAlign(benchmark::State& s) {
  Run(s, int32_t{Cmd::ARM_WRIST_POSITION} | Cmd::ARM_VISUAL_SERVOING,
      int32_t{Cmd::BASE_ROTATE_YAW_AS_EE} | Cmd::BASE_MOVE_FORWARD_DISTANCE, false);
}
void BM_LookBack(benchmark::State& s) {
  Run(s, Cmd::ARM_EE_LOOK_BACK, 0, false);
}
void BM_GraspPose(benchmark::State& s) {
  Run(s, Cmd::ARM_GRASP_POSE, Cmd::BASE_ADJUST_PITCH, true);
}
BENCHMARK(BM_Search);
BENCHMARK(BM_ServoAlign);
BENCHMARK(BM_LookBack);
BENCHMARK(BM_GraspPose);

}  // namespace

BENCHMARK_MAIN();
