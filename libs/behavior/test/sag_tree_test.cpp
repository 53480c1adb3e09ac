// The SAG tree (configs/trees/sag.xml) driven by scripted inputs: a fake arm controller that
// reaches each commanded unit after a few ticks, a fake detector and a fake grasp generator.
#include <gtest/gtest.h>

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
#include "quadsag/testing/allocation_counter.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::behavior::sag {
namespace {

using Cmd = sag_command_t;
constexpr int64_t kTickUs = 20'000;  // 50 Hz
constexpr int kStepsToReach = 3;

std::string Units(int32_t bits, bool base) {
  static const char* kArm[] = {"HOME_POSTURE",        "WRIST_CIRCLE", "WRIST_POSITION",
                               "EE_HEIGHT_ROLL",      "EE_LOOK_BACK", "VISUAL_SERVOING",
                               "WRIST_ADJUST_HEIGHT", "GRASP_POSE",   "LOOK_NEAR"};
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
  // Candidate k of reply r is #(10 r + k), carried in its score.
  if (c.has_grasp) s += " grasp#" + std::to_string(static_cast<int>(c.grasp.score));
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
  double object_distance = 1.5;  // ARM_STATUS.ee_object_distance while visible (m)
  FakeArmController() {
    // The end-effector where the walk leaves it: 0.6 m short of the fake grasps (grasp_at).
    st.p_W_ee[0] = 0.60;
    st.p_W_ee[1] = 0.10;
    st.p_W_ee[2] = 0.50;
  }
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
    st.ee_object_distance = object_distance;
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
  }
  void Create() {
    std::string error;
    sup = SagSupervisor::CreateFromFile(options, tree_path, &error);
    ASSERT_NE(sup, nullptr) << error;
  }
  // The reply to request r (1-based): candidates #(10 r + 1..3), 2 cm apart around grasp_at.
  void MakeReply(const grasp_request_t& req, int r) {
    grasps.request_id = req.request_id;
    grasps.utime = req.utime;  // the generator answers with the request's stamp
    grasps.success = grasp_reply_success && !failing_requests.count(r);
    grasps.num_grasps = 3;
    for (int i = 0; i < 3; ++i) {
      grasp_t& g = grasps.grasps[static_cast<std::size_t>(i)];
      g.score = 10 * r + i + 1;
      g.p_W_tcp[0] = grasp_at[0] + 0.02 * i;
      g.p_W_tcp[1] = grasp_at[1];
      g.p_W_tcp[2] = grasp_at[2];
      g.p_W_pregrasp[0] = g.p_W_tcp[0];
      g.p_W_pregrasp[1] = g.p_W_tcp[1];
      g.p_W_pregrasp[2] = g.p_W_tcp[2] + 0.10;
      g.quat_WG[0] = 1;
    }
    have_reply = !silent_requests.count(r);
  }
  // The tracked target's 3D position in the detections (world frame).
  void SeeAt(double x, double y, double z) {
    detections.target_3d_valid = true;
    detections.p_W_target[0] = x;
    detections.p_W_target[1] = y;
    detections.p_W_target[2] = z;
  }
  // Creates the supervisor and steps it into a long walk to the first grasp, the object seen
  // where the grasp is; from then on its sightings are cut by the image's top edge.
  bool WalkToTheGraspSeenCut() {
    Create();
    arm.object_visible = true;
    SeeAt(grasp_at[0], grasp_at[1], grasp_at[2]);
    arm.blocked = {Cmd::BASE_MOVE_FORWARD_GRASP << 16};
    const bool walking = StepUntilCommand(
        "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MOVE_FORWARD_GRASP trot open grasp#11");
    cut_by_border = true;
    return walking;
  }
  // Steps until the command is `line` (true) or max_steps pass.
  bool StepUntilCommand(const std::string& line, int max_steps = 2000) {
    for (int i = 0; i < max_steps; ++i) {
      StepOnce();
      if (log.back() == line) return true;
    }
    return false;
  }
  std::size_t LogIndex(const std::string& line) const {
    return static_cast<std::size_t>(std::find(log.begin(), log.end(), line) - log.begin());
  }

