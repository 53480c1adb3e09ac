#pragma once
// The simulated robot and its surroundings in ODE: trunk, four 3-DoF legs, the 7-DoF arm with a
// two-finger gripper, scenario objects and obstacles on a ground plane. Bodies come from the
// robot description (configs/robot/), nothing is duplicated here.
//
// The world speaks the driver contract only: it takes leg/arm commands (tau_ff, q_des, qd_des,
// kp, kd) and closes the 1 kHz low-level law
//     tau = tau_ff + kp (q_des - q) + kd (qd_des - qd),   |tau| <= effort limit
// itself, and reports robot_state_t. The damping part is applied implicitly through ODE joint
// motors (velocity target qd_des + kp/kd (q_des - q), force limit, CFM = 1/kd), so the high
// damping gains HyQ uses stay stable on gram-scale wrist links at 1 ms. A subsystem whose last
// command is older than the watchdog timeout gets joint damping only.
//
// Evaluation-only quantities (object poses, lifted/held, fallen) come from Truth().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/leg_command_t.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/model/robot_model.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::sim {

// Physics and driver settings; configs/sim/sim.yaml documents the chosen values.
struct WorldOptions {
  double step = 0.001;         // s; the low-level loop runs once per step
  int solver_iterations = 50;  // dWorldQuickStep iterations
  double sor = 1.3;            // successive over-relaxation factor
  double erp = 0.2;            // global error reduction
  double cfm = 1e-9;           // global constraint force mixing
  double contact_surface_layer = 0.001;
  double contact_max_correcting_vel = 100;
  double contact_kp = 1e6;  // N/m  (ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd))
  double contact_kd = 100;  // N s/m
  double ground_friction = 0.8;
  double foot_friction = 1.0;
  double finger_friction = 1.0;
  double robot_friction = 0.5;  // other robot links
  // m: rolling resistance of a loose object on the ground, a table or an obstacle (the lever arm
  // of the normal force that resists rolling and spinning). ODE contacts have none: a nudged
  // ball or lying bottle would otherwise roll on for ever.
  double object_rolling_resistance = 0.002;
  int max_contacts_per_pair = 4;
  double watchdog_timeout = 0.05;  // s without a fresh command -> joint damping
  double leg_damping_kd = 20;      // N m s/rad, watchdog damping of leg joints
  double arm_damping_kd = 4;       // N m s/rad, watchdog damping of arm joints
  double gripper_speed = 0.15;     // m/s of each finger
  double gripper_open_force = 60;  // N, force limit while opening/holding position
  double fallen_height = 0.25;     // m: trunk below this counts as fallen
  double fallen_tilt = 1.0;        // rad: roll or pitch beyond this counts as fallen

  template <class A>
  void Serialize(A* a);
  bool IsValid(std::string* error) const;
};

enum class ShapeType { kSphere, kBox, kCylinder, kCapsule, kPlane };

// A scenario object or obstacle, already randomised.
struct ObjectSpec {
  std::string name;
  std::string class_name;
  ShapeType shape = ShapeType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: edge lengths; others: (radius, length, -)
  double mass = 0;
  double friction = 0.8;
  std::array<uint8_t, 3> color{128, 128, 128};
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  bool is_static = false;
  struct Motion {
    double t = 0, duration = 0;
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  };
  std::vector<Motion> motion;  // constant-velocity segments in world
};

struct SceneSpec {
  std::string name;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // initial trunk pose
  std::optional<model::ArmVector> arm_q;                   // default: the arm's home posture
  std::vector<ObjectSpec> objects;
  std::string target_name;    // object whose lift/hold is judged (may be empty)
  double lift_height = 0.10;  // m above its start for object_lifted
};

// A visual primitive with its current world pose, for the camera renderer.
struct VisualShape {
  ShapeType shape = ShapeType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // as ObjectSpec::size
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  std::array<uint8_t, 3> color{128, 128, 128};
  int id = 0;  // 0 ground, 1.. robot links, 1000 + i objects
  bool robot = false;
};

class World {
 public:
  // `robot` must come from model::LoadRobotDescription. Throws nothing; check ok().
  World(const model::RobotDescription& robot, const WorldOptions& options);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Replaces the objects, puts the robot at its start posture, resets time to zero.
  bool Load(const SceneSpec& scene, std::string* error);
  // Puts the robot at a configuration with zero velocity (objects untouched).
  void SetRobotConfiguration(const Eigen::Isometry3d& X_WB, const model::LegJointVector& q_legs,
                             const model::ArmVector& q_arm, double gripper_opening);

