// Top grasps executed in the simulator (issues 8 and 16). For each randomised placement of a
// bottle, a box or a ball of the benchmark's sizes, on the ground or on a table, in front of the
// standing robot:
//   1. the arm holds a posture (solved by IK) in which the wrist camera looks at the object;
//   2. the test driver sends GRASP_REQUEST; the real grasp generator answers from the real
//      camera frame and the real detector's box;
//   3. the driver executes the top grasp through the arm controller's grasping units, the same
//      unit sets the supervisor's Grasp subtree sends: wrist adjust height (with servoing), move
//      forward to the grasp, adjust pitch (crouch), grasp pose, close, lift (home posture);
//   4. SIM_TRUTH judges: the object at least 10 cm above its start and between both fingers,
//      held for 3 s.
// Prints one line per placement and the success rate.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "graph_harness.hpp"
#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/render/camera.hpp"
#include "quadsag/render/renderer.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag {
namespace {

using Cmd = sag_command_t;
using Eigen::Isometry3d;
using Eigen::Vector3d;
namespace ch = bus::channels;

enum class Kind { kBottle, kBox, kBall };
struct Placement {
  Kind kind = Kind::kBottle;
  bool table = false;
  Vector3d size = Vector3d::Zero();  // bottle (radius, length, -), box (x, y, z), ball (radius)
  Vector3d p_B;  // object centre (x, y in the trunk frame at the start; z from the support)
  double yaw = 0;
};

const char* KindName(Kind k) {
  return k == Kind::kBottle ? "bottle" : k == Kind::kBox ? "box" : "ball";
}

std::string Describe(const Placement& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%-6s %-6s x %.2f y %+.2f yaw %+.2f size %.3f %.3f %.3f",
                KindName(p.kind), p.table ? "table" : "ground", p.p_B.x(), p.p_B.y(), p.yaw,
                p.size.x(), p.size.y(), p.size.z());
  return buf;
}

constexpr double kTableHeight = 0.40;
// Failed placements allowed per class in SuccessPerClass (measured minus a margin).
const std::map<std::string, int> kAllowedFailures = {{"bottle", 1}, {"box", 1}, {"ball", 1}};
constexpr double kLiftHeight = 0.20;  // SagOptions::lift_height

std::string ScenarioYaml(const Placement& p) {
  const double support = p.table ? kTableHeight : 0.0;
  char obj[512];
  if (p.kind == Kind::kBottle) {
    std::snprintf(obj, sizeof(obj),
                  "  - {name: target, class: bottle, shape: cylinder, size: {radius: %.4f, "
                  "length: %.4f}, mass: 0.4, friction: 0.9, color: [200, 30, 30], pose: {xyz: "
                  "[%.4f, %.4f, %.4f], rpy: [0, 0, %.4f]}}\n",
                  p.size.x(), p.size.y(), p.p_B.x(), p.p_B.y(), support + 0.5 * p.size.y(), p.yaw);
  } else if (p.kind == Kind::kBall) {
    std::snprintf(obj, sizeof(obj),
                  "  - {name: target, class: ball, shape: sphere, size: {radius: %.4f}, mass: "
                  "0.2, friction: 0.9, color: [40, 180, 60], pose: {xyz: [%.4f, %.4f, %.4f]}}\n",
                  p.size.x(), p.p_B.x(), p.p_B.y(), support + p.size.x());
  } else {
    std::snprintf(obj, sizeof(obj),
                  "  - {name: target, class: box, shape: box, size: {x: %.4f, y: %.4f, z: %.4f}, "
                  "mass: 0.3, friction: 0.9, color: [30, 60, 200], pose: {xyz: [%.4f, %.4f, "
                  "%.4f], rpy: [0, 0, %.4f]}}\n",
                  p.size.x(), p.size.y(), p.size.z(), p.p_B.x(), p.p_B.y(),
                  support + 0.5 * p.size.z(), p.yaw);
  }
  std::string yaml =
      "name: grasp_placement\nduration: 60\nrobot: {base: {xyz: [0, 0, 0.60]}}\n"
      "target: {class: " +
      std::string(KindName(p.kind)) + "}\nobjects:\n" + obj;
  if (p.table) {
    char table[256];
    // The table's near edge 0.2 m in front of the object's centre... and never under the trunk.
    std::snprintf(table, sizeof(table),
                  "  - {name: table, shape: box, size: {x: 0.5, y: 0.8, z: %.3f}, static: true, "
                  "color: [120, 90, 60], pose: {xyz: [%.4f, %.4f, %.4f]}}\n",
                  kTableHeight, p.p_B.x() + 0.12, p.p_B.y(), kTableHeight / 2);
    yaml += table;
  }
  return yaml;
}

