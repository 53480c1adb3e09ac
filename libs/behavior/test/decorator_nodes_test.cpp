// Decorators and leaves; Timeout and Delay on a synthetic robot clock.
#include <gtest/gtest.h>

#include "test_nodes.hpp"

namespace quadsag::behavior::testing {
namespace {

class DecoratorTest : public BtTest {};

constexpr int64_t kMs = 1000;  // robot clock is in microseconds

TEST_F(DecoratorTest, InverterForceSuccessForceFailureTruthTables) {
  struct Row {
    NodeStatus child, inverter, force_success, force_failure;
  };
  for (const Row& row : {Row{S, F, S, F}, Row{F, S, S, F}, Row{R, R, R, R}}) {
    for (const char* deco : {"Inverter", "ForceSuccess", "ForceFailure"}) {
      board = ProbeBoard{};
      board["a"].on_start = row.child;
      Tree tree = Load(std::string("<") + deco + "><Act name=\"a\"/></" + deco + ">");
      const NodeStatus expected = std::string(deco) == "Inverter"       ? row.inverter
                                  : std::string(deco) == "ForceSuccess" ? row.force_success
                                                                        : row.force_failure;
      EXPECT_EQ(tree.Tick(0), expected) << deco << " child " << ToString(row.child);
    }
  }
}

TEST_F(DecoratorTest, RepeatLoopsSynchronousChildWithinOneTick) {
  board["a"].on_start = S;
  Tree tree = Load("<Repeat num_cycles=\"3\"><Act name=\"a\"/></Repeat>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(board["a"].starts, 3);
  board["a"].on_start = F;
  EXPECT_EQ(tree.Tick(1), F);
  EXPECT_EQ(board["a"].starts, 4) << "a failure ends the repetition";
}

TEST_F(DecoratorTest, RepeatWithRunningChildCountsCycles) {
  board["a"].on_start = R;
  board["a"].on_running = S;
  Tree tree = Load("<Repeat num_cycles=\"2\"><Act name=\"a\"/></Repeat>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);  // cycle 1 done, cycle 2 started
  EXPECT_EQ(tree.Tick(2), S);
  EXPECT_EQ(board["a"].starts, 2);
  EXPECT_EQ(board["a"].runnings, 2);
}

TEST_F(DecoratorTest, EndlessRepeatYieldsEveryCycle) {
  board["a"].on_start = S;
  Tree tree = Load("<Repeat num_cycles=\"-1\"><Act name=\"a\"/></Repeat>");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(tree.Tick(i), R);
  EXPECT_EQ(board["a"].starts, 5);
}

TEST_F(DecoratorTest, RetryUntilSuccessful) {
  board["a"].on_start = F;
  Tree tree =
      Load("<RetryUntilSuccessful num_attempts=\"3\"><Act name=\"a\"/></RetryUntilSuccessful>");
  EXPECT_EQ(tree.Tick(0), F);
  EXPECT_EQ(board["a"].starts, 3);
  board["a"].on_start = R;
  board["a"].on_running = F;
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(tree.Tick(2), R);  // attempt 1 failed, attempt 2 started
  board["a"].on_running = S;
  EXPECT_EQ(tree.Tick(3), S);
  EXPECT_EQ(board["a"].starts, 5);
}

TEST_F(DecoratorTest, KeepRunningUntilFailure) {
  board["a"].on_start = S;
  Tree tree = Load("<KeepRunningUntilFailure><Act name=\"a\"/></KeepRunningUntilFailure>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["a"].starts, 2) << "the child restarts after each success";
  board["a"].on_start = F;
  EXPECT_EQ(tree.Tick(2), F);
}

TEST_F(DecoratorTest, TimeoutOnRobotClock) {
  board["a"].on_start = R;
  Tree tree = Load("<Timeout msec=\"100\"><Act name=\"a\"/></Timeout>");
  const int64_t t0 = 5'000'000;
  EXPECT_EQ(tree.Tick(t0), R);
  EXPECT_EQ(tree.Tick(t0 + 99 * kMs), R);
  EXPECT_EQ(tree.Tick(t0 + 100 * kMs), F);
  EXPECT_EQ(board["a"].halts, 1);
  EXPECT_EQ(board["a"].runnings, 1) << "the child is not ticked once the time is up";
  // A new run gets a new deadline.
  EXPECT_EQ(tree.Tick(t0 + 500 * kMs), R);
  EXPECT_EQ(tree.Tick(t0 + 590 * kMs), R);
  board["a"].on_running = S;
  EXPECT_EQ(tree.Tick(t0 + 599 * kMs), S);
  EXPECT_EQ(board["a"].halts, 1);
}

TEST_F(DecoratorTest, DelayOnRobotClock) {
  board["a"].on_start = R;
  board["a"].on_running = S;
  Tree tree = Load("<Delay delay_msec=\"50\"><Act name=\"a\"/></Delay>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(49 * kMs), R);
  EXPECT_EQ(board["a"].ticks(), 0);
  EXPECT_EQ(tree.Tick(50 * kMs), R);
  EXPECT_EQ(board["a"].starts, 1);
  EXPECT_EQ(tree.Tick(51 * kMs), S) << "once the delay is over the child runs to completion";
  EXPECT_EQ(tree.Tick(60 * kMs), R) << "the next run waits again";
  EXPECT_EQ(board["a"].starts, 1);
}

TEST_F(DecoratorTest, RunOnce) {
  board["a"].on_start = S;
  Tree skip = Load("<Sequence><RunOnce><Act name=\"a\"/></RunOnce><AlwaysSuccess/></Sequence>");
  EXPECT_EQ(skip.Tick(0), S);
  EXPECT_EQ(skip.Tick(1), S);
  EXPECT_EQ(board["a"].starts, 1);
  EXPECT_EQ(skip.FindNode("/RunOnce")->status(), I);
  board = ProbeBoard{};
  board["a"].on_start = F;
  Tree keep = Load("<RunOnce then_skip=\"false\"><Act name=\"a\"/></RunOnce>");
  EXPECT_EQ(keep.Tick(0), F);
  EXPECT_EQ(keep.Tick(1), F);
  EXPECT_EQ(board["a"].starts, 1);
  Tree only = Load("<RunOnce><AlwaysSuccess/></RunOnce>");
  EXPECT_EQ(only.Tick(0), S);
  EXPECT_EQ(only.Tick(1), NodeStatus::kSkipped);
}

TEST_F(DecoratorTest, LeavesAndSetBlackboard) {
  Tree tree = Load(
      "<Sequence><AlwaysSuccess/><SetBlackboard value=\"42\" output_key=\"{x}\"/>"
      "<CheckInt value=\"{x}\" expected=\"42\"/></Sequence>");
  EXPECT_EQ(tree.Tick(0), S);
  EXPECT_EQ(*tree.blackboard().Get<int>("x"), 42);
  Tree fail = Load("<AlwaysFailure/>");
  EXPECT_EQ(fail.Tick(0), F);
}

}  // namespace
}  // namespace quadsag::behavior::testing