  // One 50 Hz step of the whole loop. Only Step itself is counted for allocations.
  const SagOutputs& StepOnce() {
    t += kTickUs;
    detections.utime = t;
    detections.has_target = arm.object_visible;
    detections.frames_since_seen = 0;
    detections.target_center_norm[0] = seen_on_right ? 0.2 : -0.2;
    // One detection, the target; its box inside the 424x240 image or cut by its top edge.
    detections.image_width = 424;
    detections.image_height = 240;
    detections.num_detections = 1;
    detections.detections.resize(1);
    detections.target_index = 0;
    const double box_whole[4] = {180, 80, 240, 160}, box_cut[4] = {180, 0, 240, 30};
    std::copy_n(cut_by_border ? box_cut : box_whole, 4, detections.detections[0].box);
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
      MakeReply(out.grasp_request, grasp_requests);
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

  std::string tree_path = QUADSAG_SOURCE_DIR "/configs/trees/sag.xml";
  SagOptions options;
  std::unique_ptr<SagSupervisor> sup;
  FakeArmController arm;
  detections_t detections{};
  grasp_candidates_t grasps{};
  grasp_request_t last_request{};
  bool have_reply = false;
  bool grasp_reply_success = true;
  std::set<int> failing_requests;  // replies (1-based) that report failure
  std::set<int> silent_requests;   // requests never answered
  // Where the fake generator puts its grasps: 1.2 m ahead, on a 6 cm high object.
  double grasp_at[3] = {1.20, 0.10, 0.06};
  bool seen_on_right = false;
  bool cut_by_border = false;  // the target's box touches the image's top edge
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
      "arm=EE_LOOK_BACK base=MAINTAIN_POSE side=right",
      "arm=HOME_POSTURE base=ROTATE_YAW_PI trot",
      // Found: the step-back check waits a tick for an arm status with the sighting (no 3D
      // sighting here to decide at once); the object is far, so no step back.
      "arm=- base=MAINTAIN_POSE",
      // Approach.
      "arm=WRIST_POSITION|VISUAL_SERVOING base=ROTATE_YAW_AS_EE trot",
      "arm=WRIST_POSITION|VISUAL_SERVOING base=MOVE_FORWARD_DISTANCE|ROTATE_YAW_AS_EE trot",
      // Grasp: the detector switches to the grasp class (held), the camera stays on the
      // target until it is seen still (here: no depth, the window passes), then the request.
      "arm=- base=MAINTAIN_POSE",
      "arm=WRIST_POSITION|VISUAL_SERVOING base=MAINTAIN_POSE",
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MAINTAIN_POSE open grasp#11",
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MOVE_FORWARD_GRASP trot open grasp#11",
      // Pitched, then held so while the close view is requested ...
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#11",
      // ... whose best candidate replaces the far ones (at the same place: no walk again).
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#21",
      "arm=GRASP_POSE base=ADJUST_PITCH open grasp#21",
      "arm=GRASP_POSE base=ADJUST_PITCH close grasp#21",
      // Lift, hold up, done: the pose, the stance and the grip are kept.
      "arm=GRASP_POSE base=ADJUST_PITCH close grasp#21 lift",
  };
  EXPECT_EQ(log, expected);
  EXPECT_EQ(grasp_requests, 2) << "far view, then close view";
  EXPECT_EQ(last_request.target_class, "ball_handle");
  EXPECT_EQ(last_request.max_grasps, 5);
  EXPECT_EQ(detections.target_class, "ball_handle") << "detector switched to the grasp class";
  EXPECT_EQ(phases, (std::set<std::string>{"search", "approach", "grasp", "done"}));
  EXPECT_EQ(sup->tree().root_status(), NodeStatus::kSuccess);
  EXPECT_EQ(sup->tree().tick_errors(), 0) << sup->tree().last_tick_error();
  EXPECT_EQ(step_allocations, 0) << "Step allocated";
  // Finished: no more ticks, the robot holds the object up where it lifted it.
  const SagOutputs& after = StepOnce();
  EXPECT_EQ(after.phase, Phase::kDone);
  EXPECT_TRUE(after.transitions.empty());
  EXPECT_EQ(Describe(after.command), "arm=GRASP_POSE base=ADJUST_PITCH close grasp#21 lift");
  EXPECT_EQ(after.command.gait, int8_t{base_command_t::GAIT_STAND});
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

// A target found 0.15 m from the end-effector (under the camera): before the approach, the base
// steps back (trotting, no turn) with the wrist at the near posture and the camera on the
// object, to 0.35 m; an object found farther needs no step.
TEST_F(SagTreeTest, AnObjectFoundTooCloseIsSteppedBackFromBeforeTheApproach) {
  Create();
  arm.object_visible = true;
  arm.object_distance = 0.15;
  const std::string step = "arm=VISUAL_SERVOING|LOOK_NEAR base=MOVE_FORWARD_DISTANCE trot";
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) {
    return (o.command.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE) != 0;
  }));
  EXPECT_EQ(log.back(), step);
  const SagOutputs& o = StepOnce();
  EXPECT_DOUBLE_EQ(o.command.ee_object_distance, 0.35);
  EXPECT_EQ(o.phase, Phase::kSearch);
  // Still stepping back while closer than 0.35 m (less the unit's 2 cm tolerance).
  arm.object_distance = 0.32;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(Describe(StepOnce().command), step) << i;
  arm.object_distance = 0.34;
  ASSERT_TRUE(StepUntil([](const SagOutputs& r) { return r.phase == Phase::kApproach; }, 5));
  EXPECT_EQ(std::count(log.begin(), log.end(), step), 1);

  // Found 1.5 m away: straight from the search to the approach.
  log.clear();
  Create();
  arm.object_distance = 1.5;
  ASSERT_TRUE(StepUntil([](const SagOutputs& r) { return r.phase == Phase::kApproach; }));
  EXPECT_FALSE(LogHas(step));

  // A 3D sighting decides before the arm controller's distance does: 0.2 m from the
  // end-effector in the world's xy plane, although the arm status still says 1.5 m.
  log.clear();
  Create();
  detections.target_3d_valid = true;
  detections.p_W_target[0] = 0.95, detections.p_W_target[1] = 0.1, detections.p_W_target[2] = 0.05;
  arm.st.p_W_ee[0] = 0.75, arm.st.p_W_ee[1] = 0.1, arm.st.p_W_ee[2] = 0.9;
  ASSERT_TRUE(StepUntil([](const SagOutputs& r) {
    return (r.command.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE) != 0;
  }));
  EXPECT_EQ(log.back(), step);
  EXPECT_EQ(StepOnce().phase, Phase::kSearch);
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

