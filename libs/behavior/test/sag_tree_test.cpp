// The SAG tree (configs/trees/sag.xml) driven by scripted inputs: a fake arm controller that
// reaches each commanded unit after a few ticks, a fake detector and a fake grasp generator.
#include <gtest/gtest.h>

#include "quadsag/testing/allocation_counter.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <map>
#include <new>
#include <set>
#include <string>
#include <vector>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/behavior/sag/sag_supervisor.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::behavior::sag {
namespace {

using Cmd = sag_command_t;
constexpr int64_t kTickUs = 20'000;  // 50 Hz
constexpr int kStepsToReach = 3;

std::string Units(int32_t bits, bool base) {
  static const char* kArm[] = {"HOME_POSTURE",        "WRIST_CIRCLE", "WRIST_POSITION",
                               "EE_HEIGHT_ROLL",      "EE_LOOK_BACK", "VISUAL_SERVOING",
                               "WRIST_ADJUST_HEIGHT", "GRASP_POSE",
                               "LOOK_NEAR"};
  static const char* kBase[] = {"MAINTAIN_POSE",    "ROTATE_YAW_PI",      "MOVE_FORWARD_DISTANCE",
                                "ROTATE_YAW_AS_EE", "MOVE_FORWARD_GRASP", "ADJUST_PITCH"};
  std::string s;
  for (int i = 0; i < (base ? 6 : 9); ++i) {
    if (bits & (1 << i)) s += (s.empty() ? "" : "|") + std::string(base ? kBase[i] : kArm[i]);
  }
  return s.empty() ? "-" : s;
}

// One line per distinct command: units, side (only for side units), gait, gripper.
std::string Describe(const sag_command_t& c) {
  std::string s = "arm=" + Units(c.arm_units, false) + " base=" + Units(c.base_units, true);
  if (c.arm_units & (int32_t{Cmd::ARM_WRIST_CIRCLE} | int32_t{Cmd::ARM_EE_LOOK_BACK})) {
    s += c.side > 0 ? " side=left" : " side=right";
  }
  if (c.gait == base_command_t::GAIT_TROT) s += " trot";
  if (c.gripper_mode == arm_command_t::GRIPPER_OPEN) s += " open";
  if (c.gripper_mode == arm_command_t::GRIPPER_CLOSE) s += " close";
  if (c.has_grasp) s += " grasp#" + std::to_string(static_cast<int>(c.grasp.p_W_tcp[0]));
  // The lift: the grasp point raised straight up, the old point as its pre-grasp.
  if (c.has_grasp && c.grasp.p_W_pregrasp[0] == c.grasp.p_W_tcp[0] &&
      c.grasp.p_W_pregrasp[1] == c.grasp.p_W_tcp[1] &&
      c.grasp.p_W_tcp[2] > c.grasp.p_W_pregrasp[2]) {
    s += " lift";
  }
  return s;
}

// Reaches every commanded unit after kStepsToReach consecutive commands containing it.
struct FakeArmController {
  arm_status_t st{};
  std::map<int, int> active;  // bit (base bits << 16, side units keyed by side too) -> steps
  bool object_visible = false;
  std::vector<bool> holds;  // per close: does the gripper close on the object?
  int closes = 0;
  int close_steps = 0;

