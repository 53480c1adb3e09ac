// The supervisor shell on an in-process bus (memq://): ROBOT_STATE in, SAG_COMMAND, BT_STATUS
// and DETECTOR_TARGET out at 50 Hz of robot time.
#include "supervisor_node.hpp"

#include <gtest/gtest.h>

#include "quadsag/bus/channels.hpp"

namespace quadsag::supervisor {
namespace {

TEST(SupervisorNodeTest, TicksAtFiftyHertzOfRobotTimeAndPublishes) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  behavior::sag::SagOptions options;
  options.target_class = "ball";
  auto sag = behavior::sag::SagSupervisor::CreateFromFile(
      options, QUADSAG_SOURCE_DIR "/configs/trees/sag.xml", &error);
  ASSERT_NE(sag, nullptr) << error;
  SupervisorNode node(*bus, std::move(sag));
  bus::Subscriber<sag_command_t> commands(*bus, bus::channels::kSagCommand);
  bus::Subscriber<bt_status_t> status(*bus, bus::channels::kBtStatus);
  bus::Subscriber<detector_target_t> target(*bus, bus::channels::kDetectorTarget);
  bus::Publisher<robot_state_t> state_pub(*bus, bus::channels::kRobotState);
  robot_state_t state{};
  state.quat_WB[0] = 1.0;
  for (int i = 0; i < 100; ++i) {  // 100 ms at 1 kHz -> 5 supervisor ticks
    state.utime = 1'000'000 + i * 1000;
    ASSERT_TRUE(state_pub.Publish(state)) << state_pub.last_error();
    bus->HandleAvailable();
    bus->HandleAvailable();
  }
  EXPECT_EQ(node.ticks(), 5);
  EXPECT_EQ(commands.counters().messages, 5u);
  EXPECT_EQ(commands.latest().base_units, int32_t{sag_command_t::BASE_MAINTAIN_POSE});
  ASSERT_GE(status.counters().messages, 1u);
  EXPECT_EQ(status.latest().phase, "search");
  EXPECT_EQ(status.latest().tree_id, "SAG");
  ASSERT_GE(target.counters().messages, 1u);
  EXPECT_EQ(target.latest().class_name, "ball");
}

}  // namespace
}  // namespace quadsag::supervisor
