// Control nodes: truth tables, RUNNING behaviour, memory vs reactive, halting order.
#include <gtest/gtest.h>

#include "test_nodes.hpp"

namespace quadsag::behavior::testing {
namespace {

class ControlTest : public BtTest {};

TEST_F(ControlTest, SequenceAndFallbackTruthTables) {
  for (NodeStatus a : {S, F}) {
    for (NodeStatus b : {S, F}) {
      board = ProbeBoard{};
      board["a"].on_start = a;
      board["b"].on_start = b;
      Tree seq = Load("<Sequence><Cond name=\"a\"/><Cond name=\"b\"/></Sequence>");
      EXPECT_EQ(seq.Tick(0), (a == S && b == S) ? S : F);
      EXPECT_EQ(board["b"].ticks(), a == S ? 1 : 0) << "sequence stops at the first failure";
      Tree fb = Load("<Fallback><Cond name=\"a\"/><Cond name=\"b\"/></Fallback>");
      EXPECT_EQ(fb.Tick(0), (a == S || b == S) ? S : F);
      EXPECT_EQ(board["b"].ticks(), (a == S ? 1 : 0) + (a == F ? 1 : 0));
    }
  }
}

TEST_F(ControlTest, SequenceResumesRunningChildAndRestartsAfterFailure) {
  board["a"].on_start = S;
  board["b"].on_start = R;
  board["b"].on_running = R;
  Tree tree = Load("<Sequence><Act name=\"a\"/><Act name=\"b\"/></Sequence>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["a"].starts, 1) << "a non-reactive sequence does not re-tick finished children";
  EXPECT_EQ(board["b"].runnings, 1);
  board["b"].on_running = F;
  EXPECT_EQ(tree.Tick(2), F);
  board["b"].on_start = S;
  EXPECT_EQ(tree.Tick(3), S);
  EXPECT_EQ(board["a"].starts, 2) << "after a failure the sequence restarts from the first child";
  EXPECT_EQ(board["b"].halts, 0);
}

TEST_F(ControlTest, SequenceWithMemoryKeepsItsPlaceAfterFailure) {
  board["a"].on_start = S;
  board["b"].on_start = F;
  Tree tree = Load("<SequenceWithMemory><Act name=\"a\"/><Act name=\"b\"/></SequenceWithMemory>");
  EXPECT_EQ(tree.Tick(0), F);
  EXPECT_EQ(tree.Tick(1), F);
  EXPECT_EQ(board["a"].starts, 1) << "memory: the succeeded child is not repeated";
  EXPECT_EQ(board["b"].starts, 2);
  board["b"].on_start = S;
  EXPECT_EQ(tree.Tick(2), S);
  EXPECT_EQ(board["a"].starts, 1);
  EXPECT_EQ(tree.Tick(3), S);  // a completed run starts over
  EXPECT_EQ(board["a"].starts, 2);
}

TEST_F(ControlTest, SequenceWithMemoryKeepsItsPlaceAcrossHalt) {
  board["a"].on_start = S;
  board["b"].on_start = R;
  board["c"].on_start = S;
  // The reactive parent preempts the memory sequence when c fails.
  Tree tree = Load(
      "<ReactiveSequence><Cond name=\"c\"/>"
      "<SequenceWithMemory><Act name=\"a\"/><Act name=\"b\"/></SequenceWithMemory>"
      "</ReactiveSequence>");
  EXPECT_EQ(tree.Tick(0), R);
  board["c"].on_start = F;
  EXPECT_EQ(tree.Tick(1), F);
  EXPECT_EQ(board["b"].halts, 1);
  board["c"].on_start = S;
  EXPECT_EQ(tree.Tick(2), R);
  EXPECT_EQ(board["a"].starts, 1) << "halt does not erase the memory (BehaviorTree.CPP v4)";
  EXPECT_EQ(board["b"].starts, 2);
}

TEST_F(ControlTest, ReactiveSequenceRechecksConditionAndHaltsRunningActionOnce) {
  board["c"].on_start = S;
  board["a"].on_start = R;
  Tree tree = Load("<ReactiveSequence><Cond name=\"c\"/><Act name=\"a\"/></ReactiveSequence>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["c"].ticks(), 2) << "the condition is re-ticked every tick";
  EXPECT_EQ(board["a"].starts, 1);
  EXPECT_EQ(board["a"].runnings, 1);
  board["c"].on_start = F;
  EXPECT_EQ(tree.Tick(2), F);
  EXPECT_EQ(board["a"].halts, 1);
  EXPECT_EQ(tree.Tick(3), F);
  EXPECT_EQ(board["a"].halts, 1) << "an idle node is never halted again";
  EXPECT_EQ(board["a"].ticks(), 2);
}

TEST_F(ControlTest, ReactiveSequencePreemptsLaterRunningChild) {
  // a becomes RUNNING again while b runs: b must be halted.
  board["a"].on_start = S;
  board["b"].on_start = R;
  Tree tree = Load("<ReactiveSequence><Act name=\"a\"/><Act name=\"b\"/></ReactiveSequence>");
  EXPECT_EQ(tree.Tick(0), R);
  board["a"].on_start = R;
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["b"].halts, 1);
  EXPECT_EQ(tree.FindNode("/b")->status(), I);
}

TEST_F(ControlTest, ReactiveFallbackHaltsRunningChildWhenEarlierSucceeds) {
  board["c"].on_start = F;
  board["a"].on_start = R;
  Tree tree = Load("<ReactiveFallback><Cond name=\"c\"/><Act name=\"a\"/></ReactiveFallback>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);
  board["c"].on_start = S;
  EXPECT_EQ(tree.Tick(2), S);
  EXPECT_EQ(board["a"].halts, 1);
  EXPECT_EQ(board["c"].ticks(), 3);
}

TEST_F(ControlTest, FallbackResumesRunningChild) {
  board["c"].on_start = F;
  board["a"].on_start = R;
  board["a"].on_running = R;
  Tree tree = Load("<Fallback><Cond name=\"c\"/><Act name=\"a\"/></Fallback>");
  EXPECT_EQ(tree.Tick(0), R);
  board["c"].on_start = S;
  EXPECT_EQ(tree.Tick(1), R) << "not reactive: c is not re-evaluated while a runs";
  EXPECT_EQ(board["c"].ticks(), 1);
  board["a"].on_running = F;
  EXPECT_EQ(tree.Tick(2), F);
}

TEST_F(ControlTest, HaltingIsDepthFirstWithOnHaltedExactlyOnce) {
  board["c"].on_start = S;
  board["a"].on_start = R;
  board["b"].on_start = R;
  Tree tree = Load(
      "<ReactiveSequence name=\"top\"><Cond name=\"c\"/>"
      "<Sequence name=\"inner\"><Parallel name=\"par\" success_count=\"2\">"
      "<Act name=\"a\"/><Act name=\"b\"/></Parallel></Sequence></ReactiveSequence>");
  EXPECT_EQ(tree.Tick(0), R);
  board["c"].on_start = F;
  EXPECT_EQ(tree.Tick(1), F);
  EXPECT_EQ(board["a"].halts, 1);
  EXPECT_EQ(board["b"].halts, 1);
  ASSERT_EQ(board.halt_order, (std::vector<std::string>{"a", "b"}));
  const int a = IndexOf(tree, "/par/a", I);
  const int b = IndexOf(tree, "/par/b", I);
  const int par = IndexOf(tree, "/inner/par", I);
  const int inner = IndexOf(tree, "/top/inner", I);
  ASSERT_GE(a, 0);
  EXPECT_LT(a, b);
  EXPECT_LT(b, par) << "children are halted before their parent";
  EXPECT_LT(par, inner);
  EXPECT_EQ(tree.FindNode("/top/inner")->path(), "T/top/inner");
}

TEST_F(ControlTest, ParallelThresholds) {
  board["a"].on_start = S;
  board["b"].on_start = R;
  board["c"].on_start = R;
  Tree tree = Load(
      "<Parallel success_count=\"2\" failure_count=\"2\">"
      "<Act name=\"a\"/><Act name=\"b\"/><Act name=\"c\"/></Parallel>");
  EXPECT_EQ(tree.Tick(0), R);
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["a"].starts, 1) << "completed children are not ticked again";
  board["b"].on_running = S;
  EXPECT_EQ(tree.Tick(2), S);
  EXPECT_EQ(board["c"].halts, 1) << "the remaining running child is halted";

  // Success impossible: 3 required, one failed -> FAILURE although failure_count is 3.
  board = ProbeBoard{};
  board["a"].on_start = F;
  board["b"].on_start = R;
  board["c"].on_start = R;
  Tree all = Load(
      "<Parallel success_count=\"-1\" failure_count=\"3\">"
      "<Act name=\"a\"/><Act name=\"b\"/><Act name=\"c\"/></Parallel>");
  EXPECT_EQ(all.Tick(0), F);
  EXPECT_EQ(board["b"].halts, 1);
  EXPECT_EQ(board["c"].halts, 1);

  // Defaults: all must succeed, one failure fails.
  board = ProbeBoard{};
  board["a"].on_start = S;
  board["b"].on_start = R;
  Tree def = Load("<Parallel><Act name=\"a\"/><Act name=\"b\"/></Parallel>");
  EXPECT_EQ(def.Tick(0), R);
  board["b"].on_running = F;
  EXPECT_EQ(def.Tick(1), F);
}

TEST_F(ControlTest, ParallelWithImpossibleThresholdReportsError) {
  Tree tree = Load("<Parallel success_count=\"3\"><AlwaysSuccess/><AlwaysSuccess/></Parallel>");
  EXPECT_EQ(tree.Tick(0), F);
  EXPECT_EQ(tree.tick_errors(), 1);
  EXPECT_STREQ(tree.last_tick_error(),
               "Parallel 'T/Parallel': thresholds success_count=3 failure_count=1 exceed its 2 "
               "children");
}

TEST_F(ControlTest, IfThenElse) {
  for (NodeStatus c : {S, F}) {
    board = ProbeBoard{};
    board["c"].on_start = c;
    board["then"].on_start = R;
    board["else"].on_start = S;
    Tree tree =
        Load("<IfThenElse><Cond name=\"c\"/><Act name=\"then\"/><Act name=\"else\"/></IfThenElse>");
    EXPECT_EQ(tree.Tick(0), c == S ? R : S);
    EXPECT_EQ(board["then"].ticks(), c == S ? 1 : 0);
    EXPECT_EQ(board["else"].ticks(), c == S ? 0 : 1);
    if (c == S) {
      board["c"].on_start = F;
      EXPECT_EQ(tree.Tick(1), R) << "the condition is evaluated once, not reactively";
      EXPECT_EQ(board["c"].ticks(), 1);
    }
  }
  board = ProbeBoard{};
  board["c"].on_start = F;
  Tree two = Load("<IfThenElse><Cond name=\"c\"/><AlwaysSuccess/></IfThenElse>");
  EXPECT_EQ(two.Tick(0), F);
}

TEST_F(ControlTest, WhileDoElseSwitchesBranchReactively) {
  board["c"].on_start = S;
  board["do"].on_start = R;
  board["else"].on_start = R;
  Tree tree =
      Load("<WhileDoElse><Cond name=\"c\"/><Act name=\"do\"/><Act name=\"else\"/></WhileDoElse>");
  EXPECT_EQ(tree.Tick(0), R);
  board["c"].on_start = F;
  EXPECT_EQ(tree.Tick(1), R);
  EXPECT_EQ(board["do"].halts, 1);
  EXPECT_EQ(board["else"].starts, 1);
  board["c"].on_start = S;
  EXPECT_EQ(tree.Tick(2), R);
  EXPECT_EQ(board["else"].halts, 1);
  EXPECT_EQ(board["do"].starts, 2);
  board["do"].on_running = S;
  EXPECT_EQ(tree.Tick(3), S);
}

TEST_F(ControlTest, ConditionReturningRunningIsAnError) {
  board["c"].on_start = R;
  Tree tree = Load("<Sequence><Cond name=\"c\"/><AlwaysSuccess/></Sequence>");
  EXPECT_EQ(tree.Tick(0), F);
  EXPECT_EQ(tree.tick_errors(), 1);
  EXPECT_STREQ(tree.last_tick_error(),
               "condition 'T/Sequence/c' returned RUNNING; conditions must return SUCCESS or "
               "FAILURE");
}

TEST_F(ControlTest, StatefulActionCallbacks) {
  board["a"].on_start = R;
  board["a"].on_running = R;
  Tree tree = Load("<Act name=\"a\"/>");
  tree.Tick(0);
  tree.Tick(1);
  tree.Tick(2);
  EXPECT_EQ(board["a"].starts, 1);
  EXPECT_EQ(board["a"].runnings, 2);
  tree.Halt(3);
  tree.Halt(4);
  EXPECT_EQ(board["a"].halts, 1);
  board["a"].on_start = S;
  tree.Tick(5);
  tree.Halt(6);
  EXPECT_EQ(board["a"].halts, 1) << "a completed action is reset without OnHalted";
}

TEST_F(ControlTest, TransitionsAreRecordedPerTickWithPaths) {
  board["a"].on_start = R;
  Tree tree =
      Load("<Sequence name=\"Main\"><AlwaysSuccess name=\"ok\"/><Act name=\"a\"/></Sequence>");
  tree.Tick(0);
  const auto t = tree.transitions();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(tree.node(t[0].uid).path(), "T/Main");
  EXPECT_EQ(t[0].previous, I);
  EXPECT_EQ(t[0].current, R);
  EXPECT_EQ(tree.node(t[1].uid).path(), "T/Main/ok");
  EXPECT_EQ(t[1].current, S);
  EXPECT_EQ(tree.node(t[2].uid).path(), "T/Main/a");
  EXPECT_EQ(t[2].current, R);
  tree.Tick(1);
  EXPECT_EQ(tree.transitions().size(), 0u) << "nothing changed";
  const std::string dump = tree.Dump();
  EXPECT_NE(dump.find("  Main (Sequence) [RUNNING]\n    ok (AlwaysSuccess) [SUCCESS]\n"
                      "    a (Act) [RUNNING]\n"),
            std::string::npos)
      << dump;
}

TEST_F(ControlTest, DuplicateSiblingNamesGetDistinctPaths) {
  Tree tree = Load("<Sequence><AlwaysSuccess/><AlwaysSuccess/></Sequence>");
  EXPECT_EQ(tree.node(1).path(), "T/Sequence/AlwaysSuccess");
  EXPECT_EQ(tree.node(2).path(), "T/Sequence/AlwaysSuccess#2");
}

}  // namespace
}  // namespace quadsag::behavior::testing