// A close on nothing (the hand knocked the object away) is followed by a new view: the wrist
// back above the failed grasp with the trunk still pitched, a fresh sighting, a new request,
// and the next attempt uses that reply; the far or close view's second candidate is never
// tried.
TEST_F(SagTreeTest, FailedCloseReobservesAndRequestsAgain) {
  Create();
  arm.object_visible = true;
  arm.holds = {false, true};  // the first close grips nothing
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  const std::string failed_close = "arm=GRASP_POSE base=ADJUST_PITCH close grasp#21";
  const std::string reobserve =
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#21";
  ASSERT_TRUE(LogHas(failed_close));
  const std::size_t close_at = LogIndex(failed_close);
  ASSERT_LT(close_at + 1, log.size());
  EXPECT_EQ(log[close_at + 1], reobserve) << "the wrist rises above the failed grasp";
  // Request 3 is the retry's view, request 4 its close view.
  EXPECT_EQ(grasp_requests, 4);
  EXPECT_TRUE(
      LogHas("arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MOVE_FORWARD_GRASP trot open grasp#31"));
  EXPECT_TRUE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#41"));
  for (const std::string& l : log) {
    EXPECT_EQ(l.find("grasp#12"), std::string::npos) << l;
    EXPECT_EQ(l.find("grasp#22"), std::string::npos) << l;
  }
  EXPECT_EQ(arm.closes, 2);
  EXPECT_EQ(step_allocations, 0);
}

// Nothing seen from the re-observation pose: the retry does not fall back on the old
// candidates; the attempts run out and the robot searches again.
TEST_F(SagTreeTest, RetryWithoutSightingNeverUsesOldCandidates) {
  options.max_grasp_attempts = 3;
  options.max_reacquisitions = 1;
  options.reobserve_timeout_s = 1.0;
  Create();
  arm.object_visible = true;
  arm.holds = {false};
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH close grasp#21"));
  arm.object_visible = false;  // knocked out of view
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kFailed; }, 3000));
  EXPECT_EQ(arm.closes, 1) << "no close without a fresh view";
  EXPECT_EQ(grasp_requests, 2) << "no request without a fresh sighting";
  int reaches = 0;
  for (const std::string& l : log) reaches += l.rfind("arm=GRASP_POSE", 0) == 0 ? 1 : 0;
  EXPECT_EQ(reaches, 2) << "the one reach and its close";
}

// The close view's request failing or unanswered keeps the far view's best candidate, and
// the base stays placed for it (no second walk).
TEST_F(SagTreeTest, CloseViewWithoutReplyKeepsFarCandidate) {
  for (const bool silent : {false, true}) {
    SCOPED_TRACE(silent ? "no reply" : "failure reply");
    failing_requests.clear();
    silent_requests.clear();
    (silent ? silent_requests : failing_requests).insert(2);
    grasp_requests = 0;
    have_reply = false;
    log.clear();
    arm = FakeArmController{};
    Create();
    arm.object_visible = true;
    const int64_t start = t;
    ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
    EXPECT_EQ(grasp_requests, 2);
    EXPECT_TRUE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#11"));
    EXPECT_FALSE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
    int walks = 0;
    for (const std::string& l : log) walks += l.find("MOVE_FORWARD_GRASP") != std::string::npos;
    EXPECT_EQ(walks, 1);
    EXPECT_LT(t - start, 60'000'000);
  }
}

