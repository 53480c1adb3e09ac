#pragma once
// Valid, fully populated example messages of every type, for tests and benchmarks. Values differ
// per field (derived from `seed`) so a round trip that drops or swaps a field is caught.
#include <cstdint>

#include "quadsag/bus/validate.hpp"

namespace quadsag::bus::samples {

inline double V(int seed, int i) { return 0.01 * seed + 0.001 * i; }
template <int N>
inline void Fill(double (&a)[N], int seed) {
  for (int i = 0; i < N; ++i) a[i] = V(seed, i);
}
inline void Identity(double (&q)[4]) { q[0] = 1, q[1] = q[2] = q[3] = 0; }

inline robot_state_t RobotState(int seed = 1) {
  robot_state_t m{};
  m.utime = 1000 * seed;
  Fill(m.p_WB, seed);
  Identity(m.quat_WB);
  Fill(m.v_WB_W, seed + 1);
  Fill(m.w_WB_B, seed + 2);
  Fill(m.imu_accel_B, seed + 3);
  Fill(m.imu_gyro_B, seed + 4);
  Fill(m.leg_q, seed + 5);
  Fill(m.leg_qd, seed + 6);
  Fill(m.leg_tau, seed + 7);
  for (int i = 0; i < 4; ++i) m.foot_contact[i] = (i + seed) % 2 == 0, m.foot_force[i] = 100 + i;
  Fill(m.arm_q, seed + 8);
  Fill(m.arm_qd, seed + 9);
  Fill(m.arm_tau, seed + 10);
  m.gripper_opening = 0.04;
  m.gripper_force = 12;
  m.leg_mode = robot_state_t::MODE_COMMANDED;
  m.arm_mode = robot_state_t::MODE_DAMPING;
  return m;
}

inline leg_command_t LegCommand(int seed = 1) {
  leg_command_t m{};
  m.utime = 1000 * seed;
  Fill(m.tau_ff, seed);
  Fill(m.q_des, seed + 1);
  Fill(m.qd_des, seed + 2);
  Fill(m.kp, seed + 3);
  Fill(m.kd, seed + 4);
  return m;
}

inline arm_command_t ArmCommand(int seed = 1) {
  arm_command_t m{};
  m.utime = 1000 * seed;
  Fill(m.tau_ff, seed);
  Fill(m.q_des, seed + 1);
  Fill(m.qd_des, seed + 2);
  Fill(m.kp, seed + 3);
  Fill(m.kd, seed + 4);
  m.gripper_mode = arm_command_t::GRIPPER_CLOSE;
  m.gripper_opening = 0.02;
  m.gripper_force = 40;
  return m;
}

inline base_command_t BaseCommand(int seed = 1) {
  base_command_t m{};
  m.utime = 1000 * seed;
  m.gait = base_command_t::GAIT_TROT;
  Fill(m.v_B, seed);
  Fill(m.w_B, seed + 1);
  m.body_height = 0.6;
  m.roll = 0.01;
  m.pitch = -0.2;
  return m;
}

inline camera_intrinsics_t Intrinsics(int w, int h) {
  camera_intrinsics_t k{};
  k.width = w;
  k.height = h;
  k.fx = k.fy = 0.74 * w;
  k.cx = w / 2.0;
  k.cy = h / 2.0;
  return k;
}

inline camera_frame_t CameraFrame(int width = 424, int height = 240, int seed = 1) {
  camera_frame_t m{};
  m.utime = 1000 * seed;
  m.frame_id = seed;
  m.color_intrinsics = Intrinsics(width, height);
  m.color_encoding = camera_frame_t::COLOR_RGB8;
  m.color_size = width * height * 3;
  m.color.resize(m.color_size);
  for (int i = 0; i < m.color_size; ++i) m.color[i] = static_cast<uint8_t>(i * 7 + seed);
  m.depth_intrinsics = m.color_intrinsics;
  m.depth_encoding = camera_frame_t::DEPTH_U16_MM;
  m.depth_size = width * height * 2;
  m.depth.resize(m.depth_size);
  for (int i = 0; i < m.depth_size; ++i) m.depth[i] = static_cast<uint8_t>(i * 3 + seed);
  m.depth_min = 0.18;
  m.depth_max = 5.0;
  Fill(m.p_BC, seed);
  Identity(m.quat_BC);
  Fill(m.p_WC, seed + 1);
  Identity(m.quat_WC);
  return m;
}

inline detections_t Detections(int seed = 1) {
  detections_t m{};
  m.utime = 1000 * seed;
  m.frame_id = seed;
  m.image_width = 424;
  m.image_height = 240;
  m.target_class = "bottle";
  for (int i = 0; i < 2; ++i) {
    detection_t d{};
    d.class_name = i == 0 ? "bottle" : "box";
    d.class_id = i;
    d.confidence = 0.5f + 0.1f * i;
    d.box[0] = 10 + i, d.box[1] = 20 + i, d.box[2] = 50 + i, d.box[3] = 90 + i;
    d.center_px[0] = 30 + i, d.center_px[1] = 55 + i;
    m.detections.push_back(d);
  }
  m.num_detections = 2;
  m.has_target = true;
  m.target_index = 0;
  m.track_id = 7;
  m.frames_since_seen = 0;
  Fill(m.target_center_norm, seed);
  m.target_3d_valid = true;
  m.target_depth = 1.2;
  Fill(m.p_C_target, seed + 1);
  Fill(m.p_W_target, seed + 2);
  m.processing_time_ms = 1.5;
  return m;
}

inline detector_target_t DetectorTarget(int seed = 1) {
  detector_target_t m{};
  m.utime = 1000 * seed;
  m.class_name = "bottle";
  return m;
}

inline grasp_t Grasp(int seed = 1) {
  grasp_t g{};
  Fill(g.p_W_tcp, seed);
  Identity(g.quat_WG);
  Fill(g.p_W_pregrasp, seed + 1);
  g.width = 0.07;
  g.score = 0.9 - 0.01 * seed;
  return g;
}

inline grasp_request_t GraspRequest(int seed = 1) {
  grasp_request_t m{};
  m.utime = 1000 * seed;
  m.request_id = seed;
  m.target_class = "bottle";
  m.frame_utime = 0;
  m.use_box = true;
  m.box[0] = 10, m.box[1] = 20, m.box[2] = 60, m.box[3] = 100;
  m.max_grasps = 5;
  return m;
}

inline grasp_candidates_t GraspCandidates(int seed = 1) {
  grasp_candidates_t m{};
  m.utime = 1000 * seed;
  m.request_id = seed;
  m.frame_utime = 1000 * seed - 33000;
  m.success = true;
  for (int i = 0; i < 3; ++i) m.grasps.push_back(Grasp(seed + i));
  m.num_grasps = 3;
  m.compute_time_ms = 12.5;
  return m;
}

inline sag_command_t SagCommand(int seed = 1) {
  sag_command_t m{};
  m.utime = 1000 * seed;
  m.sequence = seed;
  m.arm_units = int32_t{sag_command_t::ARM_WRIST_POSITION} | sag_command_t::ARM_VISUAL_SERVOING;
  m.base_units = sag_command_t::BASE_ROTATE_YAW_AS_EE;
  m.gait = base_command_t::GAIT_STAND;
  m.side = 1;
  m.ee_object_distance = 0.6;
  m.has_grasp = true;
  m.grasp = Grasp(seed);
  m.gripper_mode = arm_command_t::GRIPPER_OPEN;
  m.gripper_force = 40;
  return m;
}

inline arm_status_t ArmStatus(int seed = 1) {
  arm_status_t m{};
  m.utime = 1000 * seed;
  m.sag_sequence = seed;
  Fill(m.p_B_wrist, seed);
  Fill(m.p_B_ee, seed + 1);
  Identity(m.quat_B_ee);
  Fill(m.p_W_ee, seed + 2);
  m.target_visible = true;
  Fill(m.image_error_px, seed + 3);
  m.image_error_norm = 0.05;
  m.ee_object_distance = 0.9;
  m.yaw_error = 0.1;
  m.active_arm_units = sag_command_t::ARM_HOME_POSTURE;
  m.active_base_units = sag_command_t::BASE_MAINTAIN_POSE;
  m.reached = 1;
  m.gripper_opening = 0.085;
  m.mode = arm_status_t::MODE_OK;
  return m;
}

inline bt_status_t BtStatus(int seed = 1) {
  bt_status_t m{};
  m.utime = 1000 * seed;
  m.tick = seed;
  m.tree_id = "SAG";
  m.phase = "search";
  m.root_status = bt_transition_t::RUNNING;
  bt_transition_t t{};
  t.node_uid = 3;
  t.node_path = "SAG/Search/WristCircle";
  t.previous = bt_transition_t::IDLE;
  t.current = bt_transition_t::RUNNING;
  m.transitions.push_back(t);
  m.num_transitions = 1;
  return m;
}

inline heartbeat_t Heartbeat(int seed = 1) {
  heartbeat_t m{};
  m.utime = 1000 * seed;
  m.wall_utime = 1700000000000000 + seed;
  m.process = "trunk_controller";
  m.host = "robot";
  m.pid = 1234;
  m.state = heartbeat_t::RUNNING;
  m.ticks = 100 * seed;
  m.period_mean_us = 4000;
  m.period_max_us = 4100;
  m.compute_mean_us = 50;
  m.compute_p99_us = 80;
  m.compute_max_us = 120;
  m.counter_names = {"ROBOT_STATE.rejected", "BASE_COMMAND.rejected"};
  m.counter_values = {3, 0};
  m.num_counters = 2;
  return m;
}

inline sim_truth_t SimTruth(int seed = 1) {
  sim_truth_t m{};
  m.utime = 1000 * seed;
  Fill(m.p_WB, seed);
  Identity(m.quat_WB);
  Fill(m.v_WB_W, seed + 1);
  object_truth_t o{};
  o.name = "bottle1";
  o.class_name = "bottle";
  Fill(o.p_W, seed + 2);
  Identity(o.quat_W);
  Fill(o.v_W, seed + 3);
  o.gripper_contacts = 2;
  m.objects.push_back(o);
  m.num_objects = 1;
  m.target_name = "bottle1";
  m.object_lifted = true;
  m.target_lift = 0.12;
  m.scenario = "bottle_left";
  return m;
}

inline sim_control_t SimControl(int seed = 1) {
  sim_control_t m{};
  m.utime = 1000 * seed;
  m.command = sim_control_t::APPLY_FORCE;
  m.body = "trunk";
  Fill(m.p_W, seed);
  Identity(m.quat_W);
  m.force_W[1] = 100;
  m.duration = 1.0;
  return m;
}

inline estop_t Estop(int seed = 1) {
  estop_t m{};
  m.utime = 1'800'000'000'000'000 + seed;  // the sender's wall clock
  m.command = estop_t::ENGAGE;
  m.source = "sag estop@operator";
  m.reason = "test";
  return m;
}

}  // namespace quadsag::bus::samples
