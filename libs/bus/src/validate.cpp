#include "quadsag/bus/validate.hpp"

#include <cmath>
#include <cstdint>
#include <string_view>

#include "quadsag/bus/image_headers.hpp"

namespace quadsag::bus {
namespace {

// Checks in order and remembers the first failure. Building the message string only happens on
// failure, so validating a good message does not allocate.
class Check {
 public:
  Check(const char* type, std::string* why) : type_(type), why_(why) {}

  bool ok() const { return ok_; }

  Check& Finite(const char* field, const double* v, int n) {
    for (int i = 0; ok_ && i < n; ++i)
      if (!std::isfinite(v[i])) Fail(field, i, "is not finite");
    return *this;
  }
  Check& Finite(const char* field, double v) {
    if (ok_ && !std::isfinite(v)) Fail(field, -1, "is not finite");
    return *this;
  }
  Check& NonNegative(const char* field, const double* v, int n) {
    Finite(field, v, n);
    for (int i = 0; ok_ && i < n; ++i)
      if (v[i] < 0) Fail(field, i, "is negative");
    return *this;
  }
  Check& Range(const char* field, double v, double lo, double hi) {
    Finite(field, v);
    if (ok_ && (v < lo || v > hi))
      Fail(field, -1, "= " + Num(v) + " is outside [" + Num(lo) + ", " + Num(hi) + "]");
    return *this;
  }
  Check& AbsMax(const char* field, const double* v, int n, double max) {
    Finite(field, v, n);
    for (int i = 0; ok_ && i < n; ++i)
      if (std::abs(v[i]) > max) Fail(field, i, "= " + Num(v[i]) + " exceeds " + Num(max));
    return *this;
  }
  Check& UnitQuaternion(const char* field, const double* q) {
    Finite(field, q, 4);
    if (!ok_) return *this;
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(n - 1.0) > kUnitQuaternionTolerance)
      Fail(field, -1, "is not a unit quaternion (norm " + Num(n) + ")");
    return *this;
  }
  Check& Enum(const char* field, int v, int lo, int hi) {
    if (ok_ && (v < lo || v > hi))
      Fail(field, -1, "= " + std::to_string(v) + " is not a known value");
    return *this;
  }
  template <class Vec>
  Check& Size(const char* field, int64_t declared, const Vec& v, int64_t max) {
    if (ok_ && (declared < 0 || static_cast<std::size_t>(declared) != v.size()))
      Fail(field, -1,
           "= " + std::to_string(declared) + " but the array holds " + std::to_string(v.size()));
    if (ok_ && declared > max)
      Fail(field, -1,
           "= " + std::to_string(declared) + " exceeds the limit " + std::to_string(max));
    return *this;
  }
  Check& Text(const char* field, const std::string& text) {
    if (ok_ && text.size() > static_cast<std::size_t>(kMaxStringBytes))
      Fail(field, -1,
           "is " + std::to_string(text.size()) + " bytes long, over the limit " +
               std::to_string(kMaxStringBytes));
    return *this;
  }
  Check& True(bool condition, const char* field, std::string_view what) {
    if (ok_ && !condition) Fail(field, -1, std::string(what));
    return *this;
  }

 private:
  static std::string Num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  void Fail(const char* field, int index, const std::string& what) {
    ok_ = false;
    if (why_ == nullptr) return;
    *why_ = std::string(type_) + "." + field;
    if (index >= 0) *why_ += "[" + std::to_string(index) + "]";
    *why_ += " " + what;
  }
  const char* type_;
  std::string* why_;
  bool ok_ = true;
};

bool ValidIntrinsics(Check& c, const char* field, const camera_intrinsics_t& k) {
  c.True(k.width > 0 && k.width <= kMaxImageSide && k.height > 0 && k.height <= kMaxImageSide,
         field, "has an image size outside 1..4096");
  c.Finite(field, k.fx).Finite(field, k.fy).Finite(field, k.cx).Finite(field, k.cy);
  c.True(k.fx > 0 && k.fy > 0, field, "has a non-positive focal length");
  return c.ok();
}

bool ValidGrasp(Check& c, const grasp_t& g) {
  return c.AbsMax("grasps.p_W_tcp", g.p_W_tcp, 3, kMaxWorldCoordinate)
      .UnitQuaternion("grasps.quat_WG", g.quat_WG)
      .AbsMax("grasps.p_W_pregrasp", g.p_W_pregrasp, 3, kMaxWorldCoordinate)
      .Range("grasps.width", g.width, 0.0, 1.0)
      .Finite("grasps.score", g.score)
      .ok();
}

}  // namespace

