#pragma once
// Trunk controller settings (configs/controllers/trunk_controller.yaml documents the values).
#include <Eigen/Core>
#include <string>

#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::locomotion {

struct GaitConfig {
  double period = 0.5;       // s, one full trot cycle
  double duty_factor = 0.6;  // stance share of a cycle; > 0.5 so both pairs overlap briefly
  template <class A>
  void Serialize(A* a) {
    a->Visit("period", &period, config::Bounds{0.2, 2.0});
    a->Visit("duty_factor", &duty_factor, config::Bounds{0.51, 0.9});
  }
};

struct SwingConfig {
  double height = 0.10;        // m, apex above the straight lift-off -> touch-down line
  double capture_gain = 0.08;  // s, Raibert k on (v - v_des)
  double max_step = 0.25;      // m, foothold offset from its nominal place, at most
  template <class A>
  void Serialize(A* a) {
    a->Visit("height", &height, config::Bounds{0.0, 0.3});
    a->Visit("capture_gain", &capture_gain, config::Bounds{0.0, 1.0});
    a->Visit("max_step", &max_step, config::Bounds{0.0, 0.5});
  }
};

// Base PD in the yaw-aligned frame (x forward, y left, z up). Position gains are accelerations
// per metre (scaled by the whole robot's mass); orientation gains are torques.
struct BaseGainsConfig {
  Eigen::Vector3d kp_position{60, 60, 200};       // 1/s^2
  Eigen::Vector3d kd_position{15, 15, 30};        // 1/s
  Eigen::Vector3d kp_orientation{600, 900, 400};  // N m / rad (roll, pitch, yaw)
  Eigen::Vector3d kd_orientation{60, 90, 60};     // N m s / rad
  double max_position_error = 0.10;  // m, horizontal tracking error the reference may run ahead
  double max_yaw_error = 0.25;       // rad
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp_position", &kp_position);
    a->Visit("kd_position", &kd_position);
    a->Visit("kp_orientation", &kp_orientation);
    a->Visit("kd_orientation", &kd_orientation);
    a->Visit("max_position_error", &max_position_error, config::Bounds{0.0, 1.0});
    a->Visit("max_yaw_error", &max_yaw_error, config::Bounds{0.0, 1.0});
  }
};

struct QpConfig {
  double friction = 0.6;           // pyramid coefficient (below the real ground's 0.8)
  double min_normal_force = 10;    // N per stance foot
  double max_normal_force = 1000;  // N per stance foot
  double force_weight = 1.0;       // on the force rows of the wrench residual
  double torque_weight = 10.0;     // on the torque rows
  double regularization = 1e-4;    // on the edge coefficients, keeps the solution unique
  int max_iterations = 60;
  template <class A>
  void Serialize(A* a) {
    a->Visit("friction", &friction, config::Bounds{0.05, 2.0});
    a->Visit("min_normal_force", &min_normal_force, config::Bounds{0.0, 500.0});
    a->Visit("max_normal_force", &max_normal_force, config::Bounds{1.0, 1e4});
    a->Visit("force_weight", &force_weight, config::Bounds{1e-6, 1e6});
    a->Visit("torque_weight", &torque_weight, config::Bounds{1e-6, 1e6});
    a->Visit("regularization", &regularization, config::Bounds{1e-9, 1.0});
    a->Visit("max_iterations", &max_iterations, config::Bounds{1, 1000});
  }
};

struct LegGainsConfig {
  double swing_kp = 400, swing_kd = 12;  // joint PD on the swing trajectory
  double stance_kp = 60, stance_kd = 4;  // light PD towards the stance IK targets
  double damping_kd = 20;                // damping mode: kp = 0, tau_ff = 0
  // Send tau_ff folded into the PD target (q_des += tau_ff / kp, tau_ff = 0): the same law, but
  // the simulator then applies it through its implicit joint motor.
  bool implicit_feedforward = false;
  // N, internal lateral force on each foot while standing on four (ground pushes the feet
  // towards the centre line; left and right cancel). Keeps the feet from creeping in the sim.
  double stance_squeeze = 0;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("stance_squeeze", &stance_squeeze, config::Bounds{0.0, 200.0});
    a->VisitOptional("implicit_feedforward", &implicit_feedforward);
    a->Visit("swing_kp", &swing_kp, config::Bounds{0.0, 5000.0});
    a->Visit("swing_kd", &swing_kd, config::Bounds{0.0, 500.0});
    a->Visit("stance_kp", &stance_kp, config::Bounds{0.0, 5000.0});
    a->Visit("stance_kd", &stance_kd, config::Bounds{0.0, 500.0});
    a->Visit("damping_kd", &damping_kd, config::Bounds{0.1, 500.0});
  }
};

