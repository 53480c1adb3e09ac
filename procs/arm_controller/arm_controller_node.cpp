#include "arm_controller_node.hpp"

#include "quadsag/bus/channels.hpp"

namespace quadsag::arm_controller {

namespace ch = bus::channels;

ArmControllerNode::ArmControllerNode(bus::Bus& bus, const model::ArmModel& arm,
                                     const arm_control::ArmControlConfig& config,
                                     const ArmControllerNodeOptions& options)
    : controller_(arm, config),
      options_(options),
      arm_pub_(bus, ch::kArmCommand),
      base_pub_(bus, ch::kBaseCommand),
      status_pub_(bus, ch::kArmStatus),
      detections_(bus, ch::kDetections, 16),
      sag_(bus, ch::kSagCommand, 16),
      estop_(bus, bus::EstopRole::kNode, "arm_controller"),
      state_(bus, ch::kRobotState, 200, [this](const robot_state_t& s) { OnState(s); }),
      heartbeat_(bus, "arm_controller", options.heartbeat_hz),
      loop_stats_(1e3),
      base_schedule_(options.base_command_rate_hz),
      status_schedule_(options.status_rate_hz) {
  heartbeat_.Track(state_);
  heartbeat_.Track(detections_);
  heartbeat_.Track(sag_);
  heartbeat_.Track(arm_pub_);
  heartbeat_.Track(base_pub_);
  heartbeat_.Track(status_pub_);
  heartbeat_.TrackCounter("bad_states", &bad_states_);
  heartbeat_.TrackCounter("stale_state_holds", &stale_holds_);
  heartbeat_.TrackCounter("torque_clamps", &torque_clamps_);
  heartbeat_.TrackCounter("no_command_ticks", &no_command_ticks_);
  heartbeat_.TrackCounter("stale_detection_ticks", &stale_detections_);
  heartbeat_.TrackLoop(&loop_stats_);
  estop_.Track(&heartbeat_);
  heartbeat_.SetState(heartbeat_t::RUNNING);
}

void ArmControllerNode::OnState(const robot_state_t& state) {
  const bus::ComputeTimer timer;
  latest_utime_ = state.utime;
  last_state_wall_us_ = bus::WallClockRate::NowMonotonicUs();
  // Inputs computed by other processes from this same state are a race: use those from before.
  const detections_t* det = detections_.LatestBefore(state.utime);
  const sag_command_t* sag = sag_.LatestBefore(state.utime);
  static const sag_command_t kNoCommand{};
  const arm_control::ArmControllerOutput& out =
      estop_.engaged() ? controller_.Estop(state)
                       : controller_.Step(state, det, sag != nullptr ? *sag : kNoCommand, state.utime);
  ++states_;
  // ARM_COMMAND last: the simulator steps once it has it, and the base command and status must
  // be on the bus before the next state.
  if (base_schedule_.Due(state.utime) && !base_pub_.Publish(out.base)) ++publish_failures_;
  if (status_schedule_.Due(state.utime) && !status_pub_.Publish(out.status)) ++publish_failures_;
  if (!arm_pub_.Publish(out.arm)) ++publish_failures_;
  const auto& c = controller_.counters();
  bad_states_ = c.bad_states;
  torque_clamps_ = c.torque_clamps;
  no_command_ticks_ = c.no_command_ticks;
  stale_detections_ = c.stale_detections;
  loop_stats_.Record(state.utime, timer.ElapsedUs());
}

void ArmControllerNode::Poll(int64_t now_us) {
  const int64_t timeout_us = static_cast<int64_t>(options_.state_timeout * 1e6);
  if (last_state_wall_us_ >= 0 && now_us - last_state_wall_us_ > timeout_us &&
      now_us - last_hold_wall_us_ > timeout_us) {
    // No state to answer: hold the last position with damping (the driver's watchdog does the
    // same if even this is lost).
    const arm_control::ArmControllerOutput& out = controller_.HoldStale();
    if (!arm_pub_.Publish(out.arm)) ++publish_failures_;
    if (!base_pub_.Publish(out.base)) ++publish_failures_;
    stale_holds_ = controller_.counters().stale_state_holds;
    last_hold_wall_us_ = now_us;
    heartbeat_.SetState(heartbeat_t::DEGRADED, "ROBOT_STATE stale: holding the arm");
  } else if (estop_.engaged()) {
    if (heartbeat_.state() != heartbeat_t::FAULT)
      heartbeat_.SetState(heartbeat_t::FAULT, estop_.latch().Describe() + ": damping");
  } else if (last_state_wall_us_ >= 0 && now_us - last_state_wall_us_ <= timeout_us &&
             heartbeat_.state() != heartbeat_t::RUNNING) {
    heartbeat_.SetState(heartbeat_t::RUNNING);
  }
  heartbeat_.Update(latest_utime_);
}

}  // namespace quadsag::arm_controller