// The close view: requested only once the base is placed (pitched) and the target was seen
// from there, and its best candidate replaces the far view's before the reach.
TEST_F(SagTreeTest, CloseViewRequestReplacesFarCandidates) {
  Create();
  arm.object_visible = true;
  arm.blocked = {Cmd::BASE_ADJUST_PITCH << 16};  // the trunk still pitching
  ASSERT_TRUE(
      StepUntilCommand("arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#11"));
  for (int i = 0; i < 50; ++i) StepOnce();
  EXPECT_EQ(grasp_requests, 1) << "no close view before the base is placed";
  arm.object_visible = false;  // not seen once placed: no request yet
  arm.blocked.clear();
  for (int i = 0; i < 25; ++i) StepOnce();
  EXPECT_EQ(grasp_requests, 1) << "the close view needs a fresh sighting";
  EXPECT_EQ(log.back(), "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#11")
      << "the placement is held while waiting";
  arm.object_visible = true;
  ASSERT_TRUE(StepUntil([&](const SagOutputs&) { return grasp_requests == 2; }, 10));
  EXPECT_EQ(last_request.target_class, "ball_handle");
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  EXPECT_TRUE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  EXPECT_FALSE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH open grasp#11"));
  EXPECT_EQ(step_allocations, 0);
}

// A close-view candidate within close_view_max_shift of the far one replaces it and is reached
// from where the base is; when none is that near the far candidate stays: the base never walks
// again with the hand above the object.
TEST_F(SagTreeTest, CloseViewCandidateReplacesTheFarOneOnlyWhenNearIt) {
  for (const double shift : {0.10, 0.03}) {
    SCOPED_TRACE(shift);
    grasp_at[0] = 1.20;
    grasp_requests = 0;
    have_reply = false;
    log.clear();
    arm = FakeArmController{};
    Create();
    arm.object_visible = true;
    ASSERT_TRUE(StepUntil([&](const SagOutputs&) { return grasp_requests == 1; }));
    grasp_at[0] += shift;  // the close view's candidates
    ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
    EXPECT_EQ(grasp_requests, 2);
    EXPECT_FALSE(LogHas("base=MOVE_FORWARD_GRASP trot open grasp#21"));
    EXPECT_EQ(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#21"), shift < 0.04);
    EXPECT_EQ(LogHas("arm=GRASP_POSE base=ADJUST_PITCH close grasp#11"), shift > 0.04);
  }
}

// The object seen away from the grasp while the base is placed for it: the grasp phase ends
// (no reach, no close) and the robot searches and approaches it again. Measured in the
// in-process mission: a grasp along a lying bottle 6.9 cm from its centroid, and a still
// object's centroid moving by up to 4.5 cm with the view; neither, nor no sighting at all,
// aborts at the 7 cm tolerance.
TEST_F(SagTreeTest, TargetMovedWhilePlacingReturnsToSearch) {
  options.target_moved_tolerance = 0.07;
  Create();
  arm.object_visible = true;
  const double along = 0.069;  // the centroid from the grasp's tool centre, when selected
  SeeAt(grasp_at[0] + along, grasp_at[1], grasp_at[2]);
  arm.blocked = {Cmd::BASE_MOVE_FORWARD_GRASP << 16};  // a long walk to the grasp
  ASSERT_TRUE(StepUntilCommand(
      "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MOVE_FORWARD_GRASP trot open grasp#11"));
  SeeAt(grasp_at[0] + along - 0.044, grasp_at[1] + 0.006, grasp_at[2] + 0.03);  // the view
  for (int i = 0; i < 50; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  detections.target_3d_valid = false;
  arm.object_visible = false;
  for (int i = 0; i < 50; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  arm.object_visible = true;
  SeeAt(grasp_at[0] + along + 0.06, grasp_at[1] + 0.04, grasp_at[2]);  // 7.2 cm: it moved
  // Back to the search once it stayed there target_moved_persist_s (0.3 s, 15 ticks).
  int ticks = 0;
  ASSERT_TRUE(
      StepUntil([&](const SagOutputs& out) { return ++ticks, out.phase == Phase::kSearch; }, 50));
  EXPECT_GE(ticks, 15);
  EXPECT_LE(ticks, 17);
  EXPECT_EQ(log.back().find("MOVE_FORWARD_GRASP"), std::string::npos);
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), true);
  EXPECT_FALSE(LogHas("arm=GRASP_POSE base=ADJUST_PITCH open grasp#11"));
  EXPECT_EQ(arm.closes, 0);
  // Search, approach and a new grasp phase, at the new place.
  grasp_at[0] += 0.06;
  grasp_at[1] += 0.04;
  arm.blocked.clear();
  ASSERT_TRUE(StepUntil([](const SagOutputs& out) { return out.phase == Phase::kDone; }));
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), false);
  EXPECT_EQ(arm.closes, 1);
  EXPECT_EQ(step_allocations, 0);
}

