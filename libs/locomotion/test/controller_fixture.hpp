#pragma once
// A robot at rest at its home posture, for controller tests without the simulator.
#include <cstring>
#include <string>

#include "quadsag/locomotion/trunk_controller.hpp"

namespace quadsag::locomotion::testing {

inline model::RobotDescription LoadRobot() {
  model::RobotDescription desc;
  std::string error;
  model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc, &error);
  return desc;
}

inline TrunkControllerConfig LoadConfig() {
  TrunkControllerConfig config;
  std::string error;
  LoadTrunkControllerConfig(QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml",
                            &config, &error);
  return config;
}

inline robot_state_t HomeState(const model::RobotModel& model, int64_t utime, double height) {
  robot_state_t s{};
  s.utime = utime;
  s.p_WB[2] = height;
  s.quat_WB[0] = 1;
  const model::LegJointVector q = model.home_leg_q();
  for (int i = 0; i < 12; ++i) s.leg_q[i] = q[i];
  const model::ArmVector qa = model.arm().home_q();
  for (int i = 0; i < 7; ++i) s.arm_q[i] = qa[i];
  for (int f = 0; f < 4; ++f) s.foot_contact[f] = true;
  return s;
}

inline base_command_t Command(int8_t gait, int64_t utime) {
  base_command_t c{};
  c.utime = utime;
  c.gait = gait;
  return c;
}

}  // namespace quadsag::locomotion::testing
