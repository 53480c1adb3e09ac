#pragma once
// Settings of the arm controller (configs/controllers/arm_controller.yaml documents each one).
// Angles are azimuths in the arm base frame A (0 = straight ahead, + = left), rad; lengths m.
#include <string>

#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/model/types.hpp"
#include "quadsag/servoing/ibvs.hpp"

namespace quadsag::arm_control {

using model::ArmVector;

struct ServoConfig {
  double gain = 2.0;  // IBVS lambda, 1/s
  double pinv_damping = 1e-3;
  double max_joint_rate = 1.0;        // rad/s
  double max_target_lead = 0.25;      // rad
  double default_depth = 1.0;         // m, when the detection has no depth
  bool feature_space_mapping = true;  // false: J^+ (v_c - v_other) in twist space
  Eigen::Vector3d kp{25, 25, 12};     // joint PD on joints 5, 6, 7, N m/rad
  Eigen::Vector3d kd{2.0, 2.0, 1.0};  // N m s/rad
  double reached_error = 0.03;        // normalised feature error norm counted as centred

  servoing::IbvsOptions Options() const;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("gain", &gain, config::Bounds{0.0, 50.0});
    a->VisitOptional("pinv_damping", &pinv_damping, config::Bounds{0.0, 1.0});
    a->VisitOptional("max_joint_rate", &max_joint_rate, config::Bounds{0.0, 5.0});
    a->VisitOptional("max_target_lead", &max_target_lead, config::Bounds{0.0, 2.0});
    a->VisitOptional("default_depth", &default_depth, config::Bounds{0.1, 10.0});
    a->VisitOptional("feature_space_mapping", &feature_space_mapping);
    a->VisitOptional("kp", &kp, config::Bounds{0.0, 1e3});
    a->VisitOptional("kd", &kd, config::Bounds{0.0, 1e2});
    a->VisitOptional("reached_error", &reached_error, config::Bounds{0.0, 1.0});
  }
};

struct ArmControlConfig {
  // ---- timing (robot clock)
  double detection_timeout = 0.3;  // s: older detections stop the servoing and base units
  double detection_future_tolerance = 0.001;  // s a detection may be ahead of the robot clock
  double sag_command_timeout = 0.5;           // s: older SAG_COMMAND -> hold (MODE_NO_COMMAND)
  double dt = 0.001;                          // s, controller period (integration of targets)

  // ---- postures and joint PD (all joints)
  // Search posture for ARM_HOME_POSTURE: the vendor home with joint 6 bent so the camera looks
  // about 40 degrees down-forward (the vendor home looks at the horizon).
  ArmVector home_q = (ArmVector() << 0, 0.26, 3.14, -2.27, 0, 0.26, 1.57).finished();
  // Near search posture for ARM_LOOK_NEAR: home_q with joint 6 bent on until the camera looks
  // almost straight down; it sees the ground 0.7-1.3 m ahead of the base centre, which home_q
  // (from about 1.55 m) and the gripper below the image do not.
  ArmVector near_q = (ArmVector() << 0, 0.26, 3.14, -2.27, 0, -0.45, 1.57).finished();
  ArmVector joint_kp = (ArmVector() << 200, 200, 120, 120, 25, 25, 12).finished();
  ArmVector joint_kd = (ArmVector() << 20, 20, 10, 10, 2, 2, 1).finished();
  double joint_tolerance = 0.03;       // rad, home posture reached
  double joint_speed_tolerance = 0.1;  // rad/s
  // Joint-space PD units use the driver's joint PD (same law, evaluated at 1 kHz with implicit
  // damping); false: the PD torque is computed here and sent as tau_ff.
  bool joint_pd_in_driver = true;
  // Implicit joint damping the driver adds on joints under Cartesian impedance, N m s/rad.
  ArmVector driver_damping = (ArmVector() << 2, 2, 2, 2, 0.3, 0.3, 0.2).finished();

  // ---- wrist Cartesian impedance (joints 1, 2, 4; joint 3 held by joint PD)
  double wrist_kp = 800;          // N/m
  double wrist_kd = 60;           // N s/m
  double wrist_speed = 0.2;       // m/s, target rate limit
  double wrist_tolerance = 0.02;  // m
  // Search circle about A: radius and height from the wrist at home_q.
  double wrist_left_limit = 1.75;    // rad
  double wrist_right_limit = -1.75;  // rad
  double wrist_circle_rate = 0.4;    // rad/s
  double azimuth_tolerance = 0.05;   // rad