bool Validate(const robot_state_t& m, std::string* why) {
  Check c("robot_state_t", why);
  c.AbsMax("p_WB", m.p_WB, 3, kMaxWorldCoordinate).UnitQuaternion("quat_WB", m.quat_WB);
  c.Finite("v_WB_W", m.v_WB_W, 3).Finite("w_WB_B", m.w_WB_B, 3);
  c.Finite("imu_accel_B", m.imu_accel_B, 3).Finite("imu_gyro_B", m.imu_gyro_B, 3);
  c.Finite("leg_q", m.leg_q, 12).Finite("leg_qd", m.leg_qd, 12).Finite("leg_tau", m.leg_tau, 12);
  c.NonNegative("foot_force", m.foot_force, 4);
  c.Finite("arm_q", m.arm_q, 7).Finite("arm_qd", m.arm_qd, 7).Finite("arm_tau", m.arm_tau, 7);
  c.Range("gripper_opening", m.gripper_opening, -0.01, 0.2)
      .Finite("gripper_force", m.gripper_force);
  c.Enum("leg_mode", m.leg_mode, 0, 2).Enum("arm_mode", m.arm_mode, 0, 2);
  return c.ok();
}

bool StateContinues(const robot_state_t& prev, const robot_state_t& next, std::string* why) {
  const double dt = 1e-6 * static_cast<double>(next.utime - prev.utime);
  if (!(dt > 0) || dt > 0.5) return true;
  const auto fail = [&](const char* what, double moved, double limit) {
    if (why != nullptr)
      *why = std::string("robot_state_t: ") + what + " moved " + std::to_string(moved) + " in " +
             std::to_string(dt * 1e3) + " ms (at most " + std::to_string(limit) +
             "): not continuous with the state before";
    return false;
  };
  const double dp = std::sqrt(std::pow(next.p_WB[0] - prev.p_WB[0], 2) +
                              std::pow(next.p_WB[1] - prev.p_WB[1], 2) +
                              std::pow(next.p_WB[2] - prev.p_WB[2], 2));
  if (const double limit = 5.0 * dt + 0.02; dp > limit) return fail("p_WB", dp, limit);
  double dot = 0;
  for (int i = 0; i < 4; ++i) dot += prev.quat_WB[i] * next.quat_WB[i];
  const double turned = 2.0 * std::acos(std::min(1.0, std::abs(dot)));
  if (const double limit = 20.0 * dt + 0.05; turned > limit) return fail("quat_WB", turned, limit);
  for (int i = 0; i < 12; ++i) {
    const double d = std::abs(next.leg_q[i] - prev.leg_q[i]);
    if (const double limit = 40.0 * dt + 0.05; d > limit) return fail("leg_q", d, limit);
  }
  for (int i = 0; i < 7; ++i) {
    const double d = std::abs(std::remainder(next.arm_q[i] - prev.arm_q[i], 2.0 * M_PI));
    if (const double limit = 20.0 * dt + 0.05; d > limit) return fail("arm_q", d, limit);
  }
  return true;
}

bool Validate(const leg_command_t& m, std::string* why) {
  Check c("leg_command_t", why);
  c.AbsMax("tau_ff", m.tau_ff, 12, kMaxFeedforwardTorque)
      .AbsMax("q_des", m.q_des, 12, kMaxJointTarget);
  c.AbsMax("qd_des", m.qd_des, 12, kMaxJointRate);
  c.NonNegative("kp", m.kp, 12).AbsMax("kp", m.kp, 12, kMaxJointKp);
  c.NonNegative("kd", m.kd, 12).AbsMax("kd", m.kd, 12, kMaxJointKd);
  return c.ok();
}