  void Count(int key, bool on) {
    if (on)
      ++active[key];
    else
      active[key] = 0;
  }
  std::set<int> blocked;  // keys that never reach (e.g. a walk that takes long)
  bool Reached(int key) const {
    if (blocked.count(key)) return false;
    auto it = active.find(key);
    return it != active.end() && it->second >= kStepsToReach;
  }
  void Apply(const sag_command_t& c) {
    st.sag_sequence = c.sequence;
    st.active_arm_units = c.arm_units;
    st.active_base_units = c.base_units;
    st.reached = 0;
    for (int b = 0; b < 9; ++b) {
      const bool on = c.arm_units & (1 << b);
      const bool sided = (1 << b) == Cmd::ARM_WRIST_CIRCLE || (1 << b) == Cmd::ARM_EE_LOOK_BACK;
      for (int side : {-1, 1}) {
        if (!sided && side == 1) continue;
        const int key = (1 << b) * (sided ? 4 + side : 1);
        Count(key, on && (!sided || c.side == side));
        if (Reached(key)) st.reached |= (1 << b);
      }
    }
    for (int b = 0; b < 6; ++b) {
      Count((1 << b) << 16, c.base_units & (1 << b));
      if (Reached((1 << b) << 16)) st.reached |= (1 << b) << 16;
    }
    const bool circle_done = st.reached & Cmd::ARM_WRIST_CIRCLE;
    st.at_left_limit = circle_done && c.side > 0;
    st.at_right_limit = circle_done && c.side < 0;
    st.target_visible = object_visible;
    st.yaw_error = Reached(Cmd::BASE_ROTATE_YAW_AS_EE << 16) ? 0.01 : 0.4;
    if (c.gripper_mode == arm_command_t::GRIPPER_CLOSE) {
      if (close_steps++ == kStepsToReach) {
        const bool hold = closes < static_cast<int>(holds.size()) ? holds[closes] : true;
        ++closes;
        st.object_in_gripper = hold;
        st.gripper_opening = hold ? 0.05 : 0.0;
      }
    } else if (c.gripper_mode == arm_command_t::GRIPPER_OPEN) {
      close_steps = 0;
      st.object_in_gripper = false;
      st.gripper_opening = 0.085;
    }
  }
};

class SagTreeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options.target_class = "ball";
    options.grasp_class = "ball_handle";
    detections.target_class.reserve(64);
    grasps.grasps.resize(3);
    for (int i = 0; i < 3; ++i) grasps.grasps[i].p_W_tcp[0] = i + 1;  // candidate #1, #2, #3
  }
  void Create() {
    std::string error;
    sup =
        SagSupervisor::CreateFromFile(options, QUADSAG_SOURCE_DIR "/configs/trees/sag.xml", &error);
    ASSERT_NE(sup, nullptr) << error;
  }

  // One 50 Hz step of the whole loop. Only Step itself is counted for allocations.
  const SagOutputs& StepOnce() {
    t += kTickUs;
    detections.utime = t;
    detections.has_target = arm.object_visible;
    detections.frames_since_seen = 0;
    detections.target_center_norm[0] = seen_on_right ? 0.2 : -0.2;
    SagInputs in;
    in.arm_status = &arm.st;
    in.detections = &detections;
    in.grasp_candidates = have_reply ? &grasps : nullptr;
    const long before = quadsag::testing::AllocationCount();
    const SagOutputs& out = sup->Step(in, t);
    step_allocations += quadsag::testing::AllocationCount() - before;
    arm.Apply(out.command);
    if (out.has_detector_target) detections.target_class = out.detector_target.class_name;
    if (out.has_grasp_request) {
      ++grasp_requests;
      grasps.request_id = out.grasp_request.request_id;
      grasps.success = grasp_reply_success;
      grasps.num_grasps = 3;
      have_reply = true;
      last_request = out.grasp_request;
    }
    const std::string d = Describe(out.command);
    if (log.empty() || log.back() != d) log.push_back(d);
    phases.insert(ToString(out.phase));
    return out;
  }
  // Steps until pred holds (true) or max_steps pass (false).
  template <class Pred>
  bool StepUntil(Pred pred, int max_steps = 2000) {
    for (int i = 0; i < max_steps; ++i) {
      if (pred(StepOnce())) return true;
    }
    return false;
  }
  bool LogHas(const std::string& line) const {
    return std::find(log.begin(), log.end(), line) != log.end();
  }

  SagOptions options;
  std::unique_ptr<SagSupervisor> sup;
  FakeArmController arm;
  detections_t detections{};
  grasp_candidates_t grasps{};
  grasp_request_t last_request{};
  bool have_reply = false;
  bool grasp_reply_success = true;
  bool seen_on_right = false;
  int grasp_requests = 0;
  int64_t t = 1'000'000'000;
  long step_allocations = 0;
  std::vector<std::string> log;
  std::set<std::string> phases;
};