// A sliver of the object at the image's edge (its box cut by the border) gives a centroid
// biased by up to half the object's length: such a sighting is a move only beyond the
// tolerance plus target_moved_cut_margin (7 + 10 cm); the same position seen whole is one.
TEST_F(SagTreeTest, SightingsCutByTheImageBorderAreNotAMove) {
  options.target_moved_tolerance = 0.07;
  ASSERT_TRUE(WalkToTheGraspSeenCut());
  SeeAt(grasp_at[0] + 0.10, grasp_at[1] + 0.05, grasp_at[2]);  // 11 cm off
  for (int i = 0; i < 100; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  SeeAt(grasp_at[0] + 0.16, grasp_at[1] + 0.05, grasp_at[2]);  // 16.8 cm: still within
  for (int i = 0; i < 100; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  cut_by_border = false;  // seen whole there: it moved
  int ticks = 0;
  ASSERT_TRUE(
      StepUntil([&](const SagOutputs& out) { return ++ticks, out.phase == Phase::kSearch; }, 50));
  EXPECT_GE(ticks, 15);
  EXPECT_LE(ticks, 17);
  EXPECT_EQ(arm.closes, 0);
  EXPECT_EQ(step_allocations, 0);
}

// An object pushed away while the hand is close, its box cut by the border (sag_0012: a
// bottle sliding off under the camera), is still noticed once it is farther than the margin.
TEST_F(SagTreeTest, AnObjectFarBeyondTheCutMarginMovedAlthoughCut) {
  ASSERT_TRUE(WalkToTheGraspSeenCut());
  SeeAt(grasp_at[0] + 0.20, grasp_at[1] + 0.05, grasp_at[2]);  // 20.6 cm > 7 + 10 cm
  int ticks = 0;
  ASSERT_TRUE(
      StepUntil([&](const SagOutputs& out) { return ++ticks, out.phase == Phase::kSearch; }, 50));
  EXPECT_GE(ticks, 15);
  EXPECT_LE(ticks, 17);
  EXPECT_EQ(arm.closes, 0);
}

// Grasps are requested for a still object: a sliding one is watched (the camera servoing, the
// base standing) until its sightings stay within 2 cm for 0.6 s; then the request goes out.
TEST_F(SagTreeTest, GraspsAreRequestedOnlyOnceTheTargetIsStill) {
  Create();
  arm.object_visible = true;
  double x = grasp_at[0], y = grasp_at[1];
  SeeAt(x, y, grasp_at[2]);
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kGrasp; }));
  // 3 s sliding sideways at 0.1 m/s (2 mm per 50 Hz tick), then still.
  for (int i = 0; i < 150; ++i) {
    y += 0.002;
    SeeAt(x, y, grasp_at[2]);
    const SagOutputs& o = StepOnce();
    ASSERT_FALSE(o.has_grasp_request) << "requested while it slid, tick " << i;
    ASSERT_EQ(o.phase, Phase::kGrasp);
    EXPECT_EQ(o.command.arm_units,
              int32_t{Cmd::ARM_WRIST_POSITION} | int32_t{Cmd::ARM_VISUAL_SERVOING})
        << i;
  }
  int ticks = 0;
  ASSERT_TRUE(StepUntil([&](const SagOutputs& o) { return ++ticks, o.has_grasp_request; }, 100));
  // 0.6 s (30 ticks) from the first sighting within 2 cm of where it stopped: up to 10 ticks
  // of the slide's end are inside the tolerance already.
  EXPECT_GE(ticks, 20);
  EXPECT_LE(ticks, 32);
  EXPECT_EQ(grasp_requests, 1);
  EXPECT_EQ(step_allocations, 0);
}

