// The trunk controller node on memq://: ROBOT_STATE and BASE_COMMAND in, LEG_COMMAND out.
#include "trunk_controller_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"

namespace quadsag::trunk_controller {
namespace {

class TrunkControllerNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &robot_,
                                            &error))
        << error;
    ASSERT_TRUE(locomotion::LoadTrunkControllerConfig(
        QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml", &config_, &error))
        << error;
    bus_ = bus::Bus::Open("memq://", &error);
    ASSERT_NE(bus_, nullptr) << error;
    node_ = std::make_unique<TrunkControllerNode>(*bus_, robot_, config_);
    state_pub_ = std::make_unique<bus::Publisher<robot_state_t>>(*bus_, bus::channels::kRobotState);
    command_pub_ =
        std::make_unique<bus::Publisher<base_command_t>>(*bus_, bus::channels::kBaseCommand);
    legs_ = std::make_unique<bus::Subscriber<leg_command_t>>(
        *bus_, bus::channels::kLegCommand, 2000,
        [this](const leg_command_t& c) { received_.push_back(c); });
    heartbeats_ = std::make_unique<bus::Subscriber<heartbeat_t>>(*bus_, bus::channels::kHeartbeat);
  }

  robot_state_t State(int64_t utime) const {
    const model::RobotModel& model = node_->controller().model();
    robot_state_t s{};
    s.utime = utime;
    s.p_WB[2] = robot_.trunk.nominal_height;
    s.quat_WB[0] = 1;
    for (int i = 0; i < 12; ++i) s.leg_q[i] = model.home_leg_q()[i];
    for (int i = 0; i < 7; ++i) s.arm_q[i] = model.arm().home_q()[i];
    return s;
  }
  void SendCommand(int8_t gait, int64_t utime) {
    base_command_t c{};
    c.utime = utime;
    c.gait = gait;
    ASSERT_TRUE(command_pub_->Publish(c));
  }
  void SendStates(int64_t from_us, int64_t to_us, int8_t gait, bool with_command = true) {
    for (int64_t t = from_us; t < to_us; t += 1000) {
      if (with_command) SendCommand(gait, t);
      ASSERT_TRUE(state_pub_->Publish(State(t)));
      bus_->HandleAvailable();
    }
  }

  model::RobotDescription robot_;
  locomotion::TrunkControllerConfig config_;
  std::unique_ptr<bus::Bus> bus_;
  std::unique_ptr<TrunkControllerNode> node_;
  std::unique_ptr<bus::Publisher<robot_state_t>> state_pub_;
  std::unique_ptr<bus::Publisher<base_command_t>> command_pub_;
  std::unique_ptr<bus::Subscriber<leg_command_t>> legs_;
  std::unique_ptr<bus::Subscriber<heartbeat_t>> heartbeats_;
  std::vector<leg_command_t> received_;
};

TEST_F(TrunkControllerNodeTest, AnswersEveryFourthMillisecondStampedWithTheState) {
  SendStates(0, 40000, base_command_t::GAIT_STAND);
  ASSERT_EQ(received_.size(), 10u);
  for (size_t i = 0; i < received_.size(); ++i) {
    EXPECT_EQ(received_[i].utime, static_cast<int64_t>(4000 * i));
  }
  EXPECT_EQ(node_->commands_sent(), 10);
  EXPECT_EQ(node_->loop_stats().Snapshot().ticks, 10);
  EXPECT_EQ(node_->controller().status().mode, locomotion::ControllerMode::kStand);
  EXPECT_EQ(node_->heartbeat().state(), int8_t{heartbeat_t::RUNNING});
}

TEST_F(TrunkControllerNodeTest, WithoutCommandsItHoldsAStandAndSaysDegraded) {
  SendStates(0, 20000, base_command_t::GAIT_STAND, /*with_command=*/false);
  ASSERT_FALSE(received_.empty());
  EXPECT_EQ(node_->controller().status().mode, locomotion::ControllerMode::kStaleHold);
  EXPECT_EQ(node_->heartbeat().state(), int8_t{heartbeat_t::DEGRADED});
  EXPECT_NE(node_->heartbeat().message().detail.find("BASE_COMMAND"), std::string::npos);
  // Commands arrive: running.
  SendStates(20000, 40000, base_command_t::GAIT_TROT);
  EXPECT_EQ(node_->controller().status().mode, locomotion::ControllerMode::kTrot);
  EXPECT_EQ(node_->heartbeat().state(), int8_t{heartbeat_t::RUNNING});
}

