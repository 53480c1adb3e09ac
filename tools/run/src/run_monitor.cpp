#include "run_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/bt_transition_t.hpp"

namespace quadsag::run {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", t);
  return buf;
}

std::string Meters(double m) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f m", m);
  return buf;
}

}  // namespace

const char* ResultName(Result r) {
  switch (r) {
    case Result::kNone:
      return "running";
    case Result::kGrasped:
      return "grasped";
    case Result::kNotFound:
      return "not_found";
    case Result::kLost:
      return "lost";
    case Result::kApproachFailed:
      return "approach_failed";
    case Result::kGraspFailed:
      return "grasp_failed";
    case Result::kFell:
      return "fell";
    case Result::kTimeout:
      return "timeout";
    case Result::kDone:
      return "done";
    case Result::kError:
      return "error";
  }
  return "error";
}

void RunMonitor::Finish(Result r, const std::string& reason) {
  if (finished()) return;
  out_.result = r;
  out_.reason = reason;
}

void RunMonitor::Fail(const std::string& reason) {
  Finish(Result::kError, reason);
}

void RunMonitor::OnSimTruth(const sim_truth_t& msg) {
  if (finished()) return;
  const double t = 1e-6 * static_cast<double>(msg.utime);
  has_truth_ = true;
  out_.sim_time = t;
  if (msg.target_lift > out_.max_lift) out_.max_lift = msg.target_lift;
  // Which other object ends up in the gripper: a distractor grasped instead of the target.
  if (start_z_.size() != msg.objects.size()) {
    start_z_.clear();
    for (const auto& o : msg.objects) start_z_.push_back(o.p_W[2]);
  }
  target_p_.reset();
  for (std::size_t i = 0; i < msg.objects.size(); ++i) {
    const auto& o = msg.objects[i];
    if (o.name == msg.target_name && !target_p_) target_p_ = {o.p_W[0], o.p_W[1], o.p_W[2]};
    if (o.name != msg.target_name && o.gripper_contacts >= 2 &&
        o.p_W[2] - start_z_[i] >= config_.lift_height)
      out_.held_instead = o.name;
  }
  // A reach that began before any SIM_TRUTH showed the target starts from this one.
  if (reach_armed_ && !reach_p_) reach_p_ = target_p_;

  if (msg.robot_fallen && (estop_engaged_ || (estop_release_t_ &&
                                                 t < *estop_release_t_ + config_.estop_stand_grace))) {
    const double x = msg.quat_WB[1], y = msg.quat_WB[2];
    const double tilt = std::acos(std::clamp(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0));
    if (tilt <= config_.estop_sit_tilt) return;  // sitting out the E-stop, or standing up
  }
  if (msg.robot_fallen) {
    Finish(Result::kFell, "the robot fell at " + Seconds(t) + " (phase " +
                              (out_.last_phase.empty() ? "none" : out_.last_phase) + ")");
    return;
  }
  // Held means both fingers touch it (object_held); lifted is judged here against the
  // scenario's height, so the rule does not depend on the simulator's own flag.
  const bool lifted_and_held = msg.object_held && msg.target_lift >= config_.lift_height - 1e-9;
  if (lifted_and_held) {
    if (!hold_start_) hold_start_ = t;
    if (t - *hold_start_ >= config_.hold_time - 1e-9) {
      out_.t_grasped = *hold_start_;
      Finish(Result::kGrasped, "target lifted >= " + Meters(config_.lift_height) + " and held " +
                                   Seconds(t - *hold_start_) + " from " + Seconds(*hold_start_));
      return;
    }
    return;  // a grasp in progress outranks a pending failure and the duration
  }
  hold_start_.reset();
  if (pending_failure_) {
    Finish(*pending_failure_, pending_reason_);
    return;
  }
  if (tree_success_ && t > *tree_success_ + config_.hold_time + config_.confirm_grace) {
    Finish(Result::kGraspFailed,
           "the supervisor reported success at " + Seconds(*tree_success_) +
               " but SIM_TRUTH shows no lifted and held target (max lift " + Meters(out_.max_lift) +
               ")" +
               (out_.held_instead.empty() ? "" : "; it holds '" + out_.held_instead + "' instead"));
    return;
  }
  if (t >= config_.duration) {
    Finish(Result::kTimeout, "the scenario's " + Seconds(config_.duration) +
                                 " of sim time ran out in phase " +
                                 (out_.last_phase.empty() ? "none" : out_.last_phase) +
                                 " (max lift " + Meters(out_.max_lift) + ")");
  }
}