TEST_F(SagTreeTest, FullSearchApproachGraspSequence) {
  Create();
  // Invisible until the base starts yawing by pi after the first sweep.
  ASSERT_TRUE(StepUntil(
      [](const SagOutputs& o) { return (o.command.base_units & Cmd::BASE_ROTATE_YAW_PI) != 0; }));
  EXPECT_EQ(sup->Step({}, t).phase, Phase::kSearch);  // an empty-input step changes nothing bad
  arm.object_visible = true;
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  const std::vector<std::string> expected = {
      "arm=- base=MAINTAIN_POSE",  // waiting for the detector to confirm the class
      "arm=HOME_POSTURE base=MAINTAIN_POSE",
      "arm=LOOK_NEAR base=MAINTAIN_POSE",  // the ground close ahead, below home's view
      "arm=WRIST_CIRCLE|EE_HEIGHT_ROLL base=MAINTAIN_POSE side=left",
      "arm=EE_LOOK_BACK base=MAINTAIN_POSE side=left",
      "arm=EE_LOOK_BACK base=MAINTAIN_POSE side=right",
      "arm=WRIST_CIRCLE|EE_HEIGHT_ROLL base=MAINTAIN_POSE side=right",
      "arm=EE_LOOK_BACK base=MAINTAIN_POSE side=left",
      "arm=EE_LOOK_BACK base=MAINTAIN_POSE side=right", "arm=HOME_POSTURE base=ROTATE_YAW_PI trot",
      // Approach.
      "arm=WRIST_POSITION|VISUAL_SERVOING base=ROTATE_YAW_AS_EE trot",
      "arm=WRIST_POSITION|VISUAL_SERVOING base=MOVE_FORWARD_DISTANCE|ROTATE_YAW_AS_EE trot",
      // Grasp: detector switch and grasp request hold the robot.
      "arm=- base=MAINTAIN_POSE",
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MAINTAIN_POSE open grasp#1",
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MOVE_FORWARD_GRASP trot open grasp#1",
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#1",
      "arm=GRASP_POSE base=ADJUST_PITCH open grasp#1",
      "arm=GRASP_POSE base=ADJUST_PITCH close grasp#1",
      "arm=GRASP_POSE base=ADJUST_PITCH close grasp#1 lift",
      "arm=- base=MAINTAIN_POSE close",  // done: hold the object
  };
  EXPECT_EQ(log, expected);
  EXPECT_EQ(grasp_requests, 1);
  EXPECT_EQ(last_request.target_class, "ball_handle");
  EXPECT_EQ(last_request.max_grasps, 5);
  EXPECT_EQ(detections.target_class, "ball_handle") << "detector switched to the grasp class";
  EXPECT_EQ(phases, (std::set<std::string>{"search", "approach", "grasp", "done"}));
  EXPECT_EQ(sup->tree().root_status(), NodeStatus::kSuccess);
  EXPECT_EQ(sup->tree().tick_errors(), 0) << sup->tree().last_tick_error();
  EXPECT_EQ(step_allocations, 0) << "Step allocated";
  // Finished: no more ticks, the robot is held.
  const SagOutputs& after = StepOnce();
  EXPECT_EQ(after.phase, Phase::kDone);
  EXPECT_TRUE(after.transitions.empty());
}

TEST_F(SagTreeTest, WalkUsesConfiguredDistanceAndTrot) {
  options.ee_object_distance = 0.75;
  Create();
  arm.object_visible = true;
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) {
    return (o.command.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE) != 0;
  }));
  const SagOutputs& o = StepOnce();
  EXPECT_DOUBLE_EQ(o.command.ee_object_distance, 0.75);
  EXPECT_EQ(o.command.gait, int8_t{base_command_t::GAIT_TROT});  // LCM constants: no definition
  EXPECT_EQ(o.phase, Phase::kApproach);
}

TEST_F(SagTreeTest, LostObjectDuringApproachRestartsSearchOnLastSeenSide) {
  options.object_lost_timeout_s = 0.5;
  Create();
  arm.object_visible = true;
  seen_on_right = true;                                   // last seen right of the image centre
  arm.blocked = {Cmd::BASE_MOVE_FORWARD_DISTANCE << 16};  // a long walk
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) {
    return (o.command.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE) != 0;
  }));
  arm.object_visible = false;
  const int64_t lost_at = t;
  // Still walking for most of the timeout (0.5 s = 25 ticks).
  for (int i = 0; i < 20; ++i) {
    ASSERT_NE(StepOnce().command.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE, 0) << i;
  }
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kSearch; }, 20));
  EXPECT_LE(t - lost_at, 540'000);
  log.clear();
  ASSERT_TRUE(StepUntil(
      [](const SagOutputs& o) { return (o.command.arm_units & Cmd::ARM_WRIST_CIRCLE) != 0; }));
  EXPECT_EQ(log.front(), "arm=HOME_POSTURE base=MAINTAIN_POSE") << "no walking after the loss";
  EXPECT_EQ(log.back(), "arm=WRIST_CIRCLE|EE_HEIGHT_ROLL base=MAINTAIN_POSE side=right")
      << "the new search starts on the side the object was last seen";
  // Found again: the mission continues to the end.
  arm.object_visible = true;
  arm.blocked.clear();
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  EXPECT_EQ(step_allocations, 0);
}