double Pitch(const robot_state_t& s) {
  const Eigen::Quaterniond q(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
}

struct Outcome {
  std::string stage = "setup";  // last stage entered
  std::string failure;          // empty on success
  double grasp_width = 0, grasp_score = 0, max_lift = 0;
  bool success = false;
};

// A unit set of the grasp sequence and what ends it.
struct Stage {
  const char* name;
  int32_t arm_units, base_units;
  int8_t gait, gripper;
  int32_t done_bits;  // in ARM_STATUS.reached; 0: see `close`
  double timeout_s;
  bool close = false;  // ends on object_in_gripper (success) or a closed gripper (failure)
  bool lift = false;   // the grasp raised by kLiftHeight, from the grasp point (as the supervisor)
};

Outcome RunPlacement(const Placement& p) {
  Outcome out;
  std::string error;
  scenario::Scenario scenario;
  if (!scenario::LoadScenarioString(ScenarioYaml(p), "placement", &scenario, &error)) {
    out.failure = error;
    return out;
  }
  testing::GraphOptions options;
  auto graph = testing::GraphHarness::Create(scenario, options, &error);
  if (!graph) {
    out.failure = error;
    return out;
  }
  bus::Bus& bus = graph->bus();
  const bool trace = std::getenv("QUADSAG_GRASP_TRACE") != nullptr;

  // The test driver: the current unit set as SAG_COMMAND at 50 Hz of robot time.
  sag_command_t cmd{};
  cmd.side = 1;
  cmd.gripper_mode = arm_command_t::GRIPPER_HOLD;
  cmd.gripper_force = 40;  // SagOptions::gripper_force
  cmd.ee_object_distance = 0.6;
  int64_t sequence = 0;
  bus::Publisher<sag_command_t> sag_pub(bus, ch::kSagCommand);
  bus::Subscriber<robot_state_t> states(bus, ch::kRobotState, 4, [&](const robot_state_t& s) {
    if (s.utime % 20000 != 0) return;
    cmd.utime = s.utime;
    cmd.sequence = ++sequence;
    sag_pub.Publish(cmd);
  });
  bus::Subscriber<arm_status_t> status(bus, ch::kArmStatus, 4);
  bus::Subscriber<grasp_candidates_t> candidates(bus, ch::kGraspCandidates, 4);
  bus::Publisher<grasp_request_t> request_pub(bus, ch::kGraspRequest, 1024);
  bus::Subscriber<detections_t> detections(bus, ch::kDetections, 4);
  bus::Subscriber<camera_frame_t> frames(bus, ch::kCamera, 2);
  bus::Subscriber<base_command_t> base_commands(bus, ch::kBaseCommand, 2);

  auto Trace = [&](const char* stage_name) {
    if (!trace || !status.has_message()) return;
    const arm_status_t& s = status.latest();
    if (s.utime % 100000 < 20000) {
      std::printf(
          "  %6.2f %-13s wrist_B %+.2f %+.2f %+.2f ee_W %+.2f %+.2f %+.2f reached %x "
          "grip %.3f in %d base z %.3f pitch %.3f visible %d\n",
          s.utime * 1e-6, stage_name, s.p_B_wrist[0], s.p_B_wrist[1], s.p_B_wrist[2], s.p_W_ee[0],
          s.p_W_ee[1], s.p_W_ee[2], s.reached, s.gripper_opening, s.object_in_gripper,
          states.latest().p_WB[2], Pitch(states.latest()), s.target_visible);
      {
        const sim_truth_t t = graph->Truth();
        if (t.num_objects > 0)
          std::printf("         truth target %.3f %.3f %.3f lift %.3f held %d\n",
                      t.objects[0].p_W[0], t.objects[0].p_W[1], t.objects[0].p_W[2], t.target_lift,
                      t.object_held);
      }
      if (base_commands.has_message()) {
        const base_command_t& b = base_commands.latest();
        std::printf("         base cmd gait %d v %.2f h %.3f pitch %.3f quat %.4f %.4f %.4f %.4f\n",
                    b.gait, b.v_B[0], b.body_height, b.pitch, states.latest().quat_WB[0],
                    states.latest().quat_WB[1], states.latest().quat_WB[2],
                    states.latest().quat_WB[3]);
      }
      if (detections.has_message()) {
        const detections_t& d = detections.latest();
        std::printf("         detections t %.3f class %s has %d since %d n %d\n", d.utime * 1e-6,
                    d.target_class.c_str(), d.has_target, d.frames_since_seen, d.num_detections);
      }
    }
  };
  auto DumpFrame = [&](const char* file) {
    if (!trace || !frames.has_message()) return;
    const camera_frame_t& f = frames.latest();
    FILE* ppm = std::fopen(file, "wb");
    if (ppm) {
      std::fprintf(ppm, "P6 %d %d 255\n", f.color_intrinsics.width, f.color_intrinsics.height);
      std::fwrite(f.color.data(), 1, f.color.size(), ppm);
      std::fclose(ppm);
    }
    std::printf("  frame t %.3f %dx%d encoding %d\n", f.utime * 1e-6, f.color_intrinsics.width,
                f.color_intrinsics.height, f.color_encoding);
  };
  // A close-up from the side of the hand, for debugging (QUADSAG_GRASP_TRACE).
  auto DumpView = [&](const char* file, const Vector3d& p_W_look, const Vector3d& offset) {
    if (!trace) return;
    render::Camera cam;
    cam.model.width = 424;
    cam.model.height = 240;
    cam.model.fx = cam.model.fy = 300;
    cam.model.cx = 212;
    cam.model.cy = 120;
    const auto X = render::LookAt(p_W_look + offset, p_W_look, Vector3d::UnitZ());
    if (!X) return;
    cam.X_WC = *X;
    render::Images images(424, 240);
    std::string why;
    if (!graph->sim().RenderView(cam, &images, &why)) return;
    FILE* ppm = std::fopen(file, "wb");
    if (!ppm) return;
    std::fprintf(ppm, "P6 %d %d 255\n", images.width(), images.height());
    std::fwrite(images.rgb().data(), 1, images.rgb().size(), ppm);
    std::fclose(ppm);
  };
  // 1. The search posture (the camera looks down ahead), then where the approach phase leaves
  // the robot: standing, the wrist at its servoing position
  // (ARM_WRIST_POSITION) and the camera centred on the object (ARM_VISUAL_SERVOING).
  cmd.arm_units = Cmd::ARM_HOME_POSTURE;
  cmd.base_units = Cmd::BASE_MAINTAIN_POSE;
  graph->RunUntil(
      [&] { return status.has_message() && (status.latest().reached & Cmd::ARM_HOME_POSTURE); },
      5.0);
  cmd.arm_units = int32_t{Cmd::ARM_WRIST_POSITION} | Cmd::ARM_VISUAL_SERVOING;
  const bool aligned = graph->RunUntil(
      [&] {
        Trace("align");
        if (std::abs(graph->time() - 3.0) < 1e-6) DumpFrame("grasp_trace_align.ppm");
        return status.has_message() && status.latest().target_visible &&
               (status.latest().reached & Cmd::ARM_WRIST_POSITION) &&
               status.latest().image_error_norm < 0.05;
      },
      8.0);
  if (!aligned) {
    out.failure = "the camera never centred the object";
    return out;
  }
  // ... and the base trotted until the end-effector is 0.6 m from the object (the Walk unit).
  cmd.base_units = int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} | Cmd::BASE_ROTATE_YAW_AS_EE;
  cmd.gait = base_command_t::GAIT_TROT;
  const int64_t walk_sequence = sequence + 1;
  const bool walked = graph->RunUntil(
      [&] {
        Trace("walk");
        return status.has_message() && status.latest().sag_sequence >= walk_sequence &&
               (status.latest().reached & (int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} << 16));
      },
      15.0);
  if (!walked) {
    out.failure = "the approach walk did not end";
    return out;
  }
  cmd.base_units = Cmd::BASE_MAINTAIN_POSE;
  cmd.gait = base_command_t::GAIT_STAND;
  graph->Run(0.5);  // standing still, a fresh frame of the centred object

  DumpFrame("grasp_trace_request.ppm");
  // 2. Ask for grasps.
  out.stage = "request";

  grasp_request_t req{};
  req.utime = static_cast<int64_t>(graph->time() * 1e6);
  req.request_id = 1;
  req.target_class = scenario.target.object_class;
  req.max_grasps = 5;
  request_pub.Publish(req);
  if (!graph->RunUntil([&] { return candidates.has_message(); }, 3.0)) {
    out.failure = "no GRASP_CANDIDATES reply";
    return out;
  }
  const grasp_candidates_t& reply = candidates.latest();
  if (!reply.success || reply.num_grasps < 1) {
    out.failure = "no grasp: " + reply.failure_reason;
    return out;
  }
  cmd.has_grasp = true;
  cmd.grasp = reply.grasps[0];
  if (trace) {
    const grasp_t& g = cmd.grasp;
    std::printf("  grasp tcp %.3f %.3f %.3f quat %.2f %.2f %.2f %.2f pre %.3f %.3f %.3f\n",
                g.p_W_tcp[0], g.p_W_tcp[1], g.p_W_tcp[2], g.quat_WG[0], g.quat_WG[1], g.quat_WG[2],
                g.quat_WG[3], g.p_W_pregrasp[0], g.p_W_pregrasp[1], g.p_W_pregrasp[2]);
  }
  out.grasp_width = cmd.grasp.width;
  out.grasp_score = cmd.grasp.score;

  // 3. The grasp sequence (sag_nodes.cpp registers the same unit sets).
  const int8_t kStand = base_command_t::GAIT_STAND, kTrot = base_command_t::GAIT_TROT;
  const int8_t kOpen = arm_command_t::GRIPPER_OPEN, kClose = arm_command_t::GRIPPER_CLOSE;
  const int32_t kServo = Cmd::ARM_VISUAL_SERVOING;
  const Stage stages[] = {
      {"adjust_height", int32_t{Cmd::ARM_WRIST_ADJUST_HEIGHT} | kServo, Cmd::BASE_MAINTAIN_POSE,
       kStand, kOpen, Cmd::ARM_WRIST_ADJUST_HEIGHT, 10},
      {"move_forward", int32_t{Cmd::ARM_WRIST_ADJUST_HEIGHT} | kServo, Cmd::BASE_MOVE_FORWARD_GRASP,
       kTrot, kOpen, int32_t{Cmd::BASE_MOVE_FORWARD_GRASP} << 16, 15},
      {"adjust_pitch", int32_t{Cmd::ARM_WRIST_ADJUST_HEIGHT} | kServo, Cmd::BASE_ADJUST_PITCH,
       kStand, kOpen, int32_t{Cmd::BASE_ADJUST_PITCH} << 16, 10},
      {"reach", Cmd::ARM_GRASP_POSE, Cmd::BASE_ADJUST_PITCH, kStand, kOpen, Cmd::ARM_GRASP_POSE,
       12},
      {"close", Cmd::ARM_GRASP_POSE, Cmd::BASE_ADJUST_PITCH, kStand, kClose, 0, 3, true},
      {"lift", Cmd::ARM_GRASP_POSE, Cmd::BASE_ADJUST_PITCH, kStand, kClose, Cmd::ARM_GRASP_POSE, 8,
       false, true},
  };
  for (const Stage& st : stages) {
    out.stage = st.name;
    cmd.arm_units = st.arm_units;
    cmd.base_units = st.base_units;
    cmd.gait = st.gait;
    cmd.gripper_mode = st.gripper;
    if (st.lift) {
      for (int i = 0; i < 3; ++i) cmd.grasp.p_W_pregrasp[i] = cmd.grasp.p_W_tcp[i];
      cmd.grasp.p_W_tcp[2] += kLiftHeight;
    }
    const int64_t first = sequence + 1;
    const double start_ee_height = status.has_message() ? status.latest().p_W_ee[2] : 0.0;
    bool failed = false;
    const bool done = graph->RunUntil(
        [&] {
          if (!status.has_message()) return false;
          const arm_status_t& s = status.latest();
          Trace(st.name);
          if (s.sag_sequence < first) return false;
          if (st.close) {
            if (s.object_in_gripper) return true;
            failed = s.gripper_opening <= 0.004;
            return failed;
          }
          if (st.lift) {  // most of the way up (12 cm; the lift command stays on for the hold),
                          // still holding
            if (!s.object_in_gripper) return failed = true;
            if (s.p_W_ee[2] - start_ee_height >= 0.6 * kLiftHeight) return true;
          }
          return (s.reached & st.done_bits) == st.done_bits;
        },
        st.timeout_s);
    out.max_lift = std::max(out.max_lift, graph->Truth().target_lift);
    {
      const sim_truth_t t = graph->Truth();
      const Vector3d p_W_target(t.objects[0].p_W[0], t.objects[0].p_W[1], t.objects[0].p_W[2]);
      DumpView((std::string("grasp_trace_") + st.name + "_side.ppm").c_str(), p_W_target,
               Vector3d(0.0, -0.5, 0.15));
      DumpView((std::string("grasp_trace_") + st.name + "_front.ppm").c_str(), p_W_target,
               Vector3d(0.5, 0.0, 0.25));
    }
    if (failed) {
      out.failure = st.lift ? "dropped while lifting" : "gripper closed on nothing";
      return out;
    }
    if (!done) {
      out.failure = std::string(st.name) + " timed out";
      return out;
    }
  }
  // 4. Hold the lifted object for 3 s; SIM_TRUTH judges as `sag run` does: 3 s without a break
  // (a contact that flickers for a step restarts the interval), within 6 s.
  out.stage = "hold";
  double held_since = -1;
  const bool held = graph->RunUntil(
      [&] {
        const sim_truth_t t = graph->Truth();
        out.max_lift = std::max(out.max_lift, t.target_lift);
        if (!(t.object_lifted && t.object_held)) {
          held_since = -1;
          return false;
        }
        if (held_since < 0) held_since = graph->time();
        return graph->time() - held_since >= 3.0;
      },
      6.0, 50);
  if (!held) {
    out.failure = "not lifted and held for 3 s";
    return out;
  }
  out.success = true;
  return out;
}