TEST_F(TrunkControllerNodeTest, DampingIsAFault) {
  SendStates(0, 8000, base_command_t::GAIT_DAMP);
  EXPECT_EQ(node_->heartbeat().state(), int8_t{heartbeat_t::FAULT});
  ASSERT_FALSE(received_.empty());
  for (int i = 0; i < 12; ++i) EXPECT_EQ(received_.back().kp[i], 0.0);
}

TEST_F(TrunkControllerNodeTest, InvalidStatesAreRejectedByTheSubscriber) {
  SendStates(0, 4000, base_command_t::GAIT_STAND);
  const size_t before = received_.size();
  robot_state_t bad = State(4000);
  bad.leg_q[2] = std::nan("");
  // The publisher validates too: publish raw bytes past it.
  bus::Publisher<robot_state_t> raw(*bus_, bus::channels::kRobotState, 0, /*validate=*/false);
  raw.Publish(bad);
  bus_->HandleAvailable();
  EXPECT_EQ(received_.size(), before);
  node_->UpdateHeartbeat(/*force=*/true);
  bus_->HandleAvailable();
  ASSERT_TRUE(heartbeats_->has_message());
  const heartbeat_t& hb = heartbeats_->latest();
  EXPECT_EQ(hb.process, "trunk_controller");
  bool found = false;
  for (int i = 0; i < hb.num_counters; ++i) {
    if (hb.counter_names[i] == "ROBOT_STATE.rejected") {
      found = true;
      EXPECT_EQ(hb.counter_values[i], 1);
    }
  }
  EXPECT_TRUE(found);
}

// E-stop: damping-only commands (no stiffness) still answer every fourth millisecond, whatever
// BASE_COMMAND says; the operator's RESET alone changes nothing (it is the driver's to answer);
// on the driver's RELEASED the controller starts over and stands again.
TEST_F(TrunkControllerNodeTest, AnEstopDampsUntilTheDriverReleasesIt) {
  bus::Estop op(*bus_, bus::EstopRole::kNode, "operator");
  bus::Estop driver(*bus_, bus::EstopRole::kDriver, "sim");
  SendStates(0, 40000, base_command_t::GAIT_STAND);
  ASSERT_TRUE(op.Send(estop_t::ENGAGE, "test"));
  bus_->HandleAvailable();
  received_.clear();
  SendStates(40000, 80000, base_command_t::GAIT_TROT);
  ASSERT_TRUE(op.Send(estop_t::RESET));  // a request: the node waits for the driver's answer
  bus_->HandleAvailable();
  SendStates(80000, 120000, base_command_t::GAIT_TROT);
  ASSERT_EQ(received_.size(), 20u);
  for (const leg_command_t& c : received_) {
    for (int i = 0; i < 12; ++i) ASSERT_EQ(c.kp[i], 0.0) << "at " << c.utime;
  }
  EXPECT_EQ(node_->controller().status().mode, locomotion::ControllerMode::kDampCommanded);
  node_->UpdateHeartbeat(/*force=*/true);
  bus_->HandleAvailable();
  EXPECT_EQ(heartbeats_->latest().state, int8_t{heartbeat_t::FAULT});
  EXPECT_EQ(heartbeats_->latest().detail, "E-stop engaged by 'operator' (test): damping");
  ASSERT_TRUE(driver.Send(estop_t::RELEASED));
  bus_->HandleAvailable();
  received_.clear();
  SendStates(120000, 160000, base_command_t::GAIT_STAND);
  ASSERT_EQ(received_.size(), 10u);
  double kp = 0;
  for (int i = 0; i < 12; ++i) kp += received_.back().kp[i];
  EXPECT_GT(kp, 0.0);
  // Controlling again (still trotting to a stop after the trot the E-stop overrode).
  EXPECT_NE(node_->controller().status().mode, locomotion::ControllerMode::kDampCommanded);
}

}  // namespace
}  // namespace quadsag::trunk_controller
