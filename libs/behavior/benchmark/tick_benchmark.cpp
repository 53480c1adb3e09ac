// Tick cost of the SAG tree (full SagSupervisor::Step) and of a 30-node mixed tree.
// Besides benchmark's mean, each run records per-iteration times (steady_clock, ~20 ns of
// overhead included) and reports their mean and p99 as counters.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "quadsag/behavior/factory.hpp"
#include "quadsag/behavior/sag/sag_supervisor.hpp"

namespace quadsag::behavior {
namespace {

class PerIteration {
 public:
  explicit PerIteration(std::size_t reserve) { ns_.reserve(reserve); }
  template <class F>
  void Time(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    if (ns_.size() < ns_.capacity()) {
      ns_.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  void Report(benchmark::State& state) {
    if (ns_.empty()) return;
    double sum = 0;
    for (double v : ns_) sum += v;
    std::sort(ns_.begin(), ns_.end());
    state.counters["mean_ns"] = sum / static_cast<double>(ns_.size());
    state.counters["p99_ns"] = ns_[static_cast<std::size_t>(0.99 * (ns_.size() - 1))];
    state.counters["max_ns"] = ns_.back();
  }

 private:
  std::vector<double> ns_;
};

// Conditions flip with the tick count so reactive parents really halt and restart actions.
int64_t g_tick = 0;

class FlipCondition : public ConditionNode {
 public:
  using ConditionNode::ConditionNode;
  static PortList ProvidedPorts() { return {InputPort<int>("period", 7, "")}; }

 protected:
  NodeStatus Check() override {
    int period = 1;
    GetInput("period", &period);
    return (g_tick % period) != 0 ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }
};

class CountingAction : public StatefulActionNode {
 public:
  using StatefulActionNode::StatefulActionNode;
  static PortList ProvidedPorts() {
    return {InputPort<int>("duration", 3, ""), OutputPort<int>("progress", "")};
  }

 protected:
  NodeStatus OnStart() override {
    left_ = 3;
    GetInput("duration", &left_);
    return NodeStatus::kRunning;
  }
  NodeStatus OnRunning() override {
    SetOutput("progress", left_);
    return --left_ > 0 ? NodeStatus::kRunning : NodeStatus::kSuccess;
  }
  void OnHalted() override { left_ = 0; }

 private:
  int left_ = 0;
};

// 30 nodes: 11 conditions, 10 stateful actions, 9 controls/decorators.
const char* kMixedTree = R"(
<root BTCPP_format="4">
  <BehaviorTree ID="Mixed">
    <ReactiveSequence name="Root">
      <Cond period="97"/>
      <Cond period="89"/>
      <Fallback name="F1">
        <Cond period="3"/>
        <Sequence name="S1">
          <Act duration="2" progress="{p1}"/>
          <Cond period="5"/>
          <Act duration="3" progress="{p2}"/>
        </Sequence>
      </Fallback>
      <ReactiveFallback name="RF">
        <Cond period="11"/>
        <Cond period="13"/>
        <Act duration="4" progress="{p3}"/>
      </ReactiveFallback>
      <Parallel name="P" success_count="2">
        <Sequence name="S2">
          <Cond period="17"/>
          <Act duration="2"/>
        </Sequence>
        <Inverter><Cond period="19"/></Inverter>
        <Act duration="5"/>
      </Parallel>
      <RetryUntilSuccessful num_attempts="3">
        <Sequence name="S3">
          <Act duration="2"/>
          <Cond period="23"/>
          <Act duration="2"/>
        </Sequence>
      </RetryUntilSuccessful>
      <KeepRunningUntilFailure>
        <Sequence name="S4">
          <Cond period="29"/>
          <Act duration="3"/>
          <Act duration="1"/>
        </Sequence>
      </KeepRunningUntilFailure>
    </ReactiveSequence>
  </BehaviorTree>
</root>)";

void BM_Mixed30NodeTree(benchmark::State& state) {
  NodeFactory factory;
  factory.Register<FlipCondition>("Cond");
  factory.Register<CountingAction>("Act");
  Tree tree;
  std::string error;
  if (!factory.LoadFromText(kMixedTree, "mixed.xml", &tree, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  if (tree.num_nodes() != 30) {
    state.SkipWithError(("expected 30 nodes, got " + std::to_string(tree.num_nodes())).c_str());
    return;
  }
  PerIteration timer(1 << 22);
  std::size_t transitions = 0;
  for (auto _ : state) {
    ++g_tick;
    timer.Time([&] { benchmark::DoNotOptimize(tree.Tick(g_tick * 20'000)); });
    transitions += tree.transitions().size();
  }
  timer.Report(state);
  state.counters["transitions_per_tick"] =
      static_cast<double>(transitions) / static_cast<double>(state.iterations());
  state.counters["nodes"] = static_cast<double>(tree.num_nodes());
}
BENCHMARK(BM_Mixed30NodeTree);

// SagSupervisor::Step (absorb inputs, tick the SAG tree, build the command) in a chosen phase:
// 0 = search sweep (units never reach), 1 = approach walk (reactive TargetTracked every tick).
void BM_SagStep(benchmark::State& state) {
  sag::SagOptions options;
  options.target_class = "ball";
  std::string error;
  auto sup = sag::SagSupervisor::CreateFromFile(
      options, QUADSAG_SOURCE_DIR "/configs/trees/sag.xml", &error);
  if (!sup) {
    state.SkipWithError(error.c_str());
    return;
  }
  const bool approach = state.range(0) == 1;
  arm_status_t arm{};
  detections_t det{};
  det.target_class = "ball";
  // The ball 3 m ahead of a robot standing at the origin: far enough to walk towards.
  det.target_3d_valid = approach;
  det.p_W_target[0] = 3.0, det.p_W_target[2] = 0.1;
  det.image_width = 424, det.image_height = 240;
  robot_state_t robot{};
  robot.quat_WB[0] = 1.0;
  robot.p_WB[2] = 0.55;
  int64_t t = 1'000'000;
  sag::SagInputs in;
  sag::Phase last_phase = sag::Phase::kSearch;
  in.robot_state = &robot;
  in.arm_status = &arm;
  in.detections = &det;
  auto step = [&] {
    t += 20'000;
    det.utime = t;
    det.has_target = approach;
    const sag::SagOutputs& out = sup->Step(in, t);
    arm.sag_sequence = out.command.sequence;
    // The home posture and the align complete at once in the approach case, so the tree walks
    // towards the target (and stays there); in the search case nothing is ever reached.
    arm.reached = approach ? (int32_t{sag_command_t::ARM_HOME_POSTURE} |
                              int32_t{sag_command_t::ARM_WRIST_POSITION})
                           : 0;
    arm.yaw_error = 0.0;
    arm.target_visible = approach;
    last_phase = out.phase;
    return out.command.base_units;
  };
  for (int i = 0; i < 50; ++i) step();  // reach the steady state
  const int32_t expected = approach ? (int32_t{sag_command_t::BASE_MOVE_FORWARD_DISTANCE} |
                                       int32_t{sag_command_t::BASE_ROTATE_YAW_AS_EE})
                                    : int32_t{sag_command_t::BASE_MAINTAIN_POSE};
  if (const int32_t units = step(); units != expected) {
    const std::string why = std::string("not in the expected phase: ") + ToString(last_phase) +
                            " with base units " + std::to_string(units) + ", expected " +
                            std::to_string(expected);
    state.SkipWithError(why.c_str());
    return;
  }
  PerIteration timer(1 << 22);
  for (auto _ : state) timer.Time([&] { benchmark::DoNotOptimize(step()); });
  timer.Report(state);
  state.counters["nodes"] = static_cast<double>(sup->tree().num_nodes());
}
BENCHMARK(BM_SagStep)->Arg(0)->Arg(1)->ArgName("approach");

}  // namespace
}  // namespace quadsag::behavior

BENCHMARK_MAIN();