  // ---- end-effector Cartesian impedance (joints 5, 6, 7), orientation
  double ee_kp = 12;              // N m/rad
  double ee_kd = 1.0;             // N m s/rad
  double look_down_angle = 0.70;  // rad below the horizon for ARM_EE_HEIGHT_ROLL / LOOK_BACK
  double look_back_angle = 1.6;   // rad the view turns beyond the wrist azimuth
  double look_back_rate = 0.5;    // rad/s
  double ee_tolerance = 0.06;     // rad

  // ---- grasp: wrist height, approach, pose impedance on all joints (tool centre)
  double wrist_above_grasp = 0.25;  // m, wrist height above the grasp for ARM_WRIST_ADJUST_HEIGHT
  double min_wrist_radius = 0.35;   // m from A's z axis: beyond the trunk's front edge (0.245)
  double min_wrist_height = 0.0;    // m in A (the trunk's top face)
  double pose_kp_position = 600, pose_kd_position = 50;  // N/m, N s/m
  double pose_kp_rotation = 25, pose_kd_rotation = 2.0;  // N m/rad, N m s/rad
  double null_kp = 4, null_kd = 1.0;  // posture in the null space (towards home_q)
  double pose_pinv_damping = 0.02;    // damping of the tool Jacobian's pseudo-inverse
  double grasp_speed = 0.08;          // m/s along the approach line
  double grasp_turn_until = 0.7;      // fraction of the way to the pre-grasp the hand turns over
  double grasp_final_speed_fraction = 0.5;  // of grasp_speed, pre-grasp -> grasp
  double grasp_rise_first = 0.01;  // m: a tool this far below the pre-grasp rises to it first
  double grasp_position_tolerance = 0.015;
  double grasp_orientation_tolerance = 0.08;
  // The final approach starts once the tool is this close to the pre-grasp pose (or after
  // pregrasp_max_wait s): it starts straight, not from wherever the impedance lag left it.
  double pregrasp_position_tolerance = 0.012;    // m
  double pregrasp_orientation_tolerance = 0.10;  // rad
  double pregrasp_max_wait = 2.0;                // s
  // m: a command grasp that moved more than this restarts the path from the tool's pose.
  double grasp_restart_distance = 1e-6;
  // m: a command grasp moved by at most this, in position only, shifts the path instead (the
  // supervisor's closed-loop reach corrects the target by up to 2 cm while the hand moves).
  double grasp_shift_distance = 0.03;

  // ---- base reference generators
  double maintain_kp = 1.0;          // 1/s, position and yaw hold
  double yaw_kp = 1.5;               // 1/s
  double max_yaw_rate = 0.5;         // rad/s
  double yaw_tolerance = 0.03;       // rad
  double forward_kp = 1.0;           // 1/s
  double max_forward_speed = 0.3;    // m/s
  double max_backward_speed = 0.1;   // m/s
  double distance_tolerance = 0.02;  // m
  double workspace_reach = 0.50;     // m, pre-grasp within this of A in xy is in the workspace
  double min_reach = 0.30;           // m, ... and not closer (the base backs up)
  double max_grasp_bearing = 0.35;   // rad, ... and at most this far to the side of A's x axis
  double crouch_below = 0.35;        // m above the ground: lower grasps get the crouched stance
  double crouch_height = 0.46;       // m, trunk height of the crouched stance
  double pitch_per_metre = 2.0;      // rad/m of grasp height below crouch_below
  double max_pitch = 0.3;            // rad
  double pitch_tolerance = 0.08;     // rad
  double height_tolerance = 0.025;   // m
  // m, BASE_MOVE_FORWARD_DISTANCE's set distance when SAG_COMMAND gives none.
  double default_ee_object_distance = 0.60;

  // ---- gripper
  double gripper_open_opening = 0.085;  // m
  double default_grip_force = 40;       // N when SAG_COMMAND gives none
  double min_grip_force = 20, max_grip_force = 235;
  double object_min_opening = 0.005;  // m: closed but wider than this holds something ...
  double grip_settle_time = 0.1;      // s ... once the fingers stopped for this long
  double grip_settle_speed = 0.005;   // m/s: fingers moving less than this on average stopped
  double grip_stall_force = 1.0;      // N: stalled fingers report more than this
  double grasp_width_margin = 0.02;   // m beyond the grasp's width for GRIPPER_POSITION