// An object that slid away and stopped beyond the approach's reach (0.45 m farther than the
// walk left the end-effector) is approached again rather than grasped at.
TEST_F(SagTreeTest, ATargetStillOutOfReachIsApproachedAgain) {
  Create();
  arm.object_visible = true;
  SeeAt(grasp_at[0], grasp_at[1], grasp_at[2]);
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kGrasp; }));
  SeeAt(grasp_at[0] + 0.45, grasp_at[1], grasp_at[2]);
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kSearch; }, 100));
  EXPECT_EQ(grasp_requests, 0);
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), true);
}

// The reference of the moved check is taken again once the wrist camera is above the object:
// from there a lying bottle's centroid sat 10 cm from the far view's (sag_0049, not moving).
// An object pushed away during the reach (0.2 m/s, a lying bottle hit by the hand) ends the
// phase before the fingers close on the empty spot; a single stray sighting does not.
TEST_F(SagTreeTest, MovedCheckStartsAboveTheObjectAndCoversTheReach) {
  options.target_moved_tolerance = 0.07;
  Create();
  arm.object_visible = true;
  SeeAt(grasp_at[0], grasp_at[1], grasp_at[2]);
  arm.blocked = {Cmd::ARM_WRIST_ADJUST_HEIGHT};  // the wrist still moving above the grasp
  ASSERT_TRUE(
      StepUntilCommand("arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=MAINTAIN_POSE open grasp#11"));
  SeeAt(grasp_at[0] + 0.086, grasp_at[1] + 0.047, grasp_at[2]);  // the view from above: 9.8 cm
  for (int i = 0; i < 25; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  arm.blocked = {Cmd::ARM_GRASP_POSE};  // a slow reach
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  for (int i = 0; i < 25; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  // One stray centroid 8 cm away (the camera rising beside a tall box, sag_0041) is no move.
  SeeAt(grasp_at[0] + 0.086 + 0.08, grasp_at[1] + 0.047, grasp_at[2]);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  SeeAt(grasp_at[0] + 0.086, grasp_at[1] + 0.047, grasp_at[2]);
  for (int i = 0; i < 25; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), false);
  // Pushed 8 cm (relative to the view from above) during the reach, and it stays there.
  SeeAt(grasp_at[0] + 0.086 + 0.08, grasp_at[1] + 0.047, grasp_at[2]);
  int ticks = 0;
  ASSERT_TRUE(
      StepUntil([&](const SagOutputs& out) { return ++ticks, out.phase == Phase::kSearch; }, 50));
  EXPECT_GE(ticks, 15);
  EXPECT_LE(ticks, 17);
  EXPECT_EQ(arm.closes, 0);
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), true);
}

// The closed-loop reach: during ReachGrasp the median of the latest 5 sightings, relative to
// the reach's first median, shifts the commanded grasp (tool centre and pre-grasp alike). A
// single stray sighting moves the median by nothing. Beyond reach_max_shift (2 cm) for 0.3 s
// the reach aborts before the fingers close: the attempt fails, and the next one looks again
// from above and requests new grasps (no re-approach: a 3 cm move is not target_moved).
TEST_F(SagTreeTest, TheReachFollowsASmallMoveAndAbortsOnALargerOne) {
  options.reach_correction = true;
  options.reach_track_from_pregrasp = 0;  // from the start of the reach
  Create();
  arm.object_visible = true;
  const double x = grasp_at[0], y = grasp_at[1], z = grasp_at[2];
  SeeAt(x, y, z);
  arm.blocked = {Cmd::ARM_GRASP_POSE};  // a slow reach
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  for (int i = 0; i < 10; ++i) StepOnce();  // the reference: 5 sightings at (x, y)
  // One stray sighting 5 cm off: the median does not move.
  SeeAt(x + 0.05, y, z);
  EXPECT_DOUBLE_EQ(StepOnce().command.grasp.p_W_tcp[0], x);
  // Pushed 1.2 cm along x and 0.5 cm along y: the grasp follows once 3 of 5 sightings agree.
  SeeAt(x + 0.012, y + 0.005, z);
  for (int i = 0; i < 5; ++i) StepOnce();
  const sag_command_t c = StepOnce().command;
  EXPECT_NEAR(c.grasp.p_W_tcp[0], x + 0.012, 1e-12);
  EXPECT_NEAR(c.grasp.p_W_tcp[1], y + 0.005, 1e-12);
  EXPECT_NEAR(c.grasp.p_W_tcp[2], z, 1e-12);
  EXPECT_NEAR(c.grasp.p_W_pregrasp[0], x + 0.012, 1e-12);
  EXPECT_NEAR(c.grasp.p_W_pregrasp[2], z + 0.10, 1e-12);
  EXPECT_EQ(c.arm_units, int32_t{Cmd::ARM_GRASP_POSE});
  // 3 cm: the reach is aborted 0.3 s after the median got there, with no close.
  SeeAt(x + 0.03, y, z);
  int ticks = 0;
  ASSERT_TRUE(StepUntil(
      [&](const SagOutputs& o) {
        return ++ticks, (o.command.arm_units & Cmd::ARM_GRASP_POSE) == 0;
      },
      60));
  EXPECT_GE(ticks, 3 + 15);
  EXPECT_LE(ticks, 3 + 17);
  EXPECT_EQ(arm.closes, 0);
  EXPECT_EQ(log.back(), "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#21")
      << "re-observing from above the last grasp";
  EXPECT_EQ(*sup->tree().blackboard().Get<bool>("target_moved"), false);
  // The new view's grasp is taken where the object is now, with no shift left over.
  grasp_at[0] += 0.03;
  arm.blocked.clear();
  // Reply 3 from the retry view, reply 4 from the close view (its best, #41, is reached).
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#41"));
  EXPECT_NEAR(StepOnce().command.grasp.p_W_tcp[0], x + 0.03, 1e-12);
  ASSERT_TRUE(StepUntil([](const SagOutputs& o) { return o.phase == Phase::kDone; }));
  EXPECT_EQ(arm.closes, 1);
  EXPECT_EQ(step_allocations, 0);
}