// The grasp is in the world frame: losing sight of the object while the base and wrist are
// placed for it does not abort the attempt, but a placement that never completes times out
// (PlaceTimeout, 20 s) and, with every candidate failing so, the robot searches again.
TEST_F(SagTreeTest, StuckPlacementWithoutSightingReturnsToSearch) {
  Create();
  arm.object_visible = true;
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) {
    return (o.command.base_units & Cmd::BASE_MOVE_FORWARD_GRASP) != 0;
  }));
  EXPECT_EQ(sup->context().phase, Phase::kGrasp);
  arm.blocked = {Cmd::BASE_MOVE_FORWARD_GRASP << 16};
  arm.object_visible = false;
  // Still placing after 10 s without a sighting...
  for (int i = 0; i < 500; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  // ... searching once the attempts have timed out.
  ASSERT_TRUE(
      StepUntil([](const SagOutputs& o) { return o.phase == Phase::kSearch; }, 3 * 1000 + 100));
  const SagOutputs& o = StepOnce();
  EXPECT_EQ(o.command.base_units & Cmd::BASE_MOVE_FORWARD_GRASP, 0);
  EXPECT_EQ(detections.target_class, "ball") << "the search looks for the target class again";
}

TEST_F(SagTreeTest, FailedGraspRetriesWithNextCandidate) {
  Create();
  arm.object_visible = true;
  arm.holds = {false, true};  // the first close grips nothing
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  EXPECT_TRUE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#1"));
  EXPECT_TRUE(LogHas("arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MAINTAIN_POSE open grasp#2"));
  EXPECT_TRUE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#2"));
  EXPECT_FALSE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#3"));
  EXPECT_EQ(arm.closes, 2);
  EXPECT_EQ(grasp_requests, 1) << "the retry uses the candidates already received";
}

TEST_F(SagTreeTest, AllCandidatesFailingIsBoundedAndSearchesAgain) {
  options.max_grasp_attempts = 2;
  options.max_reacquisitions = 1;
  Create();
  arm.object_visible = true;
  arm.holds = {false, false, false, false};
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kFailed; }));
  EXPECT_EQ(arm.closes, 2) << "max_grasp_attempts candidates, then the mission fails";
  EXPECT_EQ(sup->tree().root_status(), NodeStatus::kFailure);
}

TEST_F(SagTreeTest, NothingFoundAfterBoundedRotationsFails) {
  options.max_search_rotations = 2;
  Create();
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kFailed; }, 5000));
  int rotations = 0;
  for (const auto& l : log) rotations += (l == "arm=HOME_POSTURE base=ROTATE_YAW_PI trot");
  EXPECT_EQ(rotations, 2);
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("not_found"), true);
}

TEST_F(SagTreeTest, GraspFailureReplySearchesAgain) {
  options.max_reacquisitions = 2;
  grasp_reply_success = false;
  Create();
  arm.object_visible = true;
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kFailed; }));
  EXPECT_EQ(grasp_requests, 2) << "one request per reacquisition";
}

TEST_F(SagTreeTest, StaleReachedBitsDoNotFinishANewUnit) {
  Create();
  // An ARM_STATUS claiming everything reached, but for an old command.
  arm.st.reached = 0x7fffffff;
  arm.st.sag_sequence = 0;
  arm.object_visible = false;
  SagInputs in;
  in.arm_status = &arm.st;
  detections.utime = t;
  detections.target_class = "ball";
  in.detections = &detections;
  for (int i = 0; i < 5; ++i) {
    t += kTickUs;
    detections.utime = t;
    EXPECT_NE(sup->Step(in, t).command.arm_units, Cmd::ARM_WRIST_CIRCLE) << i;
  }
  EXPECT_EQ(sup->Step(in, t + kTickUs).command.arm_units, Cmd::ARM_HOME_POSTURE)
      << "still at the first unit: old reached bits do not count";
}

TEST_F(SagTreeTest, BadOptionsAndTreeErrors) {
  std::string error;
  SagOptions bad = options;
  bad.target_class = "";
  EXPECT_EQ(SagSupervisor::CreateFromText(bad, "<root/>", "x.xml", &error), nullptr);
  EXPECT_EQ(error, "SagOptions: target_class must not be empty");
  EXPECT_EQ(SagSupervisor::CreateFromText(
                options,
                "<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\"><Walk side=\"left\"/>"
                "</BehaviorTree></root>",
                "x.xml", &error),
            nullptr);
  EXPECT_EQ(error, "x.xml:1: node 'Walk': unknown port 'side' (ports: ee_object_distance)");
}

}  // namespace
}  // namespace quadsag::behavior::sag