bool Validate(const arm_command_t& m, std::string* why) {
  Check c("arm_command_t", why);
  c.AbsMax("tau_ff", m.tau_ff, 7, kMaxFeedforwardTorque)
      .AbsMax("q_des", m.q_des, 7, kMaxJointTarget);
  c.AbsMax("qd_des", m.qd_des, 7, kMaxJointRate);
  c.NonNegative("kp", m.kp, 7).AbsMax("kp", m.kp, 7, kMaxJointKp);
  c.NonNegative("kd", m.kd, 7).AbsMax("kd", m.kd, 7, kMaxJointKd);
  c.Enum("gripper_mode", m.gripper_mode, 0, 3);
  c.Range("gripper_opening", m.gripper_opening, 0.0, 0.2);
  c.Range("gripper_force", m.gripper_force, 0.0, kMaxGripperForce);
  return c.ok();
}

bool Validate(const base_command_t& m, std::string* why) {
  Check c("base_command_t", why);
  c.Enum("gait", m.gait, 0, 2);
  c.AbsMax("v_B", m.v_B, 3, kMaxBaseSpeed).AbsMax("w_B", m.w_B, 3, kMaxBaseYawRate);
  c.Range("body_height", m.body_height, -1.0, 1.5);
  c.Range("roll", m.roll, -kMaxBodyAngle, kMaxBodyAngle);
  c.Range("pitch", m.pitch, -kMaxBodyAngle, kMaxBodyAngle);
  return c.ok();
}

bool Validate(const camera_frame_t& m, std::string* why) {
  Check c("camera_frame_t", why);
  ValidIntrinsics(c, "color_intrinsics", m.color_intrinsics);
  ValidIntrinsics(c, "depth_intrinsics", m.depth_intrinsics);
  c.Enum("color_encoding", m.color_encoding, 0, camera_frame_t::COLOR_JPEG)
      .Enum("depth_encoding", m.depth_encoding, 0, camera_frame_t::DEPTH_PNG_U16_MM);
  c.Size("color_size", m.color_size, m.color, int64_t{kMaxImageSide} * kMaxImageSide * 3);
  c.Size("depth_size", m.depth_size, m.depth, int64_t{kMaxImageSide} * kMaxImageSide * 2);
  if (!c.ok()) return false;
  const camera_intrinsics_t& kc = m.color_intrinsics;
  const camera_intrinsics_t& kd = m.depth_intrinsics;
  if (m.color_encoding == camera_frame_t::COLOR_JPEG) {
    // The header's size and components against the intrinsics; the pixels are the decoder's.
    ImageHeader h;
    std::string bad;
    c.True(ReadJpegHeader(m.color.data(), m.color.size(), &h, &bad), "color", bad);
    c.True(h.width == kc.width && h.height == kc.height && h.channels == 3 && h.bit_depth == 8,
           "color", "JPEG is not an 8-bit 3-component image of color_intrinsics' size");
  } else {
    c.True(m.color_size == int64_t{kc.width} * kc.height * 3, "color_size",
           "does not match width * height * 3 of color_intrinsics");
  }
  if (m.depth_encoding == camera_frame_t::DEPTH_PNG_U16_MM) {
    ImageHeader h;
    std::string bad;
    c.True(ReadPngHeader(m.depth.data(), m.depth.size(), &h, &bad), "depth", bad);
    c.True(h.width == kd.width && h.height == kd.height && h.channels == 1 && h.bit_depth == 16,
           "depth", "PNG is not a 16-bit grey image of depth_intrinsics' size");
  } else {
    c.True(m.depth_size == int64_t{kd.width} * kd.height * 2, "depth_size",
           "does not match width * height * 2 of depth_intrinsics");
  }
  c.Finite("depth_min", m.depth_min).Finite("depth_max", m.depth_max);
  c.True(m.depth_min >= 0 && m.depth_min < m.depth_max, "depth_min", "must be in [0, depth_max)");
  c.Finite("p_BC", m.p_BC, 3).UnitQuaternion("quat_BC", m.quat_BC);
  c.Finite("p_WC", m.p_WC, 3).UnitQuaternion("quat_WC", m.quat_WC);
  return c.ok();
}

