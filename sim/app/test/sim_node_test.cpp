#include "quadsag/simnode/sim_node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <thread>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace quadsag::simnode {
namespace {

model::RobotDescription Robot() {
  model::RobotDescription d;
  std::string error;
  EXPECT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &d,
                                          &error))
      << error;
  return d;
}

SimNodeOptions Options() {
  SimNodeOptions o;
  std::string error;
  EXPECT_TRUE(LoadSimNodeOptions(QUADSAG_SOURCE_DIR "/configs/sim/sim.yaml", &o, &error)) << error;
  return o;
}

// Lockstep with stand-ins for the trunk (every 4 ms) and arm (every ms) controllers, no camera,
// starting at once; `timeout_s` per step.
SimNodeOptions TwoParticipantOptions(double timeout_s) {
  SimNodeOptions o = Options();
  o.participants = {{"trunk_controller", "LEG_COMMAND", "period", 4},
                    {"arm_controller", "ARM_COMMAND", "period", 1}};
  o.camera.enabled = false;
  o.lockstep_start_timeout_s = 0;
  o.lockstep_timeout_s = timeout_s;
  return o;
}

// A stand-in for the controllers, answering every state inside the simulator's own Handle()
// (memq delivers in the caller's thread): joint PD at the home posture.
class HoldController {
 public:
  HoldController(bus::Bus& bus, const model::RobotModel& model, int64_t stop_after_us = INT64_MAX)
      : model_(model),
        stop_after_us_(stop_after_us),
        legs_(bus, bus::channels::kLegCommand),
        arm_(bus, bus::channels::kArmCommand),
        state_(bus, bus::channels::kRobotState, 200,
               [this](const robot_state_t& s) { OnState(s); }) {}
  int answered = 0;

 private:
  void OnState(const robot_state_t& s) {
    if (s.utime >= stop_after_us_) return;
    const auto home = model_.home_leg_q();
    if (s.utime % 4000 == 0) {
      leg_command_t c{};
      c.utime = s.utime;
      for (int i = 0; i < 12; ++i) c.q_des[i] = home[i], c.kp[i] = 400, c.kd[i] = 26;
      legs_.Publish(c);
    }
    arm_command_t a{};
    a.utime = s.utime;
    for (int i = 0; i < 7; ++i) a.q_des[i] = model_.arm().home_q()[i], a.kp[i] = 60, a.kd[i] = 6;
    arm_.Publish(a);
    ++answered;
  }
  const model::RobotModel& model_;
  int64_t stop_after_us_;
  bus::Publisher<leg_command_t> legs_;
  bus::Publisher<arm_command_t> arm_;
  bus::Subscriber<robot_state_t> state_;
};

std::vector<sim_truth_t> RunOnce(double seconds) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.participants = {{"trunk_controller", "LEG_COMMAND", "period", 4},
                    {"arm_controller", "ARM_COMMAND", "period", 1}};
  o.lockstep_start_timeout_s = 0;
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  EXPECT_NE(node, nullptr) << error;
  EXPECT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                     std::nullopt, &error))
      << error;
  HoldController controller(*bus, node->world().model());
  std::vector<sim_truth_t> truths;
  bus::Subscriber<sim_truth_t> truth(*bus, bus::channels::kSimTruth, 200,
                                     [&](const sim_truth_t& t) { truths.push_back(t); });
  node->Run(seconds);
  bus->HandleAvailable();
  EXPECT_EQ(node->counters().lockstep_timeouts, 0);
  EXPECT_GT(controller.answered, 0);
  return truths;
}

TEST(SimNode, LockstepRunsAreIdentical) {
  const auto a = RunOnce(1.0);
  const auto b = RunOnce(1.0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 99u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].utime, b[i].utime);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a[i].p_WB[k], b[i].p_WB[k]) << i;
    for (int o = 0; o < a[i].num_objects; ++o)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(a[i].objects[o].p_W[k], b[i].objects[o].p_W[k]);
  }
  EXPECT_FALSE(a.back().robot_fallen);
  EXPECT_EQ(a.back().target_name, "bottle1");
}

