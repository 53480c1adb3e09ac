#include "trunk_controller_node.hpp"

#include "quadsag/bus/channels.hpp"

namespace quadsag::trunk_controller {

TrunkControllerNode::TrunkControllerNode(bus::Bus& bus, const model::RobotDescription& robot,
                                         const locomotion::TrunkControllerConfig& config)
    : controller_(robot, config),
      scheduler_(config.rate_hz),
      stats_(1e6 / config.rate_hz),
      leg_publisher_(bus, bus::channels::kLegCommand),
      command_subscriber_(bus, bus::channels::kBaseCommand, 50),
      heartbeat_(bus, "trunk_controller"),
      estop_(bus, bus::EstopRole::kNode, "trunk_controller"),
      state_subscriber_(bus, bus::channels::kRobotState, 2000,
                        [this](const robot_state_t& s) { OnState(s); }) {
  heartbeat_.Track(state_subscriber_);
  heartbeat_.Track(command_subscriber_);
  heartbeat_.Track(leg_publisher_);
  heartbeat_.TrackLoop(&stats_);
  estop_.Track(&heartbeat_);
  heartbeat_.SetState(heartbeat_t::STARTING, "waiting for ROBOT_STATE");
}

void TrunkControllerNode::OnState(const robot_state_t& state) {
  latest_utime_ = state.utime;
  if (!scheduler_.Due(state.utime)) return;
  const bus::ComputeTimer timer;
  // Before the first BASE_COMMAND an invalid gait makes the controller hold a stand.
  base_command_t none{};
  none.gait = -1;
  // The arm controller's answer to this same state may or may not have arrived: use the one
  // from before it, so runs are reproducible.
  const base_command_t* before = command_subscriber_.LatestBefore(state.utime);
  // Released from an E-stop: start over, as a restarted controller would (stand up first).
  if (estop_.TakeReleased()) controller_.Reset();
  base_command_t damp{};
  damp.utime = state.utime;
  damp.gait = base_command_t::GAIT_DAMP;
  const base_command_t& command = estop_.engaged() ? damp : before != nullptr ? *before : none;
  leg_command_t cmd = controller_.Step(state, command, state.utime);
  cmd.utime = state.utime;
  if (leg_publisher_.Publish(cmd)) ++commands_sent_;
  stats_.Record(state.utime, timer.ElapsedUs());
  UpdateHealth();
}

void TrunkControllerNode::UpdateHealth() {
  const locomotion::TrunkControllerStatus& s = controller_.status();
  const bool estop = estop_.engaged();
  // SetState allocates: on change only.
  if (reported_once_ && s.mode == reported_mode_ && estop == reported_estop_) return;
  reported_once_ = true;
  reported_mode_ = s.mode;
  reported_estop_ = estop;
  if (estop) {
    heartbeat_.SetState(heartbeat_t::FAULT, estop_.latch().Describe() + ": damping");
    heartbeat_.Update(latest_utime_, /*force=*/true);
    return;
  }
  switch (s.mode) {
    case locomotion::ControllerMode::kStand:
    case locomotion::ControllerMode::kTrot:
      heartbeat_.SetState(heartbeat_t::RUNNING, "");
      break;
    case locomotion::ControllerMode::kStaleHold:
      heartbeat_.SetState(heartbeat_t::DEGRADED, s.detail);
      break;
    case locomotion::ControllerMode::kDampCommanded:
    case locomotion::ControllerMode::kFallen:
    case locomotion::ControllerMode::kInvalidInput:
      heartbeat_.SetState(heartbeat_t::FAULT, s.detail);
      break;
  }
  heartbeat_.Update(latest_utime_, /*force=*/true);
}

void TrunkControllerNode::UpdateHeartbeat(bool force) {
  heartbeat_.Update(latest_utime_, force);
}

}  // namespace quadsag::trunk_controller