// Placements in front of the robot, a third of them on a table; bottles, boxes and balls in
// turn, their sizes drawn from the benchmark's class ranges (configs/benchmarks/sag.yaml).
std::vector<Placement> Placements(int n) {
  std::mt19937_64 rng(20261217);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<Placement> list;
  for (int i = 0; i < n; ++i) {
    Placement p;
    p.kind = static_cast<Kind>(i % 3);
    p.table = (i / 3) % 3 == 2;
    p.p_B = Vector3d(uniform(1.6, 1.9), uniform(-0.3, 0.3), 0);
    p.yaw = uniform(-1.5, 1.5);
    if (p.kind == Kind::kBottle)
      p.size = Vector3d(uniform(0.028, 0.04), uniform(0.16, 0.26), 0);
    else if (p.kind == Kind::kBox)
      p.size = Vector3d(uniform(0.04, 0.07), uniform(0.05, 0.08), uniform(0.08, 0.16));
    else
      p.size = Vector3d(uniform(0.03, 0.04), 0, 0);
    list.push_back(p);
  }
  return list;
}

// CTest runs each placement as its own test (tests/grasping/CMakeLists.txt: grasp_sim_<i>,
// QUADSAG_GRASP_ONLY=i) so they spread over the cores; each writes its outcome for the summary.
int NumPlacements() {
  const char* env = std::getenv("QUADSAG_GRASP_PLACEMENTS");
  return env ? std::max(1, std::atoi(env)) : 45;
}
std::string ResultFile(int i) {
  const char* dir = std::getenv("QUADSAG_GRASP_RESULTS");
  return std::string(dir ? dir : QUADSAG_BINARY_DIR "/grasp_sim") + "/placement_" +
         std::to_string(i) + ".txt";
}

