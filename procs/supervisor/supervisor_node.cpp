#include "supervisor_node.hpp"

#include <cstdio>

#include "quadsag/bus/channels.hpp"

namespace quadsag::supervisor {

namespace ch = bus::channels;

SupervisorNode::SupervisorNode(bus::Bus& bus, std::unique_ptr<behavior::sag::SagSupervisor> sag,
                               double rate_hz)
    : bus_(bus),
      sag_(std::move(sag)),
      scheduler_(rate_hz),
      stats_(1e6 / rate_hz),
      arm_status_(bus, ch::kArmStatus),
      detections_(bus, ch::kDetections),
      grasp_candidates_(bus, ch::kGraspCandidates),
      sag_command_(bus, ch::kSagCommand),
      grasp_request_(bus, ch::kGraspRequest, 1024),
      detector_target_(bus, ch::kDetectorTarget, 512),
      bt_status_(bus, ch::kBtStatus, 64 * 1024),
      heartbeat_(bus, "supervisor"),
      estop_(bus, bus::EstopRole::kNode, "supervisor"),
      robot_state_(bus, ch::kRobotState, 2000,
                   [this](const robot_state_t& s) { OnRobotState(s); }) {
  // A reply carries its request's stamp: it may be as old as the reply timeout allows (the id
  // pairs it with the request); ahead of the clock is refused as for every input.
  grasp_candidates_.SetClockWindow(int64_t{60'000'000}, -1);
  heartbeat_.Track(arm_status_);
  heartbeat_.Track(detections_);
  heartbeat_.Track(grasp_candidates_);
  heartbeat_.Track(robot_state_);
  heartbeat_.Track(sag_command_);
  heartbeat_.Track(bt_status_);
  heartbeat_.TrackLoop(&stats_);
  estop_.Track(&heartbeat_);
  heartbeat_.TrackCounter("estop_restarts", &restarts_);
  heartbeat_.SetState(heartbeat_t::RUNNING);
  bt_msg_.tree_id = sag_->tree().id();
}

void SupervisorNode::OnRobotState(const robot_state_t& state) {
  if (!scheduler_.Due(state.utime)) return;
  const bus::ComputeTimer timer;
  if (estop_.TakeEngaged()) {
    std::fprintf(stderr, "supervisor: %s: mission stopped\n", estop_.latch().Describe().c_str());
    heartbeat_.SetState(heartbeat_t::FAULT, estop_.latch().Describe() + ": mission stopped");
  }
  if (estop_.engaged()) {
    AnswerDuringEstop(state);
    stats_.Record(state.utime, timer.ElapsedUs());
    heartbeat_.Update(state.utime);
    return;
  }
  if (estop_.TakeReleased()) {
    // A new tree: the old one's timers ran on through the stop and its plan is stale.
    if (restart_) {
      if (auto fresh = restart_()) {
        sag_ = std::move(fresh);
        bt_msg_.tree_id = sag_->tree().id();
        filtered_request_id_ = filtered_utime_ = -1;
        ++restarts_;
      }
    }
    std::fprintf(stderr, "supervisor: E-stop released: %s\n",
                 restart_ ? "the mission starts over" : "the mission goes on");
    heartbeat_.SetState(heartbeat_t::RUNNING);
  }
  behavior::sag::SagInputs in;
  in.robot_state = &state;
  // Inputs other processes computed from this same state are a race: use those from before.
  in.arm_status = arm_status_.LatestBefore(state.utime);
  in.detections = detections_.LatestBefore(state.utime);
  in.grasp_candidates = FilterGrasps(grasp_candidates_.LatestBefore(state.utime), state);
  const behavior::sag::SagOutputs& out = sag_->Step(in, state.utime);
  // SAG_COMMAND last: the simulator steps once it has it; the request and the detector's
  // target must be on the bus first.
  if (out.has_grasp_request) grasp_request_.Publish(out.grasp_request);
  if (out.has_detector_target) detector_target_.Publish(out.detector_target);
  sag_command_.Publish(out.command);
  if (!out.transitions.empty() || state.utime - last_bt_status_utime_ >= 1'000'000) {
    PublishBtStatus(out, state.utime);
  }
  ++ticks_;
  stats_.Record(state.utime, timer.ElapsedUs());
  heartbeat_.Update(state.utime);
}

void SupervisorNode::AnswerDuringEstop(const robot_state_t& state) {
  idle_.utime = state.utime;
  ++idle_.sequence;
  idle_.arm_units = idle_.base_units = 0;
  sag_command_.Publish(idle_);
  ++ticks_;
  if (state.utime - last_bt_status_utime_ < 1'000'000 && bt_msg_.phase == "estop") return;
  last_bt_status_utime_ = state.utime;
  bt_msg_.utime = state.utime;
  bt_msg_.phase = "estop";
  bt_msg_.num_transitions = 0;
  bt_msg_.transitions.clear();
  bt_status_.Publish(bt_msg_);
}

int FilterGraspCandidates(const grasp_candidates_t& reply, const robot_state_t& state,
                          const GraspFilter& filter, grasp_candidates_t* out) {
  *out = reply;
  out->grasps.clear();
  std::string first_why;
  int refused = 0;
  for (const grasp_t& g : reply.grasps) {
    std::string why;
    if (filter(g, state, &why)) {
      out->grasps.push_back(g);
    } else {
      ++refused;
      if (first_why.empty()) first_why = why;
    }
  }
  out->num_grasps = static_cast<int32_t>(out->grasps.size());
  if (reply.success && out->grasps.empty()) {
    out->success = false;
    out->failure_reason = "no reachable candidate (" + std::to_string(refused) +
                          " refused; first: " + first_why + ")";
  }
  return refused;
}

const grasp_candidates_t* SupervisorNode::FilterGrasps(const grasp_candidates_t* reply,
                                                       const robot_state_t& state) {
  if (reply == nullptr || !grasp_filter_ || !reply->success) return reply;
  if (reply->request_id == filtered_request_id_ && reply->utime == filtered_utime_)
    return &filtered_;
  filtered_request_id_ = reply->request_id;
  filtered_utime_ = reply->utime;
  grasps_filtered_out_ += FilterGraspCandidates(*reply, state, grasp_filter_, &filtered_);
  return &filtered_;
}

void SupervisorNode::PublishBtStatus(const behavior::sag::SagOutputs& out, int64_t utime) {
  last_bt_status_utime_ = utime;
  bt_msg_.utime = utime;
  bt_msg_.tick = sag_->tree().tick_count();
  bt_msg_.phase = behavior::sag::ToString(out.phase);
  bt_msg_.root_status = static_cast<int8_t>(out.root_status);
  bt_msg_.num_transitions = static_cast<int32_t>(out.transitions.size());
  bt_msg_.transitions.resize(out.transitions.size());
  for (std::size_t i = 0; i < out.transitions.size(); ++i) {
    const behavior::Transition& t = out.transitions[i];
    bt_transition_t& m = bt_msg_.transitions[i];
    m.node_uid = t.uid;
    m.node_path = sag_->tree().node(t.uid).path();
    m.previous = static_cast<int8_t>(t.previous);
    m.current = static_cast<int8_t>(t.current);
  }
  bt_status_.Publish(bt_msg_);
}

}  // namespace quadsag::supervisor