  // Driver contract. Commands are stamped with the current sim time for the watchdog.
  void SetLegCommand(const leg_command_t& cmd);
  void SetArmCommand(const arm_command_t& cmd);
  // E-stop: engaged, both subsystems are in joint damping from the next step on and commands
  // are ignored (counted); released, they stay in damping until a command arrives after it.
  void SetEstop(bool engaged);
  bool estop() const { return estop_; }
  const int64_t& estop_ignored_commands_ref() const { return estop_ignored_commands_; }
  // One physics step of options().step, with the low-level law evaluated first. An ODE error
  // inside the step ends the simulation: failure() says why, later steps do nothing.
  void Step();
  const std::string& failure() const { return failure_; }
  void GetRobotState(robot_state_t* state) const;

  // Evaluation and scenario control.
  void GetTruth(sim_truth_t* truth) const;
  bool SetObjectPose(const std::string& name, const Eigen::Isometry3d& X_WO, std::string* error);
  bool SetObjectVelocity(const std::string& name, const Eigen::Vector3d& v_W,
                         const Eigen::Vector3d& w_W, std::string* error);
  // Force at the centre of mass of "trunk", a robot link or an object, for `duration` seconds.
  bool ApplyForce(const std::string& body, const Eigen::Vector3d& f_W, double duration,
                  std::string* error);

  // Rendering: every visual shape with its pose at the current time.
  const std::vector<VisualShape>& UpdateVisuals();
  // Camera optical frame (z forward, x right, y down) in the world and in the trunk frame.
  Eigen::Isometry3d X_WC() const;
  Eigen::Isometry3d X_BC() const;
  Eigen::Isometry3d X_WB() const;

  int64_t time_us() const { return time_us_; }
  bool leg_damping() const { return leg_damping_; }
  bool arm_damping() const { return arm_damping_; }
  int64_t leg_watchdog_trips() const { return leg_watchdog_trips_; }
  int64_t arm_watchdog_trips() const { return arm_watchdog_trips_; }
  // For heartbeat counters that read the value in place.
  const int64_t& leg_watchdog_trips_ref() const { return leg_watchdog_trips_; }
  const int64_t& arm_watchdog_trips_ref() const { return arm_watchdog_trips_; }
  const WorldOptions& options() const { return options_; }
  const model::RobotModel& model() const { return model_; }
  const SceneSpec& scene() const { return scene_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  WorldOptions options_;
  model::RobotModel model_;
  SceneSpec scene_;
  int64_t time_us_ = 0;
  bool leg_damping_ = true;
  bool arm_damping_ = true;
  int64_t leg_watchdog_trips_ = 0;
  int64_t arm_watchdog_trips_ = 0;
  bool estop_ = false;
  int64_t estop_ignored_commands_ = 0;
  std::string failure_;  // set by an ODE error in Step()

  void StepPhysics();
};

template <class A>
void WorldOptions::Serialize(A* a) {
  a->Visit("step", &step, config::Bounds{1e-5, 0.01});
  a->Visit("solver_iterations", &solver_iterations, config::Bounds{1, 1000});
  a->Visit("sor", &sor, config::Bounds{0.1, 2.0});
  a->Visit("erp", &erp, config::Bounds{0.0, 1.0});
  a->Visit("cfm", &cfm, config::Bounds{0.0, 1.0});
  a->Visit("contact_surface_layer", &contact_surface_layer, config::Bounds{0.0, 0.1});
  a->Visit("contact_max_correcting_vel", &contact_max_correcting_vel, config::Bounds{0.0, 1e4});
  a->Visit("contact_kp", &contact_kp, config::Bounds{1.0, 1e9});
  a->Visit("contact_kd", &contact_kd, config::Bounds{0.0, 1e6});
  a->Visit("ground_friction", &ground_friction, config::Bounds{0.0, 10.0});
  a->Visit("foot_friction", &foot_friction, config::Bounds{0.0, 10.0});
  a->Visit("finger_friction", &finger_friction, config::Bounds{0.0, 10.0});
  a->Visit("robot_friction", &robot_friction, config::Bounds{0.0, 10.0});
  a->VisitOptional("object_rolling_resistance", &object_rolling_resistance,
                   config::Bounds{0.0, 0.1});
  a->Visit("max_contacts_per_pair", &max_contacts_per_pair, config::Bounds{1, 64});
  a->Visit("watchdog_timeout", &watchdog_timeout, config::Bounds{0.001, 10.0});
  a->Visit("leg_damping_kd", &leg_damping_kd, config::Bounds{0.0, 1e3});
  a->Visit("arm_damping_kd", &arm_damping_kd, config::Bounds{0.0, 1e3});
  a->Visit("gripper_speed", &gripper_speed, config::Bounds{1e-3, 2.0});
  a->Visit("gripper_open_force", &gripper_open_force, config::Bounds{0.0, 1e3});
  a->Visit("fallen_height", &fallen_height, config::Bounds{0.0, 2.0});
  a->Visit("fallen_tilt", &fallen_tilt, config::Bounds{0.0, 3.2});
}

}  // namespace quadsag::sim