bool Validate(const detections_t& m, std::string* why) {
  Check c("detections_t", why);
  c.Size("num_detections", m.num_detections, m.detections, kMaxDetections);
  c.Text("target_class", m.target_class);
  c.True(m.image_width >= 0 && m.image_width <= kMaxImageSide && m.image_height >= 0 &&
             m.image_height <= kMaxImageSide,
         "image_width", "has an image size outside 0..4096");
  for (const auto& d : m.detections) {
    if (!c.ok()) break;
    c.Finite("detections.box", d.box, 4).Finite("detections.center_px", d.center_px, 2);
    c.Range("detections.confidence", d.confidence, 0.0, 1.0)
        .Text("detections.class_name", d.class_name);
    c.True(d.box[0] <= d.box[2] && d.box[1] <= d.box[3], "detections.box",
           "has x_min > x_max or y_min > y_max");
  }
  if (m.has_target)
    c.True(m.target_index >= 0 && m.target_index < m.num_detections, "target_index",
           "is not an index into detections");
  c.Finite("target_center_norm", m.target_center_norm, 2).Finite("target_depth", m.target_depth);
  c.Finite("p_C_target", m.p_C_target, 3).Finite("p_W_target", m.p_W_target, 3);
  c.Finite("processing_time_ms", m.processing_time_ms);
  return c.ok();
}

bool Validate(const detector_target_t& m, std::string* why) {
  Check c("detector_target_t", why);
  c.True(!m.class_name.empty(), "class_name", "is empty").Text("class_name", m.class_name);
  return c.ok();
}

bool Validate(const grasp_request_t& m, std::string* why) {
  Check c("grasp_request_t", why);
  c.True(m.request_id >= 0, "request_id", "is negative").Text("target_class", m.target_class);
  c.True(m.max_grasps >= 0 && m.max_grasps <= 1000, "max_grasps", "is outside 0..1000");
  c.Finite("box", m.box, 4);
  if (m.use_box)
    c.True(m.box[0] < m.box[2] && m.box[1] < m.box[3], "box", "is empty");
  else
    c.True(!m.target_class.empty(), "target_class", "is empty and use_box is false");
  return c.ok();
}

bool Validate(const grasp_candidates_t& m, std::string* why) {
  Check c("grasp_candidates_t", why);
  c.Size("num_grasps", m.num_grasps, m.grasps, kMaxGrasps).Text("failure_reason", m.failure_reason);
  for (const auto& g : m.grasps)
    if (!ValidGrasp(c, g)) break;
  c.True(m.success || !m.failure_reason.empty(), "failure_reason",
         "is empty although success is false");
  c.Finite("compute_time_ms", m.compute_time_ms);
  return c.ok();
}

bool Validate(const sag_command_t& m, std::string* why) {
  Check c("sag_command_t", why);
  c.True(m.arm_units >= 0 && m.arm_units < 512, "arm_units", "has unknown bits");  // to LOOK_NEAR
  c.True(m.base_units >= 0 && m.base_units < 64, "base_units", "has unknown bits");
  c.Enum("gait", m.gait, 0, 2).Enum("side", m.side, -1, 1);
  c.Range("ee_object_distance", m.ee_object_distance, 0.0, 5.0);
  if (m.has_grasp) ValidGrasp(c, m.grasp);
  c.Enum("gripper_mode", m.gripper_mode, 0, 3);
  c.Range("gripper_force", m.gripper_force, 0.0, kMaxGripperForce);
  return c.ok();
}

bool Validate(const arm_status_t& m, std::string* why) {
  Check c("arm_status_t", why);
  c.Finite("p_B_wrist", m.p_B_wrist, 3).Finite("p_B_ee", m.p_B_ee, 3);
  c.UnitQuaternion("quat_B_ee", m.quat_B_ee).Finite("p_W_ee", m.p_W_ee, 3);
  c.Finite("image_error_px", m.image_error_px, 2).Finite("image_error_norm", m.image_error_norm);
  c.Finite("ee_object_distance", m.ee_object_distance).Finite("yaw_error", m.yaw_error);
  c.Finite("gripper_opening", m.gripper_opening).Enum("mode", m.mode, 0, 3);
  return c.ok();
}

