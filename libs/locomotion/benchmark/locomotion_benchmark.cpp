// QP solve time and whole trunk-controller tick time. Google Benchmark reports the mean; the
// p99 of the tick comes from a histogram of individually timed ticks (counter "p99_us").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "quadsag/locomotion/grf_qp.hpp"
#include "quadsag/locomotion/trunk_controller.hpp"

namespace quadsag::locomotion {
namespace {

GrfProblem Problem(bool trot_pair) {
  GrfProblem p;
  p.stance = {true, !trot_pair, !trot_pair, true};
  p.r_W = {Eigen::Vector3d(0.37, 0.32, -0.58), Eigen::Vector3d(0.37, -0.32, -0.58),
           Eigen::Vector3d(-0.37, 0.32, -0.58), Eigen::Vector3d(-0.37, -0.32, -0.58)};
  p.wrench_W << 40, -20, 920, 15, -30, 10;
  return p;
}

void BM_GrfQpFourFeet(benchmark::State& st) {
  GrfQp qp(QpConfig{});
  GrfSolution s;
  const GrfProblem p = Problem(false);
  for (auto _ : st) {
    qp.Solve(p, &s);
    benchmark::DoNotOptimize(s);
  }
  st.counters["iterations"] = s.iterations;
}
BENCHMARK(BM_GrfQpFourFeet);

void BM_GrfQpTrotPair(benchmark::State& st) {
  GrfQp qp(QpConfig{});
  GrfSolution s;
  const GrfProblem p = Problem(true);
  for (auto _ : st) {
    qp.Solve(p, &s);
    benchmark::DoNotOptimize(s);
  }
  st.counters["iterations"] = s.iterations;
}
BENCHMARK(BM_GrfQpTrotPair);

void BM_TrunkControllerTick(benchmark::State& st) {
  model::RobotDescription desc;
  TrunkControllerConfig config;
  std::string error;
  if (!model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc, &error) ||
      !LoadTrunkControllerConfig(QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml",
                                 &config, &error)) {
    st.SkipWithError(error.c_str());
    return;
  }
  TrunkController controller(desc, config);
  robot_state_t s{};
  s.p_WB[2] = desc.trunk.nominal_height;
  s.quat_WB[0] = 1;
  for (int i = 0; i < 12; ++i) s.leg_q[i] = controller.model().home_leg_q()[i];
  for (int i = 0; i < 7; ++i) s.arm_q[i] = controller.model().arm().home_q()[i];
  base_command_t c{};
  c.gait = base_command_t::GAIT_TROT;
  c.v_B[0] = 0.3;
  c.w_B[2] = 0.2;
  std::vector<double> ticks_us;
  ticks_us.reserve(1 << 20);
  int64_t k = 0;
  for (auto _ : st) {
    s.utime = c.utime = 4000 * k;
    s.p_WB[0] = 0.0012 * k;
    s.v_WB_W[0] = 0.3;
    const auto t0 = std::chrono::steady_clock::now();
    const leg_command_t out = controller.Step(s, c, s.utime);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(out);
    if (ticks_us.size() < ticks_us.capacity()) {
      ticks_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    ++k;
  }
  if (!ticks_us.empty()) {
    std::sort(ticks_us.begin(), ticks_us.end());
    st.counters["p99_us"] = ticks_us[static_cast<size_t>(0.99 * (ticks_us.size() - 1))];
    st.counters["max_us"] = ticks_us.back();
  }
}
BENCHMARK(BM_TrunkControllerTick);

}  // namespace
}  // namespace quadsag::locomotion

BENCHMARK_MAIN();
