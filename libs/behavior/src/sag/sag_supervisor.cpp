#include "quadsag/behavior/sag/sag_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/base_command_t.hpp"

namespace quadsag::behavior {

namespace {
constexpr EnumName<sag::Side> kSideNames[] = {{"left", sag::Side::kLeft},
                                              {"right", sag::Side::kRight}};
constexpr EnumName<sag::Phase> kPhaseNames[] = {{"search", sag::Phase::kSearch},
                                                {"approach", sag::Phase::kApproach},
                                                {"grasp", sag::Phase::kGrasp},
                                                {"done", sag::Phase::kDone},
                                                {"failed", sag::Phase::kFailed}};
}  // namespace

bool Convert<sag::Side>::FromString(std::string_view text, sag::Side* out, std::string* error) {
  return EnumFromString(kSideNames, kName, text, out, error);
}
bool Convert<sag::Phase>::FromString(std::string_view text, sag::Phase* out, std::string* error) {
  return EnumFromString(kPhaseNames, kName, text, out, error);
}

namespace sag {

const char* ToString(Phase p) {
  for (const auto& e : kPhaseNames)
    if (e.value == p) return e.name;
  return "?";
}

bool SagOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (target_class.empty()) return fail("target_class must not be empty");
  if (target_class.size() > kBlackboardStringCapacity ||
      grasp_class.size() > kBlackboardStringCapacity) {
    return fail("class names longer than " + std::to_string(kBlackboardStringCapacity));
  }
  if (detection_max_age_s > object_lost_timeout_s) {
    return fail("detection_max_age_s must not exceed object_lost_timeout_s");
  }
  if (max_grasp_attempts > max_grasps) return fail("max_grasp_attempts exceeds max_grasps");
  // Bounds hold for YAML; options built in code are checked here.
  if (!(target_moved_tolerance > 0.0) || !std::isfinite(target_moved_tolerance)) {
    return fail("target_moved_tolerance must be a positive distance");
  }
  if (!(reobserve_timeout_s > 0.0) || !std::isfinite(reobserve_timeout_s)) {
    return fail("reobserve_timeout_s must be positive");
  }
  if (!(hold_verify_s >= 0.0) || !std::isfinite(hold_verify_s)) {
    return fail("hold_verify_s must not be negative");
  }
  if (!(close_view_max_shift >= 0.0) || !std::isfinite(close_view_max_shift)) {
    return fail("close_view_max_shift must not be negative");
  }
  // A camera frame must be able to arrive within the wait.
  if (reobserve_timeout_s < detection_max_age_s) {
    return fail("reobserve_timeout_s must not be shorter than detection_max_age_s");
  }
  return true;
}

std::unique_ptr<SagSupervisor> SagSupervisor::CreateFromFile(const SagOptions& options,
                                                             const std::string& path,
                                                             std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open file";
    return nullptr;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return CreateFromText(options, text.str(), path, error);
}

std::unique_ptr<SagSupervisor> SagSupervisor::CreateFromText(const SagOptions& options,
                                                             std::string_view xml,
                                                             const std::string& source,
                                                             std::string* error) {
  std::unique_ptr<SagSupervisor> s(new SagSupervisor());
  if (!s->Init(options, xml, source, error)) return nullptr;
  return s;
}

bool SagSupervisor::Init(const SagOptions& options, std::string_view xml, const std::string& source,
                         std::string* error) {
  std::string why;
  if (!options.IsValid(&why)) {
    if (error) *error = "SagOptions: " + why;
    return false;
  }
  context_.options = options;
  context_.out = &out_;
  context_.detector_class.reserve(kBlackboardStringCapacity);
  out_.grasp_request.target_class.reserve(kBlackboardStringCapacity);
  out_.detector_target.class_name.reserve(kBlackboardStringCapacity);
  RegisterSagNodes(&factory_, &context_);
  if (!factory_.LoadFromText(xml, source, &tree_, error)) return false;

  // Options go onto the blackboard entries the tree uses; an entry of another type is an error.
  Blackboard& bb = tree_.blackboard();
  const std::string grasp_class =
      options.grasp_class.empty() ? options.target_class : options.grasp_class;
  auto ms = [](double s) { return static_cast<int>(std::lround(s * 1000.0)); };
  bool ok = true;
  std::string bad;
  auto set_int = [&](const char* key, int v) {
    if (bb.Find(key) && !bb.Set<int>(key, v)) ok = false, bad = key;
  };
  auto set_double = [&](const char* key, double v) {
    if (bb.Find(key) && !bb.Set<double>(key, v)) ok = false, bad = key;
  };
  auto set_string = [&](const char* key, const std::string& v) {
    if (bb.Find(key) && !bb.SetString(key, v)) ok = false, bad = key;
  };
  set_string("target_class", options.target_class);
  set_string("grasp_class", grasp_class);
  set_int("detect_max_age_msec", ms(options.detection_max_age_s));
  set_int("lost_timeout_msec", ms(options.object_lost_timeout_s));
  set_int("grasp_timeout_msec", ms(options.grasp_reply_timeout_s));
  set_int("max_grasps", options.max_grasps);
  set_int("max_grasp_attempts", options.max_grasp_attempts);
  set_int("max_search_rotations", options.max_search_rotations);
  set_int("max_reacquisitions", options.max_reacquisitions);
  set_double("ee_object_distance", options.ee_object_distance);
  set_double("yaw_tolerance", options.yaw_tolerance);
  set_double("target_tolerance", options.target_moved_tolerance);
  set_int("moved_persist_msec", ms(options.target_moved_persist_s));
  set_double("moved_cut_margin", options.target_moved_cut_margin);
  set_int("reobserve_timeout_msec", ms(options.reobserve_timeout_s));
  set_int("hold_verify_msec", ms(options.hold_verify_s));
  set_double("close_view_shift", options.close_view_max_shift);
  set_double("still_tolerance", options.still_tolerance);
  set_int("still_msec", ms(options.still_window_s));
  set_int("still_timeout_msec", ms(options.still_timeout_s));
  set_double("still_max_offset", options.still_max_offset);
  auto set_bool = [&](const char* key, bool v) {
    if (bb.Find(key) && !bb.Set<bool>(key, v)) ok = false, bad = key;
  };
  set_bool("reach_correction", options.reach_correction);
  set_double("reach_max_shift", options.reach_max_shift);
  set_double("reach_tip_drop", options.reach_tip_drop);
  set_int("reach_track_sightings", options.reach_track_sightings);
  set_int("reach_stall_msec", ms(options.reach_stall_s));
  set_double("reach_from_pregrasp", options.reach_track_from_pregrasp);
  if (!ok) {
    if (error)
      *error = source + ": blackboard entry '" + bad + "' has the wrong type for its option";
    return false;
  }
  return true;
}

namespace {
// The target's detection box at least kBorderPx from every image edge.
bool BoxClearOfBorder(const detections_t& d) {
  constexpr double kBorderPx = 2.0;
  if (d.target_index < 0 || d.target_index >= d.num_detections ||
      d.target_index >= static_cast<int>(d.detections.size()) || d.image_width <= 0 ||
      d.image_height <= 0)
    return false;
  const double* b = d.detections[static_cast<std::size_t>(d.target_index)].box;
  return b[0] >= kBorderPx && b[1] >= kBorderPx && b[2] <= d.image_width - 1 - kBorderPx &&
         b[3] <= d.image_height - 1 - kBorderPx;
}
}  // namespace

void SagSupervisor::Absorb(const SagInputs& in) {
  SagContext& c = context_;
  if (in.arm_status) {
    c.arm_status = *in.arm_status;  // fixed-size message: a plain copy
    c.has_arm_status = true;
  }
  if (in.detections && in.detections->utime != c.last_detection_utime) {
    const detections_t& d = *in.detections;
    c.last_detection_utime = d.utime;
    if (!c.detector_class.empty() && d.target_class == c.detector_class) {
      c.last_class_confirmed_us = c.now_us;
      if (d.has_target && d.frames_since_seen == 0) {
        c.last_seen_us = d.utime;
        if (d.target_3d_valid && std::isfinite(d.p_W_target[0]) && std::isfinite(d.p_W_target[1]) &&
            std::isfinite(d.p_W_target[2])) {
          for (int i = 0; i < 3; ++i) c.p_W_target[static_cast<std::size_t>(i)] = d.p_W_target[i];
          c.has_target_3d = true;
          c.target_3d_us = d.utime;
          c.target_3d_whole = BoxClearOfBorder(d);
        }
        // Side in the base frame when 3D is known (y > 0 is left); else from the image
        // (x > 0 is right of centre, camera assumed level).
        bool from_3d = false;
        if (d.target_3d_valid && in.robot_state) {
          const robot_state_t& rs = *in.robot_state;
          const double w = rs.quat_WB[0], x = rs.quat_WB[1], y = rs.quat_WB[2], z = rs.quat_WB[3];
          const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
          const double dx = d.p_W_target[0] - rs.p_WB[0];
          const double dy = d.p_W_target[1] - rs.p_WB[1];
          const double y_B = -std::sin(yaw) * dx + std::cos(yaw) * dy;
          c.last_seen_side = y_B >= 0.0 ? Side::kLeft : Side::kRight;
          from_3d = true;
        }
        if (!from_3d) {
          c.last_seen_side = d.target_center_norm[0] > 0.0 ? Side::kRight : Side::kLeft;
        }
      }
    }
  }
  if (in.grasp_candidates && c.pending_request_id != 0 && !c.reply_received &&
      in.grasp_candidates->request_id == c.pending_request_id &&
      in.grasp_candidates->utime == c.pending_request_utime) {
    const grasp_candidates_t& g = *in.grasp_candidates;
    const int n =
        std::clamp(std::min<int>(g.num_grasps, static_cast<int>(g.grasps.size())), 0, kMaxGrasps);
    for (int i = 0; i < n; ++i)
      c.reply_grasps[static_cast<std::size_t>(i)] = g.grasps[static_cast<std::size_t>(i)];
    c.num_reply_grasps = n;
    c.reply_received = true;
    c.reply_success = g.success && n > 0;
  }
}

void SagSupervisor::BeginCommand(int64_t utime) {
  sag_command_t& cmd = out_.command;
  cmd.utime = utime;
  cmd.sequence = ++sequence_;
  cmd.arm_units = 0;
  cmd.base_units = 0;
  cmd.gait = base_command_t::GAIT_STAND;
  cmd.side = static_cast<int8_t>(context_.last_seen_side);
  cmd.ee_object_distance = context_.options.ee_object_distance;
  cmd.has_grasp = false;
  cmd.grasp = grasp_t{};
  cmd.gripper_mode = arm_command_t::GRIPPER_HOLD;
  cmd.gripper_force = context_.options.gripper_force;
  out_.has_grasp_request = false;
  out_.has_detector_target = false;
}

const SagOutputs& SagSupervisor::Step(const SagInputs& inputs, int64_t utime) {
  context_.now_us = utime;
  Absorb(inputs);
  BeginCommand(utime);
  const bool was_finished = finished_;
  if (!finished_) {
    out_.root_status = tree_.Tick(utime);
    out_.transitions = tree_.transitions();
    if (IsCompleted(out_.root_status)) finished_ = true;
  } else {
    out_.transitions = {};
  }
  if (finished_ && !was_finished && out_.root_status == NodeStatus::kSuccess) {
    // The tree ended holding an object up (the grasp pose with the gripper closed): keep that
    // pose and the trunk's stance. Standing up and levelling the trunk under a joint hold
    // raises the hand by some 30 cm at once, and a ball slips out.
    const sag_command_t& last = last_command_;
    holding_pose_ = (last.arm_units & sag_command_t::ARM_GRASP_POSE) != 0 && last.has_grasp &&
                    last.gripper_mode == arm_command_t::GRIPPER_CLOSE;
  }
  if (finished_ && holding_pose_) {
    sag_command_t& cmd = out_.command;
    cmd.arm_units = last_command_.arm_units;
    cmd.base_units = last_command_.base_units;
    cmd.gait = base_command_t::GAIT_STAND;
    cmd.has_grasp = true;
    cmd.grasp = last_command_.grasp;
  }
  // No running base unit: hold the base where it is.
  if (out_.command.base_units == 0) out_.command.base_units = sag_command_t::BASE_MAINTAIN_POSE;
  if (finished_) {
    out_.phase = out_.root_status == NodeStatus::kSuccess ? Phase::kDone : Phase::kFailed;
    // Keep holding an object after success.
    if (out_.phase == Phase::kDone) out_.command.gripper_mode = arm_command_t::GRIPPER_CLOSE;
  } else {
    out_.phase = context_.phase;
    last_command_ = out_.command;  // fixed-size message: a plain copy
  }
  return out_;
}

}  // namespace sag
}  // namespace quadsag::behavior
