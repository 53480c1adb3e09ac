// The end-of-run rules on fabricated SIM_TRUTH and BT_STATUS streams.
#include "run_monitor.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace quadsag::run