TEST(GraspSim, Placement) {
  const char* only_env = std::getenv("QUADSAG_GRASP_ONLY");
  if (only_env == nullptr) GTEST_SKIP() << "QUADSAG_GRASP_ONLY=i selects the placement";
  const int only = std::atoi(only_env);
  ASSERT_GE(only, 0);
  const Placement p = Placements(only + 1)[static_cast<std::size_t>(only)];
  const std::string file = ResultFile(only);
  std::filesystem::remove(file);  // never a stale outcome
  const Outcome o = RunPlacement(p);
  std::printf("%-40s %-8s %-13s  %.3f  %.2f  %.3f  %s\n", Describe(p).c_str(),
              o.success ? "grasped" : "failed", o.stage.c_str(), o.grasp_width, o.grasp_score,
              o.max_lift, o.failure.c_str());
  std::filesystem::create_directories(std::filesystem::path(file).parent_path());
  std::ofstream out(file);
  out << KindName(p.kind) << " " << (o.success ? 1 : 0) << " " << o.stage << "\n";
  ASSERT_TRUE(out.good()) << "cannot write " << file;
  // A setup failure (bad scenario, no graph) is a test failure; a failed grasp is a statistic.
  EXPECT_NE(o.stage, "setup") << o.failure;
}

TEST(GraspSim, SuccessPerClass) {
  const int n = NumPlacements();
  std::map<std::string, std::pair<int, int>> per_class;  // grasped, tried
  for (int i = 0; i < n; ++i) {
    std::ifstream in(ResultFile(i));
    ASSERT_TRUE(in.good()) << "no result for placement " << i << " (" << ResultFile(i)
                           << "): run the grasp_sim_<i> tests first";
    std::string kind, stage;
    int success = 0;
    in >> kind >> success >> stage;
    per_class[kind].first += success;
    ++per_class[kind].second;
  }
  for (const auto& [kind, c] : per_class)
    std::printf("%s: %d of %d grasped (%.0f %%)\n", kind.c_str(), c.first, c.second,
                100.0 * c.first / c.second);
  // Measured (2026-12-17, 45 placements, model-based grasps): bottles 15/15, boxes 15/15, balls
  // 15/15 (before them, on issue 8's 24 placements: bottles 10/10, boxes 6/10, balls 2/4). One
  // placement per class of margin for another machine's rounding.
  for (const auto& [kind, c] : per_class)
    EXPECT_GE(c.first, c.second - kAllowedFailures.at(kind))
        << kind << ": " << c.first << " of " << c.second;
}

}  // namespace
}  // namespace quadsag