bool Validate(const bt_status_t& m, std::string* why) {
  Check c("bt_status_t", why);
  c.Size("num_transitions", m.num_transitions, m.transitions, kMaxTransitions);
  c.Text("tree_id", m.tree_id).Text("phase", m.phase);
  c.Enum("root_status", m.root_status, 0, 4);
  for (const auto& t : m.transitions) {
    if (!c.ok()) break;
    c.Enum("transitions.previous", t.previous, 0, 4).Enum("transitions.current", t.current, 0, 4);
    c.Text("transitions.node_path", t.node_path);
  }
  return c.ok();
}

bool Validate(const heartbeat_t& m, std::string* why) {
  Check c("heartbeat_t", why);
  c.True(!m.process.empty(), "process", "is empty");
  c.Enum("state", m.state, 0, 4);
  c.Size("num_counters", m.num_counters, m.counter_names, kMaxCounters);
  c.Size("num_counters", m.num_counters, m.counter_values, kMaxCounters);
  c.Text("process", m.process).Text("host", m.host).Text("detail", m.detail);
  for (const auto& name : m.counter_names)
    if (!c.Text("counter_names", name).ok()) break;
  c.Finite("period_mean_us", m.period_mean_us).Finite("period_max_us", m.period_max_us);
  c.Finite("compute_mean_us", m.compute_mean_us).Finite("compute_p99_us", m.compute_p99_us);
  c.Finite("compute_max_us", m.compute_max_us);
  return c.ok();
}

bool Validate(const sim_truth_t& m, std::string* why) {
  Check c("sim_truth_t", why);
  c.Finite("p_WB", m.p_WB, 3).UnitQuaternion("quat_WB", m.quat_WB).Finite("v_WB_W", m.v_WB_W, 3);
  c.Size("num_objects", m.num_objects, m.objects, kMaxObjects);
  c.Text("target_name", m.target_name).Text("scenario", m.scenario);
  for (const auto& o : m.objects) {
    if (!c.ok()) break;
    c.Finite("objects.p_W", o.p_W, 3).UnitQuaternion("objects.quat_W", o.quat_W);
    c.Finite("objects.v_W", o.v_W, 3)
        .Text("objects.name", o.name)
        .Text("objects.class_name", o.class_name);
  }
  c.Finite("target_lift", m.target_lift);
  return c.ok();
}

bool Validate(const sim_control_t& m, std::string* why) {
  Check c("sim_control_t", why);
  c.Enum("command", m.command, 0, 6).Text("scenario_path", m.scenario_path).Text("body", m.body);
  c.AbsMax("p_W", m.p_W, 3, kMaxWorldCoordinate).AbsMax("v_W", m.v_W, 3, kMaxSimSpeed);
  c.AbsMax("w_W", m.w_W, 3, kMaxSimSpeed).AbsMax("force_W", m.force_W, 3, kMaxSimForce);
  c.Range("duration", m.duration, 0.0, 3600.0);
  if (m.command == sim_control_t::SET_OBJECT_POSE) c.UnitQuaternion("quat_W", m.quat_W);
  if (m.command == sim_control_t::LOAD_SCENARIO)
    c.True(!m.scenario_path.empty(), "scenario_path", "is empty");
  if (m.command >= sim_control_t::SET_OBJECT_POSE) c.True(!m.body.empty(), "body", "is empty");
  return c.ok();
}

bool Validate(const estop_t& m, std::string* why) {
  Check c("estop_t", why);
  c.Enum("command", m.command, estop_t::ENGAGE, estop_t::RELEASED);
  c.True(!m.source.empty() && m.source.size() <= 64, "source", "must be 1..64 bytes");
  c.True(m.reason.size() <= 256, "reason", "is longer than 256 bytes");
  return c.ok();
}

}  // namespace quadsag::bus
