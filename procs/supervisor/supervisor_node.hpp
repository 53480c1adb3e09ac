#pragma once
// The supervisor process shell: decodes the inputs, calls SagSupervisor::Step at 50 Hz on the
// robot clock (ROBOT_STATE utime) and encodes SAG_COMMAND, GRASP_REQUEST, DETECTOR_TARGET,
// BT_STATUS and HEARTBEAT. E-stop engaged: the tree is not ticked; each tick answers with a
// SAG_COMMAND that runs no unit (lockstep goes on) and BT_STATUS says phase "estop". Released,
// the mission starts over from a fresh search (a new tree from the restart factory).
#include <functional>
#include <memory>
#include <string>

#include "quadsag/arm_status_t.hpp"
#include "quadsag/behavior/sag/sag_supervisor.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/detector_target_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::supervisor {

// Decides whether a grasp candidate can be executed from where the robot is (false with *why).
using GraspFilter =
    std::function<bool(const grasp_t& grasp, const robot_state_t& state, std::string* why)>;

// Copies `reply` into *out without the candidates `filter` refuses (order kept); an empty result
// is a failure naming the first refusal. Returns the number refused.
int FilterGraspCandidates(const grasp_candidates_t& reply, const robot_state_t& state,
                          const GraspFilter& filter, grasp_candidates_t* out);

class SupervisorNode {
 public:
  SupervisorNode(bus::Bus& bus, std::unique_ptr<behavior::sag::SagSupervisor> sag,
                 double rate_hz = 50.0);

  // Candidates the filter refuses are removed from each GRASP_CANDIDATES reply before the tree
  // sees it (order kept); a reply left empty becomes a failure naming the first refusal.
  void SetGraspFilter(GraspFilter filter) { grasp_filter_ = std::move(filter); }
  // Makes the supervisor a mission starts over with after an E-stop (without one, the tree
  // goes on where it stopped).
  using Factory = std::function<std::unique_ptr<behavior::sag::SagSupervisor>()>;
  void SetRestartFactory(Factory make) { restart_ = std::move(make); }
  int64_t restarts() const { return restarts_; }
  bool estop_engaged() const { return estop_.engaged(); }
  int64_t grasps_filtered_out() const { return grasps_filtered_out_; }

  int64_t ticks() const { return ticks_; }
  bool finished() const { return sag_->finished(); }
  const behavior::sag::SagSupervisor& sag() const { return *sag_; }

 private:
  void OnRobotState(const robot_state_t& state);
  void PublishBtStatus(const behavior::sag::SagOutputs& out, int64_t utime);
  void AnswerDuringEstop(const robot_state_t& state);

  bus::Bus& bus_;
  std::unique_ptr<behavior::sag::SagSupervisor> sag_;
  bus::RobotClockScheduler scheduler_;
  bus::LoopStats stats_;
  bus::Subscriber<arm_status_t> arm_status_;
  bus::Subscriber<detections_t> detections_;
  bus::Subscriber<grasp_candidates_t> grasp_candidates_;
  bus::Publisher<sag_command_t> sag_command_;
  bus::Publisher<grasp_request_t> grasp_request_;
  bus::Publisher<detector_target_t> detector_target_;
  bus::Publisher<bt_status_t> bt_status_;
  bus::HeartbeatPublisher heartbeat_;
  bus::Estop estop_;
  bus::Subscriber<robot_state_t> robot_state_;  // last: its callback uses everything above
  const grasp_candidates_t* FilterGrasps(const grasp_candidates_t* reply,
                                         const robot_state_t& state);
  GraspFilter grasp_filter_;
  grasp_candidates_t filtered_{};
  int64_t filtered_request_id_ = -1;
  int64_t filtered_utime_ = -1;
  int64_t grasps_filtered_out_ = 0;
  bt_status_t bt_msg_{};
  Factory restart_;
  int64_t restarts_ = 0;
  sag_command_t idle_{};  // answers during an E-stop: no unit
  int64_t ticks_ = 0;
  int64_t last_bt_status_utime_ = 0;
};

}  // namespace quadsag::supervisor
