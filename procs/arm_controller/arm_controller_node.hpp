#pragma once
// The arm controller process without its main(): every ROBOT_STATE runs ArmController::Step and
// publishes ARM_COMMAND stamped with that state's utime (the lockstep simulator waits for it),
// BASE_COMMAND and ARM_STATUS at their robot-clock rates. DETECTIONS and SAG_COMMAND are kept
// as latest values. When ROBOT_STATE stops (wall clock), the arm is held with damping. E-stop
// engaged: damping-only commands (ArmController::Estop) answer each state, so lockstep goes on.
#include <cstdint>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_control/arm_controller.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::arm_controller {

struct ArmControllerNodeOptions {
  double base_command_rate_hz = 250;
  double status_rate_hz = 100;
  double heartbeat_hz = 2;
  double state_timeout = 0.05;  // s of wall clock without ROBOT_STATE -> hold with damping
};

class ArmControllerNode {
 public:
  ArmControllerNode(bus::Bus& bus, const model::ArmModel& arm,
                    const arm_control::ArmControlConfig& config,
                    const ArmControllerNodeOptions& options);

  // Call from the main loop: holds the arm if ROBOT_STATE is stale (wall clock `now_us`,
  // monotonic) and publishes HEARTBEAT when due.
  void Poll(int64_t now_us);

  const arm_control::ArmController& controller() const { return controller_; }
  int64_t states() const { return states_; }
  int64_t publish_failures() const { return publish_failures_; }
  const bus::HeartbeatPublisher& heartbeat() const { return heartbeat_; }

 private:
  void OnState(const robot_state_t& state);

  arm_control::ArmController controller_;
  ArmControllerNodeOptions options_;
  bus::Publisher<arm_command_t> arm_pub_;
  bus::Publisher<base_command_t> base_pub_;
  bus::Publisher<arm_status_t> status_pub_;
  bus::Subscriber<detections_t> detections_;
  bus::Subscriber<sag_command_t> sag_;
  bus::Estop estop_;
  bus::Subscriber<robot_state_t> state_;
  bus::HeartbeatPublisher heartbeat_;
  bus::LoopStats loop_stats_;
  bus::RobotClockScheduler base_schedule_;
  bus::RobotClockScheduler status_schedule_;
  int64_t latest_utime_ = 0;
  int64_t last_state_wall_us_ = -1;
  int64_t last_hold_wall_us_ = 0;
  int64_t states_ = 0;
  int64_t publish_failures_ = 0;
  int64_t bad_states_ = 0, stale_holds_ = 0, torque_clamps_ = 0, no_command_ticks_ = 0,
          stale_detections_ = 0;
};

}  // namespace quadsag::arm_controller
