// The arm controller node on memq://: ROBOT_STATE in, ARM_COMMAND (same utime), BASE_COMMAND,
// ARM_STATUS and HEARTBEAT out; stale state is held.
#include "arm_controller_node.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/model/description.hpp"

namespace quadsag::arm_controller {
namespace {

namespace ch = bus::channels;

template <class Msg>
void PublishRaw(bus::Bus& bus, const std::string& channel, const Msg& msg) {
  std::vector<uint8_t> bytes(msg.getEncodedSize());
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bus.lcm().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_,
                                            &error));
    arm_ = std::make_unique<model::ArmModel>(desc_);
    bus_ = bus::Bus::Open("memq://", &error);
    ASSERT_NE(bus_, nullptr) << error;
    node_ = std::make_unique<ArmControllerNode>(*bus_, *arm_, config_, ArmControllerNodeOptions{});
    commands_ = std::make_unique<bus::Subscriber<arm_command_t>>(*bus_, ch::kArmCommand, 5000);
    base_ = std::make_unique<bus::Subscriber<base_command_t>>(*bus_, ch::kBaseCommand, 5000);
    status_ = std::make_unique<bus::Subscriber<arm_status_t>>(*bus_, ch::kArmStatus, 5000);
    heartbeats_ = std::make_unique<bus::Subscriber<heartbeat_t>>(*bus_, ch::kHeartbeat, 100);
  }

  robot_state_t State(int64_t utime) const {
    robot_state_t s{};
    s.utime = utime;
    s.quat_WB[0] = 1;
    s.p_WB[2] = 0.596;
    for (int i = 0; i < 7; ++i) s.arm_q[i] = config_.home_q[i];
    s.gripper_opening = 0.085;
    return s;
  }

  void Pump() {
    for (int i = 0; i < 3; ++i) bus_->HandleAvailable();
  }

  // The supervisor's command to hold the home posture (sequence 3) at `utime`, handled.
  void SendHomePosture(int64_t utime = 1000) {
    sag_command_t sag{};
    sag.utime = utime;
    sag.sequence = 3;
    sag.arm_units = sag_command_t::ARM_HOME_POSTURE;
    PublishRaw(*bus_, ch::kSagCommand, sag);
    Pump();
  }

  model::RobotDescription desc_;
  std::unique_ptr<model::ArmModel> arm_;
  arm_control::ArmControlConfig config_;
  std::unique_ptr<bus::Bus> bus_;
  std::unique_ptr<ArmControllerNode> node_;
  std::unique_ptr<bus::Subscriber<arm_command_t>> commands_;
  std::unique_ptr<bus::Subscriber<base_command_t>> base_;
  std::unique_ptr<bus::Subscriber<arm_status_t>> status_;
  std::unique_ptr<bus::Subscriber<heartbeat_t>> heartbeats_;
};

TEST_F(NodeTest, AnswersEveryStateWithACommandOfTheSameUtime) {
  SendHomePosture();
  for (int k = 1; k <= 100; ++k) {
    PublishRaw(*bus_, ch::kRobotState, State(k * 1000));
    Pump();
    ASSERT_EQ(commands_->counters().messages, static_cast<uint64_t>(k));
    EXPECT_EQ(commands_->latest().utime, k * 1000);
  }
  EXPECT_EQ(node_->states(), 100);
  // 250 Hz base commands and 100 Hz status on the robot clock: 100 ms -> 25 and 10.
  EXPECT_NEAR(static_cast<double>(base_->counters().messages), 25, 1);
  EXPECT_NEAR(static_cast<double>(status_->counters().messages), 10, 1);
  EXPECT_EQ(status_->latest().sag_sequence, 3);
  EXPECT_EQ(node_->publish_failures(), 0);
  node_->Poll(bus::WallClockRate::NowMonotonicUs());
  Pump();
  ASSERT_TRUE(heartbeats_->has_message());
  EXPECT_EQ(heartbeats_->latest().process, "arm_controller");
}

