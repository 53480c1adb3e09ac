#pragma once
// The real ODE simulator with the trunk controller in the loop, for the integration tests:
// 1 kHz physics and low-level law, the controller every 4th step (250 Hz on the robot clock),
// the arm held by a joint PD with gravity compensation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "quadsag/locomotion/trunk_controller.hpp"
#include "quadsag/sim/world.hpp"

namespace quadsag::locomotion::testing {

class SimHarness {
 public:
  SimHarness();
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  // Runs `seconds` of sim time; `each_ms(t)` runs before every physics step (t in s since the
  // harness started) and may change command(), arm_q_des() or the freeze flags.
  void Run(double seconds, const std::function<void(double)>& each_ms = {});

  sim::World& world() { return *world_; }
  TrunkController& controller() { return *controller_; }
  base_command_t& command() { return command_; }
  model::ArmVector& arm_q_des() { return arm_q_des_; }
  const robot_state_t& state() const { return state_; }
  const leg_command_t& last_leg_command() const { return leg_command_; }
  // Stale-input experiments: stop refreshing the command's utime, or keep feeding an old state.
  bool freeze_command = false;
  bool freeze_state = false;

  double time() const { return world_->time_us() * 1e-6; }
  bool fallen() const;
  Eigen::Vector3d p_WB() const;
  double yaw() const;
  double roll() const;
  double pitch() const;
  model::FootPositions FeetInWorld() const;

  static double Yaw(const robot_state_t& s);

 private:
  bool ok_ = false;
  std::string error_;
  model::RobotDescription desc_;
  TrunkControllerConfig config_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<TrunkController> controller_;
  base_command_t command_{};
  model::ArmVector arm_q_des_;
  robot_state_t state_{};
  robot_state_t controller_state_{};
  leg_command_t leg_command_{};
};

}  // namespace quadsag::locomotion::testing
