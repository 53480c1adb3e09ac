// The contract checks on fabricated driver output: the failures name what is wrong.
#include "checks.hpp"

#include <gtest/gtest.h>

#include <string>

#include "quadsag/launcher/graph.hpp"

namespace quadsag::driver_check {
namespace {

class ChecksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &robot_,
                                            &error))
        << error;
  }
  robot_state_t State(int64_t utime) const {
    robot_state_t s{};
    s.utime = utime;
    s.quat_WB[0] = 1;
    for (int leg = 0; leg < 4; ++leg) {
      for (int j = 0; j < 3; ++j) s.leg_q[3 * leg + j] = robot_.legs.legs[leg].home_q[j];
    }
    for (int j = 0; j < 7; ++j) s.arm_q[j] = robot_.arm.home_q[j];
    s.leg_mode = s.arm_mode = robot_state_t::MODE_DAMPING;
    return s;
  }
  static CheckResult Find(const std::vector<CheckResult>& results, const std::string& name) {
    for (const CheckResult& r : results) {
      if (r.name == name) return r;
    }
    return {"(missing)", false, "no such check"};
  }
  model::RobotDescription robot_;
  CheckOptions options_;
};

TEST_F(ChecksTest, StateRateOnBothClocks) {
  ContractObserver ok(robot_, options_), slow(robot_, options_);
  for (int i = 0; i < 1000; ++i) {
    ok.OnState(State(1000 * i), 1000 * i);
    if (i % 2 == 0) slow.OnState(State(1000 * i), 1000 * i);  // every other state dropped
  }
  EXPECT_TRUE(Find(ok.Results(), "ROBOT_STATE rate").passed)
      << Find(ok.Results(), "ROBOT_STATE rate").detail;
  const CheckResult r = Find(slow.Results(), "ROBOT_STATE rate");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("500.0 Hz (wall clock), median period 2.000 ms"), std::string::npos)
      << r.detail;
}

TEST_F(ChecksTest, ClockGoingBackIsReported) {
  ContractObserver o(robot_, options_);
  o.OnState(State(2000), 0);
  o.OnState(State(1000), 1000);
  const CheckResult r = Find(o.Results(), "ROBOT_STATE utime monotonic");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("2000 -> 1000 us"), std::string::npos) << r.detail;
}

TEST_F(ChecksTest, OutOfRangeStatesAreNamed) {
  ContractObserver o(robot_, options_);
  robot_state_t s = State(0);
  s.leg_q[4] = 10;  // far outside the HFE limits
  o.OnState(s, 0);
  s = State(1000);
  s.quat_WB[0] = 0.5;  // not a unit quaternion
  o.OnState(s, 1000);
  const CheckResult r = Find(o.Results(), "ROBOT_STATE sizes and ranges");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("leg_q[4]"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("quat_WB"), std::string::npos) << r.detail;
}

TEST_F(ChecksTest, IntrinsicsMustMatchADescribedMode) {
  ContractObserver o(robot_, options_);
  camera_frame_t f{};
  f.color_intrinsics = {424, 240, 314.625, 314.625, 212.26, 120.86};
  f.depth_intrinsics = f.color_intrinsics;
  f.color_size = 424 * 240 * 3;
  f.color.resize(f.color_size);
  f.depth_size = 424 * 240 * 2;
  f.depth.resize(f.depth_size);
  f.depth_min = 0.18;
  f.depth_max = 5;
  f.quat_BC[0] = f.quat_WC[0] = 1;
  o.OnCamera(f, 0);
  EXPECT_TRUE(Find(o.Results(), "CAMERA intrinsics").passed)
      << Find(o.Results(), "CAMERA intrinsics").detail;
  f.color_intrinsics.fx = 300;
  o.OnCamera(f, 1000);
  const CheckResult r = Find(o.Results(), "CAMERA intrinsics");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("differ from the description"), std::string::npos) << r.detail;
}

TEST_F(ChecksTest, WatchdogTimingIsMeasuredOnTheRobotClock) {
  WatchdogObserver good("legs", options_), never("legs", options_), early("legs", options_);
  for (int64_t t = 0; t <= 500'000; t += 1000) {
    for (WatchdogObserver* w : {&good, &never, &early}) {
      w->OnCommandSent(t);
      w->OnMode(t + 1000, robot_state_t::MODE_COMMANDED);
    }
  }
  for (WatchdogObserver* w : {&good, &never, &early}) w->OnStopped();
  for (int64_t t = 501'000; t <= 1'500'000; t += 1000) {
    good.OnMode(t, t > 550'000 ? robot_state_t::MODE_DAMPING : robot_state_t::MODE_COMMANDED);
    never.OnMode(t, robot_state_t::MODE_COMMANDED);
    early.OnMode(t, robot_state_t::MODE_DAMPING);
  }
  EXPECT_TRUE(good.Result().passed) << good.Result().detail;
  EXPECT_NE(good.Result().detail.find("0.051 s after the last command"), std::string::npos)
      << good.Result().detail;
  EXPECT_FALSE(never.Result().passed);
  EXPECT_NE(never.Result().detail.find("does not go to damping"), std::string::npos);
  EXPECT_FALSE(early.Result().passed);
  EXPECT_NE(early.Result().detail.find("0.001 s after"), std::string::npos)
      << early.Result().detail;
}

TEST(RobotGraphTest, HardwareGraphLoadsWithTheDriverInPlaceOfTheSimulator) {
  launcher::Graph g;
  std::string error;
  ASSERT_TRUE(launcher::LoadGraph(QUADSAG_SOURCE_DIR "/configs/graphs/robot.yaml", &g, &error))
      << error;
  bool has_driver = false;
  for (const auto& p : g.processes) {
    EXPECT_NE(p.name, "sim");
    EXPECT_FALSE(p.host.empty()) << p.name << " has no host";
    if (p.name == "detector" || p.name == "grasp_generator") {
      EXPECT_EQ(p.host, "jetson");
    }
    has_driver |= p.name == "driver";
  }
  EXPECT_TRUE(has_driver);
}

}  // namespace
}  // namespace quadsag::driver_check