  // ---- limits and stale state
  double torque_margin = 1.0;  // fraction of the effort limits tau_ff may use
  double hold_kp = 30;         // N m/rad, stale/bad state hold
  double hold_kd = 4;          // N m s/rad

  ServoConfig servo;

  template <class A>
  void Serialize(A* a);
  bool IsValid(std::string* error) const;
};

bool LoadArmControlConfig(const std::string& file, ArmControlConfig* config, std::string* error);

template <class A>
void ArmControlConfig::Serialize(A* a) {
  using config::Bounds;
  a->VisitOptional("detection_timeout", &detection_timeout, Bounds{0.001, 10.0});
  a->VisitOptional("detection_future_tolerance", &detection_future_tolerance, Bounds{0.0, 1.0});
  a->VisitOptional("sag_command_timeout", &sag_command_timeout, Bounds{0.001, 60.0});
  a->VisitOptional("dt", &dt, Bounds{1e-4, 0.01});
  a->VisitOptional("home_q", &home_q, Bounds{-7.0, 7.0});
  a->VisitOptional("near_q", &near_q, Bounds{-7.0, 7.0});
  a->VisitOptional("joint_kp", &joint_kp, Bounds{0.0, 2e3});
  a->VisitOptional("joint_kd", &joint_kd, Bounds{0.0, 2e2});
  a->VisitOptional("joint_tolerance", &joint_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("joint_speed_tolerance", &joint_speed_tolerance, Bounds{1e-4, 10.0});
  a->VisitOptional("joint_pd_in_driver", &joint_pd_in_driver);
  a->VisitOptional("driver_damping", &driver_damping, Bounds{0.0, 100.0});
  a->VisitOptional("wrist_kp", &wrist_kp, Bounds{0.0, 1e4});
  a->VisitOptional("wrist_kd", &wrist_kd, Bounds{0.0, 1e3});
  a->VisitOptional("wrist_speed", &wrist_speed, Bounds{1e-3, 2.0});
  a->VisitOptional("wrist_tolerance", &wrist_tolerance, Bounds{1e-4, 0.5});
  a->VisitOptional("wrist_left_limit", &wrist_left_limit, Bounds{0.0, 3.14});
  a->VisitOptional("wrist_right_limit", &wrist_right_limit, Bounds{-3.14, 0.0});
  a->VisitOptional("wrist_circle_rate", &wrist_circle_rate, Bounds{1e-3, 3.0});
  a->VisitOptional("azimuth_tolerance", &azimuth_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("ee_kp", &ee_kp, Bounds{0.0, 1e3});
  a->VisitOptional("ee_kd", &ee_kd, Bounds{0.0, 1e2});
  a->VisitOptional("look_down_angle", &look_down_angle, Bounds{-1.5, 1.5});
  a->VisitOptional("look_back_angle", &look_back_angle, Bounds{0.0, 3.14});
  a->VisitOptional("look_back_rate", &look_back_rate, Bounds{1e-3, 3.0});
  a->VisitOptional("ee_tolerance", &ee_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("wrist_above_grasp", &wrist_above_grasp, Bounds{0.0, 1.0});
  a->VisitOptional("min_wrist_radius", &min_wrist_radius, Bounds{0.0, 1.0});
  a->VisitOptional("min_wrist_height", &min_wrist_height, Bounds{-1.0, 1.0});
  a->VisitOptional("pose_kp_position", &pose_kp_position, Bounds{0.0, 1e4});
  a->VisitOptional("pose_kd_position", &pose_kd_position, Bounds{0.0, 1e3});
  a->VisitOptional("pose_kp_rotation", &pose_kp_rotation, Bounds{0.0, 1e3});
  a->VisitOptional("pose_kd_rotation", &pose_kd_rotation, Bounds{0.0, 1e2});
  a->VisitOptional("null_kp", &null_kp, Bounds{0.0, 1e3});
  a->VisitOptional("null_kd", &null_kd, Bounds{0.0, 1e2});
  a->VisitOptional("pose_pinv_damping", &pose_pinv_damping, Bounds{0.0, 1.0});
  a->VisitOptional("grasp_speed", &grasp_speed, Bounds{1e-3, 1.0});
  a->VisitOptional("grasp_turn_until", &grasp_turn_until, Bounds{0.01, 1.0});
  a->VisitOptional("grasp_final_speed_fraction", &grasp_final_speed_fraction, Bounds{0.01, 1.0});
  a->VisitOptional("grasp_rise_first", &grasp_rise_first, Bounds{0.0, 1.0});
  a->VisitOptional("grasp_position_tolerance", &grasp_position_tolerance, Bounds{1e-4, 0.2});
  a->VisitOptional("grasp_orientation_tolerance", &grasp_orientation_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("pregrasp_position_tolerance", &pregrasp_position_tolerance, Bounds{1e-4, 0.2});
  a->VisitOptional("pregrasp_orientation_tolerance", &pregrasp_orientation_tolerance,
                   Bounds{1e-4, 1.0});
  a->VisitOptional("pregrasp_max_wait", &pregrasp_max_wait, Bounds{0.0, 30.0});
  a->VisitOptional("grasp_restart_distance", &grasp_restart_distance, Bounds{0.0, 0.1});
  a->VisitOptional("grasp_shift_distance", &grasp_shift_distance, Bounds{0.0, 0.2});
  a->VisitOptional("maintain_kp", &maintain_kp, Bounds{0.0, 20.0});
  a->VisitOptional("yaw_kp", &yaw_kp, Bounds{0.0, 20.0});
  a->VisitOptional("max_yaw_rate", &max_yaw_rate, Bounds{0.0, 3.0});
  a->VisitOptional("yaw_tolerance", &yaw_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("forward_kp", &forward_kp, Bounds{0.0, 20.0});
  a->VisitOptional("max_forward_speed", &max_forward_speed, Bounds{0.0, 2.0});
  a->VisitOptional("max_backward_speed", &max_backward_speed, Bounds{0.0, 2.0});
  a->VisitOptional("distance_tolerance", &distance_tolerance, Bounds{1e-4, 1.0});
  a->VisitOptional("workspace_reach", &workspace_reach, Bounds{0.1, 1.2});
  a->VisitOptional("min_reach", &min_reach, Bounds{0.0, 1.2});
  a->VisitOptional("max_grasp_bearing", &max_grasp_bearing, Bounds{0.01, 3.2});
  a->VisitOptional("crouch_below", &crouch_below, Bounds{-1.0, 2.0});
  a->VisitOptional("crouch_height", &crouch_height, Bounds{0.2, 1.5});
  a->VisitOptional("height_tolerance", &height_tolerance, Bounds{1e-3, 0.5});
  a->VisitOptional("pitch_per_metre", &pitch_per_metre, Bounds{0.0, 10.0});
  a->VisitOptional("max_pitch", &max_pitch, Bounds{0.0, 0.6});
  a->VisitOptional("pitch_tolerance", &pitch_tolerance, Bounds{1e-4, 0.5});
  a->VisitOptional("default_ee_object_distance", &default_ee_object_distance, Bounds{0.0, 5.0});
  a->VisitOptional("gripper_open_opening", &gripper_open_opening, Bounds{0.0, 0.2});
  a->VisitOptional("default_grip_force", &default_grip_force, Bounds{0.0, 1000.0});
  a->VisitOptional("min_grip_force", &min_grip_force, Bounds{0.0, 1000.0});
  a->VisitOptional("max_grip_force", &max_grip_force, Bounds{0.0, 1000.0});
  a->VisitOptional("object_min_opening", &object_min_opening, Bounds{0.0, 0.2});
  a->VisitOptional("grip_settle_time", &grip_settle_time, Bounds{0.0, 5.0});
  a->VisitOptional("grip_settle_speed", &grip_settle_speed, Bounds{1e-5, 1.0});
  a->VisitOptional("grip_stall_force", &grip_stall_force, Bounds{0.0, 100.0});
  a->VisitOptional("grasp_width_margin", &grasp_width_margin, Bounds{0.0, 0.1});
  a->VisitOptional("torque_margin", &torque_margin, Bounds{0.1, 1.0});
  a->VisitOptional("hold_kp", &hold_kp, Bounds{0.0, 1e3});
  a->VisitOptional("hold_kd", &hold_kd, Bounds{0.0, 1e2});
  a->VisitOptional("servo", &servo);
}

}  // namespace quadsag::arm_control