struct SafetyConfig {
  double stale_timeout = 0.05;  // s on the robot clock
  double fall_tilt = 0.6;       // rad, roll or pitch beyond this is a fall
  double fall_height = 0.30;    // m, trunk above ground below this is a fall
  template <class A>
  void Serialize(A* a) {
    a->Visit("stale_timeout", &stale_timeout, config::Bounds{0.001, 10.0});
    a->Visit("fall_tilt", &fall_tilt, config::Bounds{0.05, 3.2});
    a->Visit("fall_height", &fall_height, config::Bounds{0.0, 2.0});
  }
};

// Command limits: the controller clamps what it is asked for.
struct CommandLimitsConfig {
  double nominal_height = 0.596;  // m, used when base_command_t.body_height <= 0
  double min_height = 0.45, max_height = 0.65;
  double max_vx = 0.6, max_vy = 0.3, max_yaw_rate = 0.8;  // m/s, m/s, rad/s
  double max_roll = 0.2, max_pitch = 0.3;                 // rad
  double height_rate = 0.15;   // m/s, how fast the height reference moves
  double attitude_rate = 0.4;  // rad/s, how fast roll/pitch references move
  double accel = 1.0;          // m/s^2, velocity reference ramp
  double yaw_accel = 2.0;      // rad/s^2
  template <class A>
  void Serialize(A* a) {
    a->Visit("nominal_height", &nominal_height, config::Bounds{0.1, 1.5});
    a->Visit("min_height", &min_height, config::Bounds{0.1, 1.5});
    a->Visit("max_height", &max_height, config::Bounds{0.1, 1.5});
    a->Visit("max_vx", &max_vx, config::Bounds{0.0, 3.0});
    a->Visit("max_vy", &max_vy, config::Bounds{0.0, 3.0});
    a->Visit("max_yaw_rate", &max_yaw_rate, config::Bounds{0.0, 5.0});
    a->Visit("max_roll", &max_roll, config::Bounds{0.0, 0.6});
    a->Visit("max_pitch", &max_pitch, config::Bounds{0.0, 0.6});
    a->Visit("height_rate", &height_rate, config::Bounds{1e-3, 2.0});
    a->Visit("attitude_rate", &attitude_rate, config::Bounds{1e-3, 5.0});
    a->Visit("accel", &accel, config::Bounds{1e-3, 20.0});
    a->Visit("yaw_accel", &yaw_accel, config::Bounds{1e-3, 50.0});
  }
};

struct TrunkControllerConfig {
  double rate_hz = 250;  // trunk loop on the robot clock
  GaitConfig gait;
  SwingConfig swing;
  BaseGainsConfig base;
  QpConfig qp;
  LegGainsConfig legs;
  SafetyConfig safety;
  CommandLimitsConfig limits;
  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, config::Bounds{10.0, 2000.0});
    a->Visit("gait", &gait);
    a->Visit("swing", &swing);
    a->Visit("base", &base);
    a->Visit("qp", &qp);
    a->Visit("legs", &legs);
    a->Visit("safety", &safety);
    a->Visit("limits", &limits);
  }
  // Cross-field checks (gains non-negative, min < max, ...).
  bool IsValid(std::string* error) const;
};

// Loads and validates the file; on failure *error names the file and the field.
bool LoadTrunkControllerConfig(const std::string& path, TrunkControllerConfig* config,
                               std::string* error);

}  // namespace quadsag::locomotion