// A participant that goes silent (killed, stopped) is dropped after lockstep_drop_after
// timeouts, and waited for again once it answers again (restarted, resumed).
TEST(SimNode, LockstepDropsASilentParticipantAndTakesItBackWhenItAnswers) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  // The trunk controller goes silent; the arm controller answers every step throughout.
  SimNodeOptions o = TwoParticipantOptions(0.001);
  o.lockstep_drop_after = 3;
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/empty.yaml",
                                     std::nullopt, &error))
      << error;
  // Answers every state except those in two silent windows of 50 ms.
  const auto silent = [](int64_t t) {
    return (t >= 100000 && t < 150000) || (t >= 250000 && t < 300000);
  };
  bus::Publisher<arm_command_t> arm(*bus, bus::channels::kArmCommand);
  bus::Publisher<leg_command_t> legs(*bus, bus::channels::kLegCommand);
  bus::Subscriber<robot_state_t> state(*bus, bus::channels::kRobotState, 200,
                                       [&](const robot_state_t& s) {
                                         arm_command_t a{};
                                         a.utime = s.utime;
                                         arm.Publish(a);
                                         if (silent(s.utime) || s.utime % 4000 != 0) return;
                                         leg_command_t l{};
                                         l.utime = s.utime;
                                         legs.Publish(l);
                                       });
  node->Run(0.4);
  // Each window: three timeouts in a row for the trunk (the arm's answers in between do not
  // clear them), then the steps go on without it; its next answer brings it back, so the second
  // window is waited for (and timed out) again.
  EXPECT_EQ(node->counters().lockstep_timeouts, 6);
  EXPECT_EQ(node->counters().lockstep_rejoins, 2);
}

TEST(SimNode, WatchdogPutsTheLegsIntoDampingWhenCommandsStop) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.participants.clear();
  o.camera.enabled = false;
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/empty.yaml",
                                     std::nullopt, &error))
      << error;
  HoldController controller(*bus, node->world().model(), /*stop_after_us=*/300000);
  std::vector<std::pair<int64_t, int8_t>> modes;
  bus::Subscriber<robot_state_t> state(*bus, bus::channels::kRobotState, 200,
                                       [&](const robot_state_t& s) {
                                         modes.emplace_back(s.utime, s.leg_mode);
                                       });
  node->Run(0.5);
  bus->HandleAvailable();
  // Commanded while commands flow, damping once the last one is older than 50 ms.
  int64_t first_damping = -1;
  for (const auto& [t, m] : modes)
    if (t > 100000 && m == robot_state_t::MODE_DAMPING && first_damping < 0) first_damping = t;
  EXPECT_GT(first_damping, 300000);
  EXPECT_LE(first_damping, 300000 + 52000);
  EXPECT_EQ(node->world().leg_watchdog_trips(), 1);
  EXPECT_EQ(node->world().arm_watchdog_trips(), 1);
  EXPECT_TRUE(node->world().leg_damping());
}

TEST(SimNode, PublishesCameraFramesAtTheirRateWithIntrinsics) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.participants.clear();
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                     std::nullopt, &error));
  HoldController controller(*bus, node->world().model());
  std::vector<int64_t> stamps;
  bus::Subscriber<camera_frame_t> frames(*bus, bus::channels::kCamera, 50,
                                         [&](const camera_frame_t& f) {
                                           stamps.push_back(f.utime);
                                         });
  node->Run(1.0);
  bus->HandleAvailable();
  ASSERT_EQ(stamps.size(), 15u);  // 15 Hz
  EXPECT_EQ(frames.counters().rejected, 0u);
  const camera_frame_t& f = frames.latest();
  EXPECT_EQ(f.color_intrinsics.width, 424);
  EXPECT_DOUBLE_EQ(f.color_intrinsics.fx, 314.625);
  int valid_depth = 0;
  for (int i = 0; i < f.depth_size / 2; ++i)
    valid_depth += (f.depth[2 * i] | (f.depth[2 * i + 1] << 8)) != 0;
  EXPECT_GT(valid_depth, f.depth_size / 2 / 8);  // the ground is in view
}

// The robot's own links are in the rendered scene: the trunk hides what is behind it.
TEST(SimNode, TheTrunkOccludesObjectsBehindIt) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.participants.clear();
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  scenario::Scenario s;
  ASSERT_TRUE(scenario::LoadScenario(QUADSAG_SOURCE_DIR "/configs/scenarios/box_ground.yaml", &s,
                                     &error))
      << error;
  ASSERT_EQ(s.objects.size(), 1u);
  // A box just behind the trunk, below the trunk's top, seen from in front of the robot at
  // trunk height: hidden. Moved sideways out of the trunk's shadow: seen.
  // (In the air at trunk height: nothing steps, so it does not fall.)
  s.objects[0].size.box = Eigen::Vector3d(0.1, 0.1, 0.1);
  s.objects[0].pose.xyz = Eigen::Vector3d(-0.9, 0.0, 0.6);
  ASSERT_TRUE(node->LoadScenario(s, &error)) << error;
  render::Camera camera;
  camera.model = render::ModelFromHorizontalFov(320, 240, 1.0);
  camera.X_WC = *render::LookAt(Eigen::Vector3d(3.0, 0, 0.6), Eigen::Vector3d(-0.9, 0, 0.6),
                                Eigen::Vector3d::UnitZ());
  render::Images images(320, 240);
  ASSERT_TRUE(node->RenderView(camera, &images, &error)) << error;
  auto count = [&](int32_t id) {
    int n = 0;
    for (int32_t v : images.instance()) n += v == id;
    return n;
  };
  const int object_id = 1000;  // first scenario object
  EXPECT_EQ(count(object_id), 0);
  int robot_pixels = 0;
  for (int32_t v : images.instance()) robot_pixels += v > 0 && v < 1000;
  EXPECT_GT(robot_pixels, 1000);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(-0.9, 1.0, 0.6);
  ASSERT_TRUE(node->mutable_world().SetObjectPose(s.objects[0].name, X_WO, &error)) << error;
  ASSERT_TRUE(node->RenderView(camera, &images, &error)) << error;
  EXPECT_GT(count(object_id), 40);  // a 0.1 m box 3.9 m away: about 7 x 7 px
}

