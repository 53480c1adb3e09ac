// The full search-approach-grasp mission in the simulator, supervisor included, in one process.
// Judged by `sag run`'s own RunMonitor (tools/run): the target lifted at least the scenario's
// lift height and held for its hold time (SIM_TRUTH), the tree's phases and reasons (BT_STATUS),
// grasp attempts and closes on a displaced target (SAG_COMMAND).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

#include "graph_harness.hpp"
#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "run_monitor.hpp"

namespace quadsag {
namespace {

struct MissionResult {
  bool grasped = false;
  double t_grasped = -1;  // s of sim time when the hold began
  double max_lift = 0;
  std::string last_phase;
  bool fell = false;
  // Grasp attempts (the fingers commanded closed) and those in which the target had moved more
  // than 1 cm since the reach began (SIM_TRUTH): the hand touched it on the way in.
  int closes = 0;
  int displaced_closes = 0;
};

// timeout_s <= 0: the scenario's duration.
MissionResult RunMission(const std::string& scenario_file, double timeout_s,
                         std::optional<uint64_t> seed = std::nullopt) {
  MissionResult r;
  std::string error;
  scenario::Scenario scenario;
  EXPECT_TRUE(scenario::LoadScenario(testing::SourcePath(scenario_file), &scenario, &error, seed))
      << error;
  const bool trace = std::getenv("QUADSAG_SAG_TRACE") != nullptr;
  testing::GraphOptions options;
  options.supervisor = true;
  auto graph = testing::GraphHarness::Create(scenario, options, &error);
  EXPECT_NE(graph, nullptr) << error;
  if (!graph) return r;
  if (timeout_s <= 0) timeout_s = scenario.duration > 0 ? scenario.duration : 120.0;
  run::MonitorConfig monitor_config;
  monitor_config.lift_height = scenario.success.lift_height;
  monitor_config.hold_time = scenario.success.hold_time;
  monitor_config.duration = timeout_s;
  run::RunMonitor monitor(monitor_config);  // the judge of `sag run` and `sag batch`
  bus::Subscriber<bt_status_t> bt(
      graph->bus(), bus::channels::kBtStatus, 16, [&](const bt_status_t& s) {
        monitor.OnBtStatus(s);
        if (trace) {
          for (const bt_transition_t& tr : s.transitions) {
            if (tr.current == 3 || tr.current == 2) {  // FAILURE, SUCCESS
              const auto cut = tr.node_path.rfind("Grasp/");
              std::printf("  %7.2f s  %s %s\n", s.utime * 1e-6, tr.current == 3 ? "FAIL" : "ok  ",
                          tr.node_path.substr(cut == std::string::npos ? 0 : cut).c_str());
            }
          }
        }
        if (s.phase != r.last_phase) {
          std::printf("  %7.2f s  phase %s\n", s.utime * 1e-6, s.phase.c_str());
          r.last_phase = s.phase;
        }
      });
  bus::Subscriber<arm_status_t> arm_status(graph->bus(), bus::channels::kArmStatus, 4);
  bus::Subscriber<sim_truth_t> truth(graph->bus(), bus::channels::kSimTruth, 4,
                                     [&](const sim_truth_t& t) { monitor.OnSimTruth(t); });
  Eigen::Vector3d last_tcp = Eigen::Vector3d::Zero();
  bus::Subscriber<sag_command_t> sag_command(
      graph->bus(), bus::channels::kSagCommand, 4, [&](const sag_command_t& c) {
        monitor.OnSagCommand(c);
        if (trace && c.has_grasp &&
            (c.grasp.p_W_tcp[0] != last_tcp.x() || c.grasp.p_W_tcp[1] != last_tcp.y())) {
          last_tcp = Eigen::Vector3d(c.grasp.p_W_tcp[0], c.grasp.p_W_tcp[1], c.grasp.p_W_tcp[2]);
          const Eigen::Matrix3d R = Eigen::Quaterniond(c.grasp.quat_WG[0], c.grasp.quat_WG[1],
                                                       c.grasp.quat_WG[2], c.grasp.quat_WG[3])
                                        .toRotationMatrix();
          std::printf(
              "  %7.2f s  grasp tcp %+.3f %+.3f %+.3f approach %+.2f %+.2f %+.2f closing "
              "%+.2f %+.2f %+.2f width %.3f score %.2f\n",
              c.utime * 1e-6, last_tcp.x(), last_tcp.y(), last_tcp.z(), R(0, 0), R(1, 0), R(2, 0),
              R(0, 1), R(1, 1), R(2, 1), c.grasp.width, c.grasp.score);
        }
      });
  bus::Subscriber<robot_state_t> state(graph->bus(), bus::channels::kRobotState, 4);
  bus::Subscriber<grasp_candidates_t> replies(
      graph->bus(), bus::channels::kGraspCandidates, 4, [&](const grasp_candidates_t& g) {
        if (trace)
          std::printf("  %7.2f s  grasp reply %lld: %s %d %s\n", g.utime * 1e-6,
                      static_cast<long long>(g.request_id), g.success ? "ok" : "FAILED",
                      g.num_grasps, g.failure_reason.c_str());
      });
  int64_t last_detection_print = -1000000;
  bus::Subscriber<detections_t> detections(
      graph->bus(), bus::channels::kDetections, 4, [&](const detections_t& d) {
        if (!trace || d.utime - last_detection_print < 1000000) return;
        last_detection_print = d.utime;
        std::printf("           detections %.2f target %d:", d.utime * 1e-6, d.target_index);
        for (const detection_t& x : d.detections)
          std::printf(" [%s %.2f box %.0f %.0f %.0f %.0f]", x.class_name.c_str(), x.confidence,
                      x.box[0], x.box[1], x.box[2], x.box[3]);
        std::printf("\n");
      });
  graph->RunUntil(
      [&] {
        const sim_truth_t t = graph->Truth();
        if (trace && r.last_phase == "grasp" && arm_status.has_message() &&
            arm_status.latest().utime % 500000 < 50000) {
          const arm_status_t& a = arm_status.latest();
          const sag_command_t& c = sag_command.latest();
          std::printf(
              "           arm %3d base %2d reached %6x ee_W %+.2f %+.2f %+.2f grip %.3f in %d "
              "tcp %+.2f %+.2f %+.2f target %+.2f %+.2f %+.2f\n",
              a.active_arm_units, a.active_base_units, a.reached, a.p_W_ee[0], a.p_W_ee[1],
              a.p_W_ee[2], a.gripper_opening, a.object_in_gripper, c.grasp.p_W_tcp[0],
              c.grasp.p_W_tcp[1], c.grasp.p_W_tcp[2], t.objects[0].p_W[0], t.objects[0].p_W[1],
              t.objects[0].p_W[2]);
          const robot_state_t& q = state.latest();
          std::printf(
              "           q %+.2f %+.2f %+.2f %+.2f %+.2f %+.2f %+.2f tau %+.1f %+.1f %+.1f %+.1f "
              "%+.1f %+.1f %+.1f\n",
              q.arm_q[0], q.arm_q[1], q.arm_q[2], q.arm_q[3], q.arm_q[4], q.arm_q[5], q.arm_q[6],
              q.arm_tau[0], q.arm_tau[1], q.arm_tau[2], q.arm_tau[3], q.arm_tau[4], q.arm_tau[5],
              q.arm_tau[6]);
        }
        r.fell = r.fell || t.robot_fallen;
        return monitor.finished();
      },
      timeout_s + 1.0, 50);
  const run::Outcome& o = monitor.outcome();
  r.grasped = o.result == run::Result::kGrasped;
  r.t_grasped = o.t_grasped.value_or(-1.0);
  r.max_lift = o.max_lift;
  r.closes = o.closes;
  r.displaced_closes = o.displaced_closes;
  std::printf("%s: %s (%s) at %.1f s of sim time, highest lift %.3f m, last phase %s%s\n",
              scenario_file.c_str(), r.grasped ? "grasped" : "NOT grasped", o.reason.c_str(),
              graph->time(), r.max_lift, r.last_phase.c_str(), r.fell ? ", robot fell" : "");
  // One parseable line per mission for quick in-process batches.
  std::printf(
      "RESULT %s grasped=%d t_grasped=%.2f sim_s=%.2f phase=%s closes=%d displaced=%d result=%s\n",
      scenario_file.c_str(), r.grasped ? 1 : 0, r.t_grasped, graph->time(), r.last_phase.c_str(),
      r.closes, r.displaced_closes, run::ResultName(o.result));
  return r;
}

// QUADSAG_SAG_SCENARIOS="file.yaml[@seed] ..." runs those missions instead (a quick in-process
// batch while tuning; `tools/sag batch` is the real one).
TEST(SagGraph, ScenariosFromTheEnvironment) {
  const char* list = std::getenv("QUADSAG_SAG_SCENARIOS");
  if (list == nullptr) GTEST_SKIP() << "QUADSAG_SAG_SCENARIOS not set";
  std::istringstream in(list);
  std::string item;
  int runs = 0, grasped = 0;
  while (in >> item) {
    std::optional<uint64_t> seed;
    const auto at = item.find('@');
    if (at != std::string::npos) seed = std::stoull(item.substr(at + 1));
    const MissionResult r = RunMission(item.substr(0, at), 0.0, seed);
    ++runs;
    grasped += r.grasped ? 1 : 0;
  }
  std::printf("grasped %d of %d\n", grasped, runs);
}

TEST(SagGraph, GraspsTheBottleOnTheGround) {
  const MissionResult r = RunMission("configs/scenarios/bottle_ground.yaml", 90.0);
  EXPECT_TRUE(r.grasped) << "highest lift " << r.max_lift << " m, last phase " << r.last_phase;
  EXPECT_FALSE(r.fell);
}

// Issue 16 item 8: the bottle slides 0.3 m while the base is placed for its grasp. The phase
// notices it, the robot approaches it again at its new place and grasps it there; the fingers
// close once, on the bottle (measured: moved at 9.5 s, grasped at 32.7 s, 1 close, 0 displaced).
TEST(SagGraph, ABottleThatSlidesAwayDuringTheGraspPhaseIsFollowedAndGrasped) {
  const MissionResult r = RunMission("configs/scenarios/bottle_moving_grasp.yaml", 90.0);
  EXPECT_TRUE(r.grasped) << "highest lift " << r.max_lift << " m, last phase " << r.last_phase;
  EXPECT_EQ(r.closes, 1) << "a close on the spot it left, or a failed one";
  EXPECT_EQ(r.displaced_closes, 0);
  EXPECT_LT(r.t_grasped, 50.0);
  EXPECT_FALSE(r.fell);
}

}  // namespace
}  // namespace quadsag
