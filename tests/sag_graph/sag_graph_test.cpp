// The full search-approach-grasp mission in the simulator, supervisor included, in one process.
// Success as `sag run` judges it, from SIM_TRUTH alone: the target lifted at least the
// scenario's lift height and held for its hold time.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "graph_harness.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace quadsag {
namespace {

struct MissionResult {
  bool grasped = false;
  double t_grasped = -1;  // s of sim time when the hold began
  double max_lift = 0;
  std::string last_phase;
  bool fell = false;
};

MissionResult RunMission(const std::string& scenario_file, double timeout_s) {
  MissionResult r;
  std::string error;
  scenario::Scenario scenario;
  EXPECT_TRUE(scenario::LoadScenario(testing::SourcePath(scenario_file), &scenario, &error))
      << error;
  testing::GraphOptions options;
  options.supervisor = true;
  auto graph = testing::GraphHarness::Create(scenario, options, &error);
  EXPECT_NE(graph, nullptr) << error;
  if (!graph) return r;
  bus::Subscriber<bt_status_t> bt(graph->bus(), bus::channels::kBtStatus, 16,
                                  [&](const bt_status_t& s) {
                                    if (s.phase != r.last_phase) {
                                      std::printf("  %7.2f s  phase %s\n", s.utime * 1e-6,
                                                  s.phase.c_str());
                                      r.last_phase = s.phase;
                                    }
                                  });
  double held_since = -1;
  graph->RunUntil(
      [&] {
        const sim_truth_t t = graph->Truth();
        r.max_lift = std::max(r.max_lift, t.target_lift);
        r.fell = r.fell || t.robot_fallen;
        const bool holding = t.object_lifted && t.object_held;
        if (!holding) held_since = -1;
        if (holding && held_since < 0) held_since = graph->time();
        if (holding && graph->time() - held_since >= scenario.success.hold_time) {
          r.grasped = true;
          r.t_grasped = held_since;
        }
        return r.grasped || r.fell || graph->supervisor_finished() && !holding;
      },
      timeout_s, 50);
  std::printf("%s: %s at %.1f s of sim time, highest lift %.3f m, last phase %s%s\n",
              scenario_file.c_str(), r.grasped ? "grasped" : "NOT grasped", graph->time(),
              r.max_lift, r.last_phase.c_str(), r.fell ? ", robot fell" : "");
  return r;
}

TEST(SagGraph, GraspsTheBottleOnTheGround) {
  const MissionResult r = RunMission("configs/scenarios/bottle_ground.yaml", 90.0);
  EXPECT_TRUE(r.grasped) << "highest lift " << r.max_lift << " m, last phase " << r.last_phase;
  EXPECT_FALSE(r.fell);
}

}  // namespace
}  // namespace quadsag