TEST(SimNode, ObeysSimControlAndCountsBadCommands) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.participants.clear();
  o.camera.enabled = false;
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                     std::nullopt, &error));
  HoldController controller(*bus, node->world().model());
  bus::Publisher<sim_control_t> control(*bus, bus::channels::kSimControl);
  auto send = [&](sim_control_t c) {
    ASSERT_TRUE(control.Publish(c)) << control.last_error();
    node->StepLockstep();  // handles it
  };
  node->Run(0.1);
  sim_control_t c{};
  c.quat_W[0] = 1;
  c.command = sim_control_t::PAUSE;
  send(c);
  const int64_t paused_at = node->world().time_us();
  for (int i = 0; i < 20; ++i) node->StepLockstep();
  EXPECT_TRUE(node->paused());
  EXPECT_EQ(node->world().time_us(), paused_at);
  c.command = sim_control_t::RESUME;
  send(c);
  node->Run(0.2);
  EXPECT_GT(node->world().time_us(), paused_at);

  c.command = sim_control_t::SET_OBJECT_POSE;
  c.body = "bottle1";
  c.p_W[0] = 2.0, c.p_W[1] = -0.5, c.p_W[2] = 0.111;
  send(c);
  sim_truth_t truth;
  node->world().GetTruth(&truth);
  EXPECT_NEAR(truth.objects[0].p_W[0], 2.0, 1e-3);
  EXPECT_NEAR(truth.objects[0].p_W[1], -0.5, 1e-3);

  c.command = sim_control_t::APPLY_FORCE;
  c.body = "nosuchbody";
  c.duration = 1;
  send(c);
  EXPECT_EQ(node->counters().control_errors, 1);

  c.command = sim_control_t::RESET;
  send(c);
  node->world().GetTruth(&truth);
  EXPECT_LT(node->world().time_us(), 5000);
  EXPECT_NEAR(truth.objects[0].p_W[0], 1.6, 1e-3);  // back to the scenario's start
}

// A RESET restarts the robot clock. Every process refuses the first two states of the new
// clock (quadsag/bus/clock.hpp), so lockstep does not wait for their answers (a soak counted
// about 4 timeouts per reset), and a command stamped on the old clock, still in flight, is a
// restart drop, not a reject.
TEST(SimNode, ALockstepResetWaitsForNoAnswerTheClockRestartRefuses) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  const SimNodeOptions o = TwoParticipantOptions(0.02);
  auto node = SimNode::Create(*bus, Robot(), o, &error);
  ASSERT_NE(node, nullptr) << error;
  ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                     std::nullopt, &error));
  HoldController controller(*bus, node->world().model());
  bus::Publisher<sim_control_t> control(*bus, bus::channels::kSimControl);
  bus::Publisher<arm_command_t> stale_arm(*bus, bus::channels::kArmCommand);
  std::map<std::string, int64_t> counters;
  bus::Subscriber<heartbeat_t> beats(*bus, bus::channels::kHeartbeat, 50,
                                     [&](const heartbeat_t& h) {
                                       for (int i = 0; i < h.num_counters; ++i)
                                         counters[h.counter_names[i]] = h.counter_values[i];
                                     });
  node->Run(1.2);  // a reset more than the clock tolerance (1 s) on: a restart, not a step back
  ASSERT_EQ(node->counters().lockstep_timeouts, 0);
  const int64_t old_time = node->world().time_us();
  sim_control_t c{};
  c.quat_W[0] = 1;
  c.command = sim_control_t::RESET;
  ASSERT_TRUE(control.Publish(c));
  arm_command_t late{};  // the arm controller's answer to the last state before the reset
  late.utime = old_time;
  ASSERT_TRUE(stale_arm.Publish(late));
  node->StepLockstep();  // handles both
  ASSERT_LT(node->world().time_us(), 5000);
  node->Run(0.6);
  // Heartbeats come at 2 Hz of wall time: wait for the next one.
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  node->StepLockstep();
  bus->HandleAvailable();
  EXPECT_EQ(node->counters().scenario_loads, 2);
  EXPECT_EQ(node->counters().lockstep_timeouts, 0);
  // The late answer, and the stand-in's answer to the old clock's last state (published in the
  // step that handled the RESET).
  EXPECT_EQ(counters["ARM_COMMAND.restart_drops"], 2);
  EXPECT_EQ(counters["ARM_COMMAND.rejected"], 0);
  EXPECT_EQ(counters["LEG_COMMAND.rejected"], 0);
  EXPECT_EQ(counters["lockstep_timeouts"], 0);
}