// A standing object whose centroid drops by more than reach_tip_drop (4 cm) during the reach
// has tipped over: the reach aborts and the next attempt looks again (a lying grasp).
TEST_F(SagTreeTest, AnObjectTippedDuringTheReachAbortsIt) {
  options.reach_correction = true;
  options.reach_track_from_pregrasp = 0;
  Create();
  arm.object_visible = true;
  SeeAt(grasp_at[0], grasp_at[1], 0.10);
  arm.blocked = {Cmd::ARM_GRASP_POSE};
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  for (int i = 0; i < 10; ++i) StepOnce();
  SeeAt(grasp_at[0] + 0.01, grasp_at[1], 0.035);  // lying: the centroid at its radius
  ASSERT_TRUE(StepUntil(
      [](const SagOutputs& o) { return (o.command.arm_units & Cmd::ARM_GRASP_POSE) == 0; }, 60));
  EXPECT_EQ(arm.closes, 0);
  const int before = grasp_requests;
  arm.blocked.clear();
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#41"));
  EXPECT_EQ(grasp_requests, before + 2) << "fresh requests from the view above and close";
}

// With reach_track_from_pregrasp (3 cm) the tracking starts only once the end-effector is at
// its pose for the pre-grasp (the tool centre 0.12 m ahead of it along the approach, +x for the
// fake grasps): a drift of the centroid on the way there shifts nothing and aborts nothing.
TEST_F(SagTreeTest, TheReachIsTrackedFromThePreGraspOn) {
  options.reach_correction = true;
  options.reach_track_from_pregrasp = 0.03;
  Create();
  arm.object_visible = true;
  const double x = grasp_at[0], y = grasp_at[1], z = grasp_at[2];
  SeeAt(x, y, z);
  arm.blocked = {Cmd::ARM_GRASP_POSE};
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  // On the way (the hand far from the pre-grasp): a 5 cm drift changes nothing for 1 s.
  SeeAt(x + 0.05, y, z);
  for (int i = 0; i < 50; ++i) {
    const SagOutputs& o = StepOnce();
    ASSERT_EQ(o.command.arm_units, int32_t{Cmd::ARM_GRASP_POSE}) << i;
    ASSERT_DOUBLE_EQ(o.command.grasp.p_W_tcp[0], x) << i;
  }
  // At the pre-grasp (the first candidate: 10 cm above the grasp): the reference is taken
  // there, and a 1 cm move from it is followed.
  arm.st.p_W_ee[0] = x - 0.12;
  arm.st.p_W_ee[1] = y;
  arm.st.p_W_ee[2] = z + 0.10;
  for (int i = 0; i < 10; ++i) StepOnce();
  EXPECT_DOUBLE_EQ(StepOnce().command.grasp.p_W_tcp[0], x);
  SeeAt(x + 0.06, y, z);
  for (int i = 0; i < 5; ++i) StepOnce();
  EXPECT_NEAR(StepOnce().command.grasp.p_W_tcp[0], x + 0.01, 1e-12);
}

