// A tick performs no heap allocation: a global operator new counts allocations.
#include <gtest/gtest.h>

#include "quadsag/testing/allocation_counter.hpp"

#include "test_nodes.hpp"


// Allocations are counted by quadsag::testing (linked into this test).
namespace {
int* volatile g_sink = nullptr;
}  // namespace

namespace quadsag::behavior::testing {
namespace {

class AllocationTest : public BtTest {};

TEST_F(AllocationTest, CounterWorks) {
  const long before = quadsag::testing::AllocationCount();
  g_sink = new int(3);  // stored through a volatile so the allocation is not elided
  delete g_sink;
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 1);
}

TEST_F(AllocationTest, TicksDoNotAllocate) {
  const std::string doc =
      "<root BTCPP_format=\"4\" main_tree_to_execute=\"Main\">"
      "<BehaviorTree ID=\"Main\"><Sequence>"
      "<SetBlackboard value=\"a fairly long string value written every tick\" output_key=\"{s}\"/>"
      "<SetBlackboard value=\"{s}\" output_key=\"{s2}\"/>"
      "<ReactiveFallback><Cond name=\"c\"/>"
      "<Parallel success_count=\"1\"><Timeout msec=\"30\"><Act name=\"a\"/></Timeout>"
      "<Delay delay_msec=\"10\"><Act name=\"b\"/></Delay></Parallel></ReactiveFallback>"
      "<SubTree ID=\"Sub\" _autoremap=\"true\"/>"
      "<Repeat num_cycles=\"3\"><Inverter><AlwaysFailure/></Inverter></Repeat>"
      "<RetryUntilSuccessful num_attempts=\"2\"><CheckInt value=\"{n}\" expected=\"5\"/>"
      "</RetryUntilSuccessful>"
      "</Sequence></BehaviorTree>"
      "<BehaviorTree ID=\"Sub\"><WhileDoElse><Cond name=\"w\"/><CopyInt value=\"5\" out=\"{n}\"/>"
      "<Act name=\"e\"/></WhileDoElse></BehaviorTree></root>";
  Tree tree;
  std::string error;
  ASSERT_TRUE(factory.LoadFromText(doc, "t.xml", &tree, &error)) << error;
  board["a"].on_start = R;
  board["b"].on_start = R;
  board["e"].on_start = R;
  board["w"].on_start = S;
  board.halt_order.reserve(64);  // the probe's own log must not count
  const long before = quadsag::testing::AllocationCount();
  int64_t t = 0;
  std::size_t transitions = 0;
  for (int i = 0; i < 2000; ++i, t += 20'000) {
    board["c"].on_start = (i % 7 == 0) ? S : F;  // preempts the parallel now and then
    board["w"].on_start = (i % 5 == 0) ? F : S;
    board["a"].on_running = (i % 11 == 0) ? S : R;
    board.halt_order.clear();
    tree.Tick(t);
    transitions += tree.transitions().size();
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
  EXPECT_GT(transitions, 2000u) << "the tree really did something";
  EXPECT_EQ(tree.dropped_transitions(), 0);
  EXPECT_EQ(tree.tick_errors(), 0) << tree.last_tick_error();
}

}  // namespace
}  // namespace quadsag::behavior::testing