TEST(SimNode, BadConfigurationsAreRejected) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  SimNodeOptions o = Options();
  o.camera.width = 333;
  EXPECT_EQ(SimNode::Create(*bus, Robot(), o, &error), nullptr);
  EXPECT_NE(error.find("camera: the wrist camera has no 333x240 mode"), std::string::npos)
      << error;
  o = Options();
  o.participants = {{"detector", "DETECTIONS", "period", 1}};
  EXPECT_EQ(SimNode::Create(*bus, Robot(), o, &error), nullptr);
  EXPECT_EQ(error, "sim options: participants: detector answers DETECTIONS per frame (on: frame)");
}

// The driver's E-stop (contract, "E-stop"): with commands flowing, ENGAGE damps both subsystems
// from the next step on and stays latched while commands keep coming (they are ignored and
// counted); the driver repeats ENGAGE; RESET is answered with RELEASED and commands are obeyed
// again. With estop_enabled false (a faulty driver on purpose) nothing happens.
TEST(SimNode, EstopDampsWithinAStepLatchesAndReleasesOnReset) {
  for (const bool enabled : {true, false}) {
    SCOPED_TRACE(enabled ? "E-stop enabled" : "E-stop disabled");
    std::string error;
    auto bus = bus::Bus::Open("memq://", &error);
    SimNodeOptions o = Options();
    o.participants.clear();
    o.camera.enabled = false;
    o.estop_enabled = enabled;
    auto node = SimNode::Create(*bus, Robot(), o, &error);
    ASSERT_NE(node, nullptr) << error;
    ASSERT_TRUE(node->LoadScenarioFile(QUADSAG_SOURCE_DIR "/configs/scenarios/empty.yaml",
                                       std::nullopt, &error))
        << error;
    HoldController controller(*bus, node->world().model());
    bus::Estop op(*bus, bus::EstopRole::kNode, "operator");
    int repeats = 0, released = 0;
    bus::Subscriber<estop_t> seen(*bus, bus::channels::kEstop, 64, [&](const estop_t& m) {
      if (m.source != "sim") return;
      repeats += m.command == estop_t::ENGAGE;
      released += m.command == estop_t::RELEASED;
    });
    struct Mode {
      int64_t t;
      int8_t legs, arm;
    };
    std::vector<Mode> modes;
    bus::Subscriber<robot_state_t> state(*bus, bus::channels::kRobotState, 200,
                                         [&](const robot_state_t& s) {
                                           modes.push_back({s.utime, s.leg_mode, s.arm_mode});
                                           if (s.utime == 200'000) op.Send(estop_t::ENGAGE);
                                           if (s.utime == 400'000) op.Send(estop_t::RESET);
                                         });
    node->Run(0.5);
    bus->HandleAvailable();
    const auto damping = [](const Mode& m) {
      return m.legs == robot_state_t::MODE_DAMPING && m.arm == robot_state_t::MODE_DAMPING;
    };
    int64_t first_damping = -1, commanded_while_latched = 0, commanded_again = -1;
    for (const Mode& m : modes) {
      if (m.t <= 200'000) continue;
      if (m.t <= 400'000) {
        if (damping(m) && first_damping < 0) first_damping = m.t;
        if (first_damping >= 0 && !damping(m)) ++commanded_while_latched;
      } else if (!damping(m) && commanded_again < 0) {
        commanded_again = m.t;
      }
    }
    if (!enabled) {
      EXPECT_EQ(first_damping, -1);
      EXPECT_EQ(repeats + released, 0);
      continue;
    }
    EXPECT_GT(first_damping, 200'000);
    EXPECT_LE(first_damping, 202'000);  // the contract's bound is 10 ms
    EXPECT_EQ(commanded_while_latched, 0);
    EXPECT_GE(repeats, 1);
    EXPECT_EQ(released, 3);
    EXPECT_GT(commanded_again, 400'000);
    EXPECT_LE(commanded_again, 410'000);
    EXPECT_FALSE(node->world().estop());
    EXPECT_GT(node->world().estop_ignored_commands_ref(), 150);  // the arm's, at 1 kHz
    EXPECT_EQ(node->world().leg_watchdog_trips(), 0);  // an E-stop is no watchdog trip
  }
}

}  // namespace
}  // namespace quadsag::simnode
