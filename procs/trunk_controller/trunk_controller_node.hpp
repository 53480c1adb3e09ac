#pragma once
// The trunk controller process without its main(): ROBOT_STATE + BASE_COMMAND -> LEG_COMMAND at
// 250 Hz on the robot clock (ticks on utime multiples of 4000 us, which the simulator's lockstep
// waits for), stamped with the utime of the state it answers. Thin: decode, Step, encode.
// HEARTBEAT "trunk_controller": loop statistics, DEGRADED while holding a stand on stale
// inputs, FAULT when fallen or damping. E-stop engaged: damping commands (GAIT_DAMP), so lockstep
// goes on; released, the controller starts over and stands up from where the trunk is.
#include <cstdint>

#include "quadsag/base_command_t.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/leg_command_t.hpp"
#include "quadsag/locomotion/trunk_controller.hpp"
#include "quadsag/robot_state_t.hpp"

namespace quadsag::trunk_controller {

class TrunkControllerNode {
 public:
  TrunkControllerNode(bus::Bus& bus, const model::RobotDescription& robot,
                      const locomotion::TrunkControllerConfig& config);

  // Publishes the heartbeat when due (or `force`).
  void UpdateHeartbeat(bool force = false);

  const locomotion::TrunkController& controller() const { return controller_; }
  const bus::LoopStats& loop_stats() const { return stats_; }
  int64_t commands_sent() const { return commands_sent_; }
  const bus::HeartbeatPublisher& heartbeat() const { return heartbeat_; }

 private:
  void OnState(const robot_state_t& state);
  void UpdateHealth();

  locomotion::TrunkController controller_;
  bus::RobotClockScheduler scheduler_;
  bus::LoopStats stats_;
  bus::Publisher<leg_command_t> leg_publisher_;
  bus::Subscriber<base_command_t> command_subscriber_;
  bus::HeartbeatPublisher heartbeat_;
  bus::Estop estop_;
  bus::Subscriber<robot_state_t> state_subscriber_;  // last: its callback uses the members above
  int64_t latest_utime_ = 0;
  int64_t commands_sent_ = 0;
  locomotion::ControllerMode reported_mode_ = locomotion::ControllerMode::kStand;
  bool reported_once_ = false;
  bool reported_estop_ = false;
};

}  // namespace quadsag::trunk_controller