// Switched off (reach_correction: false, the default) the reach target is the candidate's,
// whatever is seen.
TEST_F(SagTreeTest, WithoutReachCorrectionTheCandidateIsReachedAsPlanned) {
  options.reach_correction = false;
  Create();
  arm.object_visible = true;
  SeeAt(grasp_at[0], grasp_at[1], grasp_at[2]);
  arm.blocked = {Cmd::ARM_GRASP_POSE};
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  for (int i = 0; i < 10; ++i) StepOnce();
  SeeAt(grasp_at[0] + 0.015, grasp_at[1], grasp_at[2]);
  for (int i = 0; i < 40; ++i) {
    const SagOutputs& o = StepOnce();
    ASSERT_EQ(o.command.arm_units, int32_t{Cmd::ARM_GRASP_POSE}) << i;
    ASSERT_DOUBLE_EQ(o.command.grasp.p_W_tcp[0], grasp_at[0]) << i;
  }
}

// A hand that stopped short of the grasp (on the object's rim, a joint at its limit: the
// end-effector within 1 cm for reach_stall_s, 3 s) gives the reach up long before the 12 s
// reach timeout; the next attempt looks again from above. A slow hand that still moves does not.
TEST_F(SagTreeTest, AStalledReachIsGivenUpAfterTheStallWindow) {
  Create();
  arm.object_visible = true;
  SeeAt(grasp_at[0], grasp_at[1], grasp_at[2]);
  arm.blocked = {Cmd::ARM_GRASP_POSE};
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH open grasp#21"));
  // Slow but moving: 1.5 cm per second for 5 s.
  for (int i = 0; i < 250; ++i) {
    arm.st.p_W_ee[0] += 0.0003;
    ASSERT_EQ(StepOnce().command.arm_units, int32_t{Cmd::ARM_GRASP_POSE}) << i;
  }
  // Stalled: given up 3 s (150 ticks) after it last moved 1 cm.
  int ticks = 0;
  ASSERT_TRUE(StepUntil(
      [&](const SagOutputs& o) {
        return ++ticks, (o.command.arm_units & Cmd::ARM_GRASP_POSE) == 0;
      },
      600));
  EXPECT_GE(ticks, 150 - 35);  // the anchor is up to 1 cm (33 ticks) behind
  EXPECT_LE(ticks, 151);
  EXPECT_EQ(arm.closes, 0);
  EXPECT_EQ(log.back(), "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#21")
      << "re-observing from above the last grasp";
}

// A slip during the held lift fails the attempt (not done): the robot looks again and
// grasps anew. Without a slip the lift is held hold_verify_s before done.
TEST_F(SagTreeTest, DropDuringHoldFailsTheAttempt) {
  options.hold_verify_s = 1.5;
  Create();
  arm.object_visible = true;
  const std::string lifted = "arm=GRASP_POSE base=ADJUST_PITCH close grasp#21 lift";
  ASSERT_TRUE(StepUntilCommand(lifted));
  for (int i = 0; i < 40; ++i) ASSERT_EQ(StepOnce().phase, Phase::kGrasp) << i;
  arm.st.object_in_gripper = false;  // slipped out 0.8 s into the hold
  arm.st.gripper_opening = 0.0;
  StepOnce();
  EXPECT_EQ(log.back(), "arm=VISUAL_SERVOING|WRIST_ADJUST_HEIGHT base=ADJUST_PITCH open grasp#21")
      << "re-observing";
  const std::size_t retry_from = log.size();
  ASSERT_TRUE(StepUntilCommand("arm=GRASP_POSE base=ADJUST_PITCH close grasp#41 lift"));
  int lift_ticks = 0;
  while (StepOnce().phase == Phase::kGrasp) ++lift_ticks;
  EXPECT_EQ(sup->Step({}, t).phase, Phase::kDone);
  EXPECT_GE(lift_ticks, 75 - 5) << "1.5 s held at 50 Hz (less the lift itself)";
  EXPECT_LE(lift_ticks, 75 + 5);
  EXPECT_EQ(grasp_requests, 4);
  EXPECT_GT(log.size(), retry_from);
  EXPECT_EQ(arm.closes, 2);
  EXPECT_EQ(step_allocations, 0);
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
  bad = options;
  bad.target_moved_tolerance = 0.0;
  EXPECT_EQ(SagSupervisor::CreateFromText(bad, "<root/>", "x.xml", &error), nullptr);
  EXPECT_EQ(error, "SagOptions: target_moved_tolerance must be a positive distance");
  bad = options;
  bad.reobserve_timeout_s = 0.1;
  bad.detection_max_age_s = 0.3;
  EXPECT_EQ(SagSupervisor::CreateFromText(bad, "<root/>", "x.xml", &error), nullptr);
  EXPECT_EQ(error, "SagOptions: reobserve_timeout_s must not be shorter than detection_max_age_s");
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