TEST_F(NodeTest, StaleStateIsHeldWithDamping) {
  PublishRaw(*bus_, ch::kRobotState, State(5000));
  Pump();
  const uint64_t before = commands_->counters().messages;
  node_->Poll(bus::WallClockRate::NowMonotonicUs() + 1'000'000);  // a second without state
  Pump();
  EXPECT_EQ(commands_->counters().messages, before + 1);
  EXPECT_EQ(commands_->latest().utime, 5000);
  EXPECT_DOUBLE_EQ(commands_->latest().kd[0], config_.hold_kd);
  EXPECT_EQ(node_->controller().counters().stale_state_holds, 1);
}

TEST_F(NodeTest, NaNStateNeverProducesNaN) {
  robot_state_t s = State(7000);
  s.arm_qd[2] = std::numeric_limits<double>::quiet_NaN();
  PublishRaw(*bus_, ch::kRobotState, s);  // the bus validator may already drop it
  PublishRaw(*bus_, ch::kRobotState, State(8000));
  Pump();
  ASSERT_TRUE(commands_->has_message());
  for (int i = 0; i < 7; ++i) EXPECT_TRUE(std::isfinite(commands_->latest().tau_ff[i]));
  EXPECT_EQ(commands_->counters().rejected, 0u);
}

// E-stop: every state is still answered (lockstep), with damping only at the measured joints,
// the gripper held and GAIT_DAMP for the base, however the SAG command reads; after the
// driver's RELEASED the commanded units start afresh (the home posture's stiffness is back).
TEST_F(NodeTest, AnEstopAnswersWithDampingOnlyUntilReleased) {
  bus::Estop op(*bus_, bus::EstopRole::kNode, "operator");
  bus::Estop driver(*bus_, bus::EstopRole::kDriver, "sim");
  SendHomePosture();
  ASSERT_TRUE(op.Send(estop_t::ENGAGE));
  Pump();
  for (int k = 2; k <= 40; ++k) {
    robot_state_t s = State(k * 1000);
    s.arm_q[1] += 0.1;  // the arm sags in the driver's damping: commands follow it
    PublishRaw(*bus_, ch::kRobotState, s);
    Pump();
    ASSERT_EQ(commands_->latest().utime, k * 1000);
    for (int i = 0; i < 7; ++i) {
      ASSERT_EQ(commands_->latest().kp[i], 0.0);
      ASSERT_EQ(commands_->latest().tau_ff[i], 0.0);
      ASSERT_DOUBLE_EQ(commands_->latest().q_des[i], s.arm_q[i]);
    }
    ASSERT_EQ(commands_->latest().gripper_mode, int8_t{arm_command_t::GRIPPER_HOLD});
  }
  EXPECT_EQ(base_->latest().gait, int8_t{base_command_t::GAIT_DAMP});
  EXPECT_EQ(status_->latest().mode, int8_t{arm_status_t::MODE_ESTOP});
  node_->Poll(bus::WallClockRate::NowMonotonicUs());
  Pump();
  EXPECT_EQ(heartbeats_->latest().state, int8_t{heartbeat_t::FAULT});
  ASSERT_TRUE(driver.Send(estop_t::RELEASED));
  SendHomePosture(41000);
  for (int k = 42; k <= 60; ++k) {
    PublishRaw(*bus_, ch::kRobotState, State(k * 1000));
    Pump();
  }
  double kp = 0;
  for (int i = 0; i < 7; ++i) kp += commands_->latest().kp[i];
  EXPECT_GT(kp, 0.0);
  EXPECT_EQ(status_->latest().mode, int8_t{arm_status_t::MODE_OK});
  node_->Poll(bus::WallClockRate::NowMonotonicUs());
  EXPECT_EQ(node_->heartbeat().state(), int8_t{heartbeat_t::RUNNING});
  EXPECT_EQ(node_->publish_failures(), 0);
}

}  // namespace
}  // namespace quadsag::arm_controller
