// The end-of-run rules on fabricated SIM_TRUTH and BT_STATUS streams; the grasp attempts on
// fabricated SAG_COMMAND and SIM_TRUTH streams.
#include "run_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/bt_transition_t.hpp"

namespace quadsag::run {
namespace {

sim_truth_t Truth(double t, double lift, bool held, bool fallen = false) {
  sim_truth_t m{};
  m.utime = static_cast<int64_t>(t * 1e6);
  m.target_lift = lift;
  m.object_held = held;
  m.object_lifted = lift >= 0.1;
  m.robot_fallen = fallen;
  return m;
}

bt_status_t Bt(double t, const std::string& phase, int8_t root = bt_transition_t::RUNNING,
               const std::string& path = "", int8_t current = 0) {
  bt_status_t m{};
  m.utime = static_cast<int64_t>(t * 1e6);
  m.phase = phase;
  m.root_status = root;
  if (!path.empty()) {
    bt_transition_t tr{};
    tr.node_path = path;
    tr.previous = bt_transition_t::RUNNING;
    tr.current = current;
    m.transitions.push_back(tr);
    m.num_transitions = 1;
  }
  return m;
}

const std::string kAlign =
    "SAG/Mission/Reacquire/Attempt/SearchApproachGrasp/Phase#2/Approach/"
    "Approach/AlignAndWalk/Align";
const std::string kTracked =
    "SAG/Mission/Reacquire/Attempt/SearchApproachGrasp/Phase#2/Approach/"
    "Approach/TargetTracked";

TEST(RunMonitor, LiftedAndHeldForTheHoldTimeIsAGraspWithPhaseTimes) {
  RunMonitor m({});
  m.OnBtStatus(Bt(0.0, "search"));
  m.OnBtStatus(Bt(5.0, "approach"));
  m.OnBtStatus(Bt(8.0, "approach", bt_transition_t::RUNNING, kAlign, bt_transition_t::SUCCESS));
  m.OnBtStatus(Bt(15.0, "grasp"));
  m.OnSimTruth(Truth(20.0, 0.12, true));
  m.OnSimTruth(Truth(22.0, 0.12, true));
  EXPECT_FALSE(m.finished());
  m.OnSimTruth(Truth(23.0, 0.15, true));
  ASSERT_TRUE(m.finished());
  const Outcome& o = m.outcome();
  EXPECT_EQ(o.result, Result::kGrasped);
  EXPECT_DOUBLE_EQ(*o.t_found, 5.0);
  EXPECT_DOUBLE_EQ(*o.t_aligned, 8.0);
  EXPECT_DOUBLE_EQ(*o.t_approached, 15.0);
  EXPECT_DOUBLE_EQ(*o.t_grasped, 20.0);
  EXPECT_DOUBLE_EQ(o.sim_time, 23.0);
  EXPECT_DOUBLE_EQ(o.max_lift, 0.15);
}

TEST(RunMonitor, ADropRestartsTheHoldAndLiftingWithoutFingersIsNotHeld) {
  RunMonitor m({});
  m.OnSimTruth(Truth(10.0, 0.12, true));
  m.OnSimTruth(Truth(12.0, 0.05, false));  // dropped
  m.OnSimTruth(Truth(13.0, 0.12, true));
  m.OnSimTruth(Truth(15.5, 0.12, true));
  EXPECT_FALSE(m.finished());
  m.OnSimTruth(Truth(16.0, 0.30, false));  // thrown up, not held
  m.OnSimTruth(Truth(17.0, 0.30, false));
  EXPECT_FALSE(m.finished());
  m.OnSimTruth(Truth(17.0, 0.09, true));  // below the lift height
  EXPECT_FALSE(m.finished());
}

estop_t Estop(int8_t command) {
  estop_t m{};
  m.command = command;
  m.source = "sim";
  return m;
}

// The E-stop's damping lets the trunk down: while engaged and for estop_stand_grace after the
// release a trunk on the ground is a sit-down; tipped over, or still down after the grace, a fall.
TEST(RunMonitor, ATrunkOnTheGroundInAnEstopIsASitDownNotAFall) {
  RunMonitor m({});
  m.OnBtStatus(Bt(1.0, "approach"));
  m.OnEstop(Estop(estop_t::ENGAGE));
  m.OnSimTruth(Truth(3.0, 0.0, false, /*fallen=*/true));
  m.OnSimTruth(Truth(5.0, 0.0, false, true));
  m.OnEstop(Estop(estop_t::RELEASED));
  m.OnSimTruth(Truth(7.0, 0.0, false, true));  // standing up
  EXPECT_FALSE(m.finished());
  m.OnSimTruth(Truth(8.0, 0.0, false, false));
  m.OnSimTruth(Truth(10.1, 0.0, false, true));  // 5.1 s after the release: a fall
  EXPECT_EQ(m.outcome().result, Result::kFell);

  RunMonitor tipped({});
  tipped.OnEstop(Estop(estop_t::ENGAGE));
  sim_truth_t t = Truth(3.0, 0.0, false, true);
  t.quat_WB[0] = std::cos(0.5);
  t.quat_WB[1] = std::sin(0.5);  // rolled 1 rad
  tipped.OnSimTruth(t);
  EXPECT_EQ(tipped.outcome().result, Result::kFell);
}

TEST(RunMonitor, FallTimeoutAndError) {
  RunMonitor fell({});
  fell.OnBtStatus(Bt(1.0, "approach"));
  fell.OnSimTruth(Truth(2.0, 0.0, false, true));
  EXPECT_EQ(fell.outcome().result, Result::kFell);
  EXPECT_NE(fell.outcome().reason.find("phase approach"), std::string::npos);

  MonitorConfig c;
  c.duration = 30.0;
  RunMonitor timeout(c);
  timeout.OnSimTruth(Truth(29.9, 0.0, false));
  EXPECT_FALSE(timeout.finished());
  timeout.OnSimTruth(Truth(30.0, 0.0, false));
  EXPECT_EQ(timeout.outcome().result, Result::kTimeout);

  RunMonitor error({});
  error.Fail("process 'detector' exited");
  error.Fail("second");
  EXPECT_EQ(error.outcome().result, Result::kError);
  EXPECT_EQ(error.outcome().reason, "process 'detector' exited");
  error.OnSimTruth(Truth(5.0, 0.2, true));
  EXPECT_EQ(error.outcome().result, Result::kError);
}

Result FailAfter(const std::vector<bt_status_t>& stream) {
  RunMonitor m({});
  for (const auto& b : stream) m.OnBtStatus(b);
  m.OnSimTruth(Truth(100.0, 0.0, false));
  return m.outcome().result;
}

TEST(RunMonitor, ATreeFailureIsClassifiedFromThePhasesReached) {
  const int8_t kFail = bt_transition_t::FAILURE;
  EXPECT_EQ(FailAfter({Bt(0, "search"), Bt(90, "failed", kFail)}), Result::kNotFound);
  EXPECT_EQ(FailAfter({Bt(0, "search"), Bt(5, "approach"), Bt(9, "failed", kFail)}),
            Result::kApproachFailed);
  EXPECT_EQ(FailAfter({Bt(0, "search"), Bt(5, "approach"),
                       Bt(6, "approach", bt_transition_t::RUNNING, kTracked, kFail),
                       Bt(6.1, "failed", kFail)}),
            Result::kLost);
  // Found, lost, re-searched in vain.
  EXPECT_EQ(
      FailAfter({Bt(0, "search"), Bt(5, "approach"), Bt(7, "search"), Bt(60, "failed", kFail)}),
      Result::kLost);
  EXPECT_EQ(
      FailAfter({Bt(0, "search"), Bt(5, "approach"), Bt(15, "grasp"), Bt(40, "failed", kFail)}),
      Result::kGraspFailed);
  // A lost target in an earlier attempt does not colour the last one.
  EXPECT_EQ(
      FailAfter({Bt(0, "search"), Bt(5, "approach"),
                 Bt(6, "approach", bt_transition_t::RUNNING, kTracked, kFail), Bt(7, "search"),
                 Bt(9, "approach"), Bt(15, "grasp"), Bt(40, "failed", kFail)}),
      Result::kGraspFailed);
}

TEST(RunMonitor, SimTruthOutranksTheTree) {
  // The tree fails while the target is lifted and held: the hold decides.
  RunMonitor m({});
  m.OnBtStatus(Bt(5, "approach"));
  m.OnBtStatus(Bt(15, "grasp"));
  m.OnSimTruth(Truth(20.0, 0.12, true));
  m.OnBtStatus(Bt(20.5, "failed", bt_transition_t::FAILURE));
  m.OnSimTruth(Truth(21.0, 0.12, true));
  EXPECT_FALSE(m.finished());
  m.OnSimTruth(Truth(23.0, 0.12, true));
  EXPECT_EQ(m.outcome().result, Result::kGrasped);

  // The tree succeeds but SIM_TRUTH never sees a lift.
  RunMonitor s({});
  s.OnBtStatus(Bt(20, "done", bt_transition_t::SUCCESS));
  s.OnSimTruth(Truth(25.0, 0.0, false));
  EXPECT_FALSE(s.finished());
  s.OnSimTruth(Truth(26.1, 0.0, false));
  EXPECT_EQ(s.outcome().result, Result::kGraspFailed);
}

TEST(RunMonitor, ADistractorInTheGripperIsNamed) {
  RunMonitor m({});
  auto truth = [](double t, double z2, int contacts) {
    sim_truth_t s = Truth(t, 0.0, false);
    s.target_name = "ball1";
    object_truth_t a{}, b{};
    a.name = "ball1";
    a.p_W[2] = 0.04;
    b.name = "ball2";
    b.p_W[2] = z2;
    b.gripper_contacts = contacts;
    s.objects = {a, b};
    s.num_objects = 2;
    return s;
  };
  m.OnSimTruth(truth(1.0, 0.04, 0));
  m.OnBtStatus(Bt(20, "done", bt_transition_t::SUCCESS));
  m.OnSimTruth(truth(21.0, 0.30, 2));
  m.OnSimTruth(truth(26.5, 0.30, 2));
  EXPECT_EQ(m.outcome().result, Result::kGraspFailed);
  EXPECT_NE(m.outcome().reason.find("it holds 'ball2' instead"), std::string::npos)
      << m.outcome().reason;
}

TEST(RunMonitor, AnExperimentTreeEndsDoneOnSuccess) {
  MonitorConfig c;
  c.expect_grasp = false;
  RunMonitor m(c);
  m.OnBtStatus(Bt(3, "approach"));
  m.OnBtStatus(Bt(12, "done", bt_transition_t::SUCCESS));
  EXPECT_EQ(m.outcome().result, Result::kDone);
}

// SIM_TRUTH with the target "bottle1" at (x, y, z) and a distractor elsewhere (listed first, so
// the monitor has to pick the target by name).
sim_truth_t TargetAt(double t, double x, double y, double z) {
  sim_truth_t s = Truth(t, 0.0, false);
  s.target_name = "bottle1";
  object_truth_t d{}, o{};
  d.name = "box1";
  d.p_W[0] = 3.0;
  d.p_W[1] = -2.0;
  d.p_W[2] = 0.05;
  o.name = "bottle1";
  o.p_W[0] = x;
  o.p_W[1] = y;
  o.p_W[2] = z;
  s.objects = {d, o};
  s.num_objects = 2;
  return s;
}

sag_command_t Sag(double t, int32_t arm_units, int8_t gripper) {
  sag_command_t c{};
  c.utime = static_cast<int64_t>(t * 1e6);
  c.arm_units = arm_units;
  c.gripper_mode = gripper;
  return c;
}

constexpr int32_t kGraspPose = sag_command_t::ARM_GRASP_POSE;
constexpr int8_t kOpen = arm_command_t::GRIPPER_OPEN;
constexpr int8_t kClose = arm_command_t::GRIPPER_CLOSE;
constexpr int8_t kHold = arm_command_t::GRIPPER_HOLD;

TEST(GraspAttempts, ACleanAttemptIsOneCloseNotDisplaced) {
  RunMonitor m({});
  m.OnSimTruth(TargetAt(10.00, 1.0, 0.2, 0.10));
  m.OnSagCommand(Sag(10.00, sag_command_t::ARM_WRIST_ADJUST_HEIGHT, kOpen));  // not the reach
  m.OnSagCommand(Sag(10.02, kGraspPose, kOpen));                              // the reach begins
  // The object settles by 8.8 mm in 3D (5, 5 and 5.2 mm): under 1 cm.
  m.OnSimTruth(TargetAt(11.00, 1.005, 0.205, 0.1052));
  m.OnSagCommand(Sag(11.50, kGraspPose, kOpen));
  m.OnSagCommand(Sag(12.00, kGraspPose, kClose));
  m.OnSagCommand(Sag(12.02, kGraspPose, kClose));  // held closed: the same close
  m.OnSagCommand(Sag(13.00, kGraspPose | sag_command_t::ARM_HOME_POSTURE, kClose));  // lift
  EXPECT_EQ(m.outcome().closes, 1);
  EXPECT_EQ(m.outcome().displaced_closes, 0);
}

TEST(GraspAttempts, ATargetPushedDuringTheReachIsADisplacedClose) {
  RunMonitor m({});
  m.OnSimTruth(TargetAt(10.0, 1.0, 0.2, 0.10));
  m.OnSagCommand(Sag(10.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(10.5, 1.006, 0.2, 0.10));
  m.OnSagCommand(Sag(10.5, kGraspPose, kOpen));
  // Pushed 8 mm in x and 7 mm in z: 10.6 mm in 3D, though each axis alone is under 1 cm.
  m.OnSimTruth(TargetAt(11.0, 1.008, 0.2, 0.107));
  m.OnSagCommand(Sag(11.0, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 1);
  EXPECT_EQ(m.outcome().displaced_closes, 1);
}

TEST(GraspAttempts, TwoAttemptsEachFromItsOwnReach) {
  RunMonitor m({});
  m.OnSimTruth(TargetAt(10.0, 1.0, 0.2, 0.10));
  m.OnSagCommand(Sag(10.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(11.0, 1.05, 0.2, 0.10));  // knocked 5 cm away
  m.OnSagCommand(Sag(11.0, kGraspPose, kClose));
  // The close fails; the arm re-observes above the spot, then reaches for the object where it
  // now is. That reach starts from 1.05: the second close, 4 mm on, is clean.
  m.OnSagCommand(Sag(11.5, sag_command_t::ARM_WRIST_ADJUST_HEIGHT, kOpen));
  m.OnSimTruth(TargetAt(12.0, 1.05, 0.2, 0.10));
  m.OnSagCommand(Sag(12.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(13.0, 1.054, 0.2, 0.10));
  m.OnSagCommand(Sag(13.0, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 2);
  EXPECT_EQ(m.outcome().displaced_closes, 1);

  // Straight from close to open on the grasp pose is a new reach too.
  m.OnSagCommand(Sag(14.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(14.5, 1.054, 0.2, 0.12));  // 2 cm up
  m.OnSagCommand(Sag(15.0, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 3);
  EXPECT_EQ(m.outcome().displaced_closes, 2);
}

TEST(GraspAttempts, ACloseWithoutAReachIsNotCounted) {
  RunMonitor m({});
  m.OnSimTruth(TargetAt(10.0, 1.0, 0.2, 0.10));
  // Closed on the grasp pose with no reach before it (e.g. a tree that starts at the close).
  m.OnSagCommand(Sag(10.0, kGraspPose, kHold));
  m.OnSagCommand(Sag(10.5, kGraspPose, kClose));
  // The fingers closed without the grasp pose: not a grasp attempt either.
  m.OnSagCommand(Sag(11.0, sag_command_t::ARM_HOME_POSTURE, kOpen));
  m.OnSagCommand(Sag(11.5, sag_command_t::ARM_HOME_POSTURE, kClose));
  EXPECT_EQ(m.outcome().closes, 0);
  // A reach, its close, then a second close edge (close, hold, close) with no new reach.
  m.OnSagCommand(Sag(12.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(12.5, 1.03, 0.2, 0.10));
  m.OnSagCommand(Sag(13.0, kGraspPose, kClose));
  m.OnSagCommand(Sag(13.5, kGraspPose, kHold));
  m.OnSagCommand(Sag(14.0, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 1);
  EXPECT_EQ(m.outcome().displaced_closes, 1);
}

TEST(GraspAttempts, SagCommandBeforeAnySimTruth) {
  RunMonitor m({});
  // A close with no SIM_TRUTH at all cannot be judged: not counted, and no crash.
  m.OnSagCommand(Sag(0.0, kGraspPose, kOpen));
  m.OnSagCommand(Sag(0.5, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 0);
  EXPECT_FALSE(m.has_truth());
  // A reach that begins before the first SIM_TRUTH starts from that first one (1.00), not from
  // the origin: the close 3 mm on is clean.
  m.OnSagCommand(Sag(1.0, kGraspPose, kOpen));
  m.OnSimTruth(TargetAt(1.02, 1.0, 0.2, 0.10));
  m.OnSimTruth(TargetAt(1.50, 1.003, 0.2, 0.10));
  m.OnSagCommand(Sag(1.5, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 1);
  EXPECT_EQ(m.outcome().displaced_closes, 0);
  // SIM_TRUTH without the target (no name to match): the reach has no start, its close is not
  // counted.
  sim_truth_t none = TargetAt(2.0, 1.0, 0.2, 0.10);
  none.target_name = "";
  m.OnSimTruth(none);
  m.OnSagCommand(Sag(2.0, kGraspPose, kOpen));
  m.OnSagCommand(Sag(2.5, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 1);
}

TEST(GraspAttempts, NothingCountsAfterTheRunEnded) {
  RunMonitor m({});
  m.OnSimTruth(TargetAt(1.0, 1.0, 0.2, 0.10));
  m.Fail("interrupted");
  m.OnSagCommand(Sag(1.0, kGraspPose, kOpen));
  m.OnSagCommand(Sag(2.0, kGraspPose, kClose));
  EXPECT_EQ(m.outcome().closes, 0);
}

}  // namespace
}  // namespace quadsag::run