void RunMonitor::OnEstop(const estop_t& msg) {
  if (msg.command == estop_t::ENGAGE) {
    estop_engaged_ = true;
  } else if (msg.command == estop_t::RELEASED && estop_engaged_) {
    estop_engaged_ = false;
    estop_release_t_ = out_.sim_time;
  }
}

void RunMonitor::OnBtStatus(const bt_status_t& msg) {
  if (finished()) return;
  const double t = 1e-6 * static_cast<double>(msg.utime);
  has_bt_ = true;
  const std::string& phase = msg.phase;
  if (phase == "search" || phase == "approach" || phase == "grasp") {
    // Back to search after approach or grasp: the tree's next attempt (re-acquisition).
    if (phase == "search" && (attempt_phase_ == "approach" || attempt_phase_ == "grasp")) {
      attempt_lost_ = false;
      ++attempts_;
    }
    if (attempts_ == 0 && attempt_phase_.empty()) attempts_ = 1;
    attempt_phase_ = phase;
    out_.last_phase = phase;
    if (phase == "approach" && !out_.t_found) out_.t_found = t;
    if (phase == "grasp" && !out_.t_approached) out_.t_approached = t;
  }
  for (const bt_transition_t& tr : msg.transitions) {
    if (EndsWith(tr.node_path, "/Align") && tr.current == bt_transition_t::SUCCESS &&
        !out_.t_aligned)
      out_.t_aligned = t;
    if (EndsWith(tr.node_path, "/TargetTracked") && tr.current == bt_transition_t::FAILURE)
      attempt_lost_ = true;
  }
  const bool failed = msg.root_status == bt_transition_t::FAILURE || phase == "failed";
  const bool succeeded = msg.root_status == bt_transition_t::SUCCESS || phase == "done";
  if (failed && !pending_failure_) {
    ClassifyFailure(t);
    // With no grasp in progress the next SIM_TRUTH ends the run; a hold in progress may still
    // turn it into a grasp.
  } else if (succeeded && !tree_success_) {
    tree_success_ = t;
    if (!config_.expect_grasp) Finish(Result::kDone, "the mission tree succeeded at " + Seconds(t));
  }
}

void RunMonitor::OnSagCommand(const sag_command_t& msg) {
  if (finished()) return;
  const bool grasp_pose = (msg.arm_units & sag_command_t::ARM_GRASP_POSE) != 0;
  const bool reach = grasp_pose && msg.gripper_mode == arm_command_t::GRIPPER_OPEN;
  const bool close = grasp_pose && msg.gripper_mode == arm_command_t::GRIPPER_CLOSE;
  if (reach && !was_reach_) {
    reach_armed_ = true;
    reach_p_ = target_p_;  // none yet: the next SIM_TRUTH that shows the target
  }
  if (close && !was_close_ && reach_armed_) {
    if (reach_p_ && target_p_) {
      const auto& a = *reach_p_;
      const auto& b = *target_p_;
      const double moved = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                     (b[2] - a[2]) * (b[2] - a[2]));
      ++out_.closes;
      if (moved > kDisplacedDistance) ++out_.displaced_closes;
    }
    reach_armed_ = false;
    reach_p_.reset();
  }
  was_reach_ = reach;
  was_close_ = close;
}

void RunMonitor::ClassifyFailure(double t) {
  const std::string at = " (tree failed at " + Seconds(t) + ", attempt " +
                         std::to_string(attempts_ < 1 ? 1 : attempts_) + ")";
  if (!out_.t_found) {
    pending_failure_ = Result::kNotFound;
    pending_reason_ = "the search ended without finding the target" + at;
  } else if (attempt_phase_ == "search") {
    pending_failure_ = Result::kLost;
    pending_reason_ = "the target was found, lost, and not found again" + at;
  } else if (attempt_lost_) {
    pending_failure_ = Result::kLost;
    pending_reason_ = "the target was lost during the " + attempt_phase_ + " phase" + at;
  } else if (attempt_phase_ == "approach") {
    pending_failure_ = Result::kApproachFailed;
    pending_reason_ = "the approach failed with the target in view" + at;
  } else {
    pending_failure_ = Result::kGraspFailed;
    pending_reason_ = "every grasp candidate failed (max lift " + Meters(out_.max_lift) + ")" + at;
  }
}

}  // namespace quadsag::run
