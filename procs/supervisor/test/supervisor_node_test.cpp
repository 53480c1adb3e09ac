// The supervisor shell on an in-process bus (memq://): ROBOT_STATE in, SAG_COMMAND, BT_STATUS
// and DETECTOR_TARGET out at 50 Hz of robot time.
#include "supervisor_node.hpp"

#include <gtest/gtest.h>

#include "grasp_reach_filter.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"

namespace quadsag::supervisor {
namespace {

// The project's SAG tree looking for a ball (null with *error if it cannot be made).
std::unique_ptr<behavior::sag::SagSupervisor> BallTree(std::string* error) {
  behavior::sag::SagOptions options;
  options.target_class = "ball";
  return behavior::sag::SagSupervisor::CreateFromFile(
      options, QUADSAG_SOURCE_DIR "/configs/trees/sag.xml", error);
}

TEST(SupervisorNodeTest, TicksAtFiftyHertzOfRobotTimeAndPublishes) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  auto sag = BallTree(&error);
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

// E-stop: the tree is not ticked, every tick still answers with a SAG_COMMAND running no unit
// and BT_STATUS says "estop"; on the driver's RELEASED the mission starts over with a fresh
// tree from the restart factory.
TEST(SupervisorNodeTest, AnEstopStopsTheMissionAndAReleaseStartsItOver) {
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  auto sag = BallTree(&error);
  ASSERT_NE(sag, nullptr) << error;
  SupervisorNode node(*bus, std::move(sag));
  int made = 0;
  node.SetRestartFactory([&] {
    ++made;
    std::string why;
    return BallTree(&why);
  });
  bus::Estop op(*bus, bus::EstopRole::kNode, "operator");
  bus::Estop driver(*bus, bus::EstopRole::kDriver, "sim");
  bus::Subscriber<sag_command_t> commands(*bus, bus::channels::kSagCommand);
  bus::Subscriber<bt_status_t> status(*bus, bus::channels::kBtStatus);
  bus::Publisher<robot_state_t> state_pub(*bus, bus::channels::kRobotState);
  robot_state_t state{};
  state.quat_WB[0] = 1.0;
  int64_t t = 1'000'000;
  const auto run = [&](int ms) {
    for (int i = 0; i < ms; ++i, t += 1000) {
      state.utime = t;
      ASSERT_TRUE(state_pub.Publish(state));
      bus->HandleAvailable();
      bus->HandleAvailable();
    }
  };
  run(100);
  const int64_t ticks_before = node.sag().tree().tick_count();
  ASSERT_TRUE(op.Send(estop_t::ENGAGE));
  bus->HandleAvailable();
  run(100);
  EXPECT_TRUE(node.estop_engaged());
  EXPECT_EQ(node.sag().tree().tick_count(), ticks_before);  // not ticked
  EXPECT_EQ(node.ticks(), 10);                              // but answered at 50 Hz
  EXPECT_EQ(commands.latest().utime, 1'180'000);            // the latest 50 Hz tick
  EXPECT_EQ(commands.latest().arm_units, 0);
  EXPECT_EQ(commands.latest().base_units, 0);
  EXPECT_EQ(status.latest().phase, "estop");
  ASSERT_TRUE(driver.Send(estop_t::RELEASED));
  bus->HandleAvailable();
  run(100);
  EXPECT_FALSE(node.estop_engaged());
  EXPECT_EQ(made, 1);
  EXPECT_EQ(node.restarts(), 1);
  EXPECT_EQ(status.latest().phase, "search");
  EXPECT_EQ(commands.latest().base_units, int32_t{sag_command_t::BASE_MAINTAIN_POSE});
}

grasp_t TopGraspAt(double x, double y, double z) {
  grasp_t g{};
  // Straight down (G x = -z), closing along y: quat of the rotation with columns
  // (0,0,-1), (0,1,0), (1,0,0).
  const Eigen::Matrix3d R = (Eigen::Matrix3d() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();
  const Eigen::Quaterniond q(R);
  g.quat_WG[0] = q.w(), g.quat_WG[1] = q.x(), g.quat_WG[2] = q.y(), g.quat_WG[3] = q.z();
  g.p_W_tcp[0] = x, g.p_W_tcp[1] = y, g.p_W_tcp[2] = z;
  g.p_W_pregrasp[0] = x, g.p_W_pregrasp[1] = y, g.p_W_pregrasp[2] = z + 0.1;
  g.width = 0.05;
  return g;
}

TEST(GraspReachFilterTest, UnreachableCandidatesAreRemovedBeforeTheTreeSeesThem) {
  GraspFilter filter;
  std::string error;
  ASSERT_TRUE(LoadGraspReachFilter(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml",
                                   QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml",
                                   0.2, &filter, &error))
      << error;
  robot_state_t state{};
  state.quat_WB[0] = 1.0;
  state.p_WB[2] = 0.596;
  grasp_candidates_t reply{};
  reply.request_id = 7;
  reply.success = true;
  reply.grasps = {TopGraspAt(1.5, 0.2, -0.4),  // 0.4 m below the ground
                  TopGraspAt(1.5, 0.2, 0.05), TopGraspAt(1.2, -0.3, 0.5)};
  reply.num_grasps = 3;
  grasp_candidates_t out;
  EXPECT_EQ(FilterGraspCandidates(reply, state, filter, &out), 1);
  ASSERT_TRUE(out.success);
  ASSERT_EQ(out.num_grasps, 2);
  EXPECT_DOUBLE_EQ(out.grasps[0].p_W_tcp[2], 0.05);  // order kept
  EXPECT_DOUBLE_EQ(out.grasps[1].p_W_tcp[2], 0.5);
  EXPECT_EQ(out.request_id, 7);

  reply.grasps = {TopGraspAt(1.5, 0.2, -0.4)};
  reply.num_grasps = 1;
  EXPECT_EQ(FilterGraspCandidates(reply, state, filter, &out), 1);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.num_grasps, 0);
  EXPECT_NE(out.failure_reason.find("no reachable candidate (1 refused; first: pre-grasp out of "
                                    "reach"),
            std::string::npos)
      << out.failure_reason;
}

TEST(GraspReachFilterTest, MissingFilesAreNamed) {
  GraspFilter filter;
  std::string error;
  EXPECT_FALSE(LoadGraspReachFilter("/nonexistent/robot.yaml",
                                    QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml",
                                    0.2, &filter, &error));
  EXPECT_NE(error.find("/nonexistent/robot.yaml"), std::string::npos) << error;
}

}  // namespace
}  // namespace quadsag::supervisor
