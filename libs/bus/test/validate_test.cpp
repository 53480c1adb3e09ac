#include "quadsag/bus/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadsag/bus/sample_messages.hpp"

namespace quadsag::bus {
namespace {

template <class Msg>
std::string Why(const Msg& m) {
  std::string why;
  EXPECT_FALSE(Validate(m, &why));
  return why;
}

TEST(Validate, SamplesAreValid) {
  std::string why;
  EXPECT_TRUE(Validate(samples::RobotState(), &why)) << why;
  EXPECT_TRUE(Validate(samples::LegCommand(), &why)) << why;
  EXPECT_TRUE(Validate(samples::ArmCommand(), &why)) << why;
  EXPECT_TRUE(Validate(samples::BaseCommand(), &why)) << why;
  EXPECT_TRUE(Validate(samples::CameraFrame(), &why)) << why;
  EXPECT_TRUE(Validate(samples::Detections(), &why)) << why;
  EXPECT_TRUE(Validate(samples::DetectorTarget(), &why)) << why;
  EXPECT_TRUE(Validate(samples::GraspRequest(), &why)) << why;
  EXPECT_TRUE(Validate(samples::GraspCandidates(), &why)) << why;
  EXPECT_TRUE(Validate(samples::SagCommand(), &why)) << why;
  EXPECT_TRUE(Validate(samples::ArmStatus(), &why)) << why;
  EXPECT_TRUE(Validate(samples::BtStatus(), &why)) << why;
  EXPECT_TRUE(Validate(samples::Heartbeat(), &why)) << why;
  EXPECT_TRUE(Validate(samples::SimTruth(), &why)) << why;
  EXPECT_TRUE(Validate(samples::SimControl(), &why)) << why;
}

TEST(Validate, RobotState) {
  auto m = samples::RobotState();
  m.quat_WB[0] = 0.5;
  EXPECT_EQ(Why(m), "robot_state_t.quat_WB is not a unit quaternion (norm 0.5)");
  m = samples::RobotState();
  m.leg_mode = 9;
  EXPECT_EQ(Why(m), "robot_state_t.leg_mode = 9 is not a known value");
  m = samples::RobotState();
  m.foot_force[2] = -1;
  EXPECT_EQ(Why(m), "robot_state_t.foot_force[2] is negative");
}

TEST(Validate, BaseCommandRanges) {
  auto m = samples::BaseCommand();
  m.v_B[0] = 5;
  EXPECT_EQ(Why(m), "base_command_t.v_B[0] = 5 exceeds 2");
  m = samples::BaseCommand();
  m.pitch = 1.0;
  EXPECT_EQ(Why(m), "base_command_t.pitch = 1 is outside [-0.6, 0.6]");
  m = samples::BaseCommand();
  m.gait = 7;
  EXPECT_EQ(Why(m), "base_command_t.gait = 7 is not a known value");
}

TEST(Validate, CameraFrame) {
  auto m = samples::CameraFrame(424, 240);
  m.depth_size -= 2;
  m.depth.resize(m.depth_size);
  EXPECT_EQ(Why(m),
            "camera_frame_t.depth_size does not match width * height * 2 of depth_intrinsics");
  m = samples::CameraFrame(424, 240);
  m.color_intrinsics.fx = 0;
  EXPECT_EQ(Why(m), "camera_frame_t.color_intrinsics has a non-positive focal length");
  m = samples::CameraFrame(424, 240);
  m.color_encoding = 5;
  EXPECT_EQ(Why(m), "camera_frame_t.color_encoding = 5 is not a known value");
  m = samples::CameraFrame(424, 240);
  m.depth_min = 6;
  EXPECT_EQ(Why(m), "camera_frame_t.depth_min must be in [0, depth_max)");
}

TEST(Validate, DetectionsAndGrasps) {
  auto d = samples::Detections();
  d.detections[1].box[0] = 100;  // x_min beyond x_max
  EXPECT_EQ(Why(d), "detections_t.detections.box has x_min > x_max or y_min > y_max");
  d = samples::Detections();
  d.target_index = 2;
  EXPECT_EQ(Why(d), "detections_t.target_index is not an index into detections");
  auto g = samples::GraspCandidates();
  g.grasps[2].quat_WG[0] = std::nan("");
  EXPECT_EQ(Why(g), "grasp_candidates_t.grasps.quat_WG[0] is not finite");
  g = samples::GraspCandidates();
  g.success = false;
  EXPECT_EQ(Why(g), "grasp_candidates_t.failure_reason is empty although success is false");
  auto r = samples::GraspRequest();
  r.use_box = false;
  r.target_class.clear();
  EXPECT_EQ(Why(r), "grasp_request_t.target_class is empty and use_box is false");
}

TEST(Validate, SagCommandAndSimControl) {
  auto s = samples::SagCommand();
  s.arm_units = 1 << 12;
  EXPECT_EQ(Why(s), "sag_command_t.arm_units has unknown bits");
  s.arm_units = sag_command_t::ARM_LOOK_NEAR;  // the highest known bit
  EXPECT_TRUE(Validate(s, nullptr));
  s.arm_units = 2 * sag_command_t::ARM_LOOK_NEAR;
  EXPECT_EQ(Why(s), "sag_command_t.arm_units has unknown bits");
  s = samples::SagCommand();
  s.side = 3;
  EXPECT_EQ(Why(s), "sag_command_t.side = 3 is not a known value");
  auto c = samples::SimControl();
  c.body.clear();
  EXPECT_EQ(Why(c), "sim_control_t.body is empty");
  c = samples::SimControl();
  c.command = sim_control_t::LOAD_SCENARIO;
  EXPECT_EQ(Why(c), "sim_control_t.scenario_path is empty");
}

TEST(Validate, HeartbeatCounterArraysMustAgree) {
  auto h = samples::Heartbeat();
  h.counter_values.pop_back();
  EXPECT_EQ(Why(h), "heartbeat_t.num_counters = 2 but the array holds 1");
}

// Issue 17: gains and torques of 1e300, or a force or pose of 1e300, were accepted and reached
// the physics engine. Each commanded quantity has a contract bound (sim/DRIVER_CONTRACT.md).
TEST(Validate, CommandsHaveContractBounds) {
  auto leg = samples::LegCommand();
  leg.kp[3] = 1e300;
  EXPECT_EQ(Why(leg), "leg_command_t.kp[3] = 1e+300 exceeds 5000");
  leg = samples::LegCommand();
  leg.kd[0] = 501;
  EXPECT_EQ(Why(leg), "leg_command_t.kd[0] = 501 exceeds 500");
  leg = samples::LegCommand();
  leg.tau_ff[11] = -1e300;
  EXPECT_EQ(Why(leg), "leg_command_t.tau_ff[11] = -1e+300 exceeds 1000");
  leg = samples::LegCommand();
  leg.q_des[5] = 2e3;
  EXPECT_EQ(Why(leg), "leg_command_t.q_des[5] = 2000 exceeds 1000");
  leg = samples::LegCommand();
  leg.qd_des[5] = std::nan("");
  EXPECT_EQ(Why(leg), "leg_command_t.qd_des[5] is not finite");

  auto arm = samples::ArmCommand();
  arm.kp[6] = 1e300;
  EXPECT_EQ(Why(arm), "arm_command_t.kp[6] = 1e+300 exceeds 5000");
  arm = samples::ArmCommand();
  arm.tau_ff[0] = 1e300;
  EXPECT_EQ(Why(arm), "arm_command_t.tau_ff[0] = 1e+300 exceeds 1000");
  arm = samples::ArmCommand();
  arm.gripper_force = 1e300;
  EXPECT_EQ(Why(arm), "arm_command_t.gripper_force = 1e+300 is outside [0, 1000]");

  auto sag = samples::SagCommand();
  sag.has_grasp = true;
  sag.grasp = samples::Grasp();
  sag.grasp.p_W_tcp[2] = 1e300;
  EXPECT_EQ(Why(sag), "sag_command_t.grasps.p_W_tcp[2] = 1e+300 exceeds 1000");

  auto sim = samples::SimControl();
  sim.force_W[1] = 1e300;
  EXPECT_EQ(Why(sim), "sim_control_t.force_W[1] = 1e+300 exceeds 10000");
  sim = samples::SimControl();
  sim.command = sim_control_t::SET_OBJECT_POSE;
  sim.p_W[0] = 1e300;
  EXPECT_EQ(Why(sim), "sim_control_t.p_W[0] = 1e+300 exceeds 1000");
  sim = samples::SimControl();
  sim.command = sim_control_t::SET_OBJECT_VELOCITY;
  sim.w_W[2] = -1e9;
  EXPECT_EQ(Why(sim), "sim_control_t.w_W[2] = -1e+09 exceeds 100");

  auto state = samples::RobotState();
  state.p_WB[2] = 1e300;
  EXPECT_EQ(Why(state), "robot_state_t.p_WB[2] = 1e+300 exceeds 1000");
  // What the controllers send stays inside (their largest gains are 400 and 200).
  leg = samples::LegCommand();
  for (double& k : leg.kp) k = 400;
  std::string why;
  EXPECT_TRUE(Validate(leg, &why)) << why;
}

TEST(Validate, ArraysAndStringsHaveSizeLimits) {
  auto d = samples::Detections();
  d.detections.resize(kMaxDetections + 1, d.detections[0]);
  d.num_detections = kMaxDetections + 1;
  EXPECT_EQ(Why(d), "detections_t.num_detections = 1025 exceeds the limit 1024");
  auto t = samples::DetectorTarget();
  t.class_name = std::string(kMaxStringBytes + 1, 'a');
  EXPECT_EQ(Why(t), "detector_target_t.class_name is 4097 bytes long, over the limit 4096");
}

}  // namespace
}  // namespace quadsag::bus
