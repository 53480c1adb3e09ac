#pragma once
// The arm controller's functional core: per ROBOT_STATE tick, the SAG_COMMAND's unit bits select
// the arm and base reference generators and the torque controllers of the decoupled arm;
//   Step(state, latest detections, SAG_COMMAND, utime) -> ARM_COMMAND, BASE_COMMAND, ARM_STATUS.
// All state is explicit in the object and every buffer is preallocated: Step() does not touch
// the heap.
//
// Structure. The controller is a thin orchestrator over units, one class per SAG_COMMAND mode:
//   ReadArmTick/ReadDetection (arm_tick.hpp)   what the tick measured
//   StartUnits                                 each unit's Start() on its bit's rising edge
//   arbiter (arbiter.hpp)                      a priority table gives each joint group an owner
//   the owners' Step() (wrist_units, ee_units, joint_units, grasp_pose_unit)
//   the base units (base_units.hpp)            their twists summed in table order, the stance
//   the gripper (gripper_unit.hpp)             command and held-object detection
//   clamp, status, finite check.
//
// Joint groups. Joints 1-4 are owned by, in priority order: ARM_GRASP_POSE (pose impedance on
// all joints), a wrist unit (ARM_WRIST_ADJUST_HEIGHT > ARM_WRIST_POSITION > ARM_WRIST_CIRCLE:
// Cartesian impedance of the wrist on joints 1, 2, 4, joint 3 held by joint PD), ARM_LOOK_NEAR >
// ARM_HOME_POSTURE (joint PD), an end-effector unit alone (the wrist is held where it was by the
// same wrist impedance: the decoupled servoing experiment), else a joint hold. Joints 5-7:
// ARM_GRASP_POSE, an end-effector unit (ARM_VISUAL_SERVOING > ARM_EE_LOOK_BACK >
// ARM_EE_HEIGHT_ROLL), near/home, hold.
//
// The command: tau_ff = h(q, qd) + the Cartesian impedance torques (clamped to the effort
// limits). Joint-space PD units (home posture, holds, the servoing targets of joints 5-7, joint
// 3) are sent as the driver's joint PD (q_des, qd_des, kp, kd) when joint_pd_in_driver (the
// default): the same law, closed by the driver at 1 kHz with implicit damping, which is what
// keeps high gains stable on the light wrist links. Joints under Cartesian impedance get kp = 0
// and a small implicit driver damping.
#include <cstdint>
#include <optional>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_control/arbiter.hpp"
#include "quadsag/arm_control/arm_tick.hpp"
#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/base_units.hpp"
#include "quadsag/arm_control/config.hpp"
#include "quadsag/arm_control/ee_units.hpp"
#include "quadsag/arm_control/generators.hpp"
#include "quadsag/arm_control/grasp_pose_unit.hpp"
#include "quadsag/arm_control/gripper_unit.hpp"
#include "quadsag/arm_control/held_object.hpp"
#include "quadsag/arm_control/joint_units.hpp"
#include "quadsag/arm_control/torque_laws.hpp"
#include "quadsag/arm_control/wrist_units.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/model/arm_model.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/servoing/ibvs.hpp"

namespace quadsag::arm_control {

struct ArmControllerOutput {
  arm_command_t arm{};
  base_command_t base{};
  arm_status_t status{};
};

struct ArmControllerCounters {
  int64_t ticks = 0;
  int64_t bad_states = 0;          // non-finite ROBOT_STATE fields: held instead
  int64_t stale_detections = 0;    // ticks with a servoing/base unit and no fresh detection
  int64_t no_command_ticks = 0;    // ticks without a fresh SAG_COMMAND
  int64_t torque_clamps = 0;       // ticks where tau_ff hit a limit
  int64_t non_finite_outputs = 0;  // replaced by the hold command (should stay 0)
  int64_t stale_state_holds = 0;
};

class ArmController {
 public:
  // `arm` is copied (the controller sets its gravity from the trunk attitude each tick).
  ArmController(const model::ArmModel& arm, const ArmControlConfig& config);

  const ArmControllerOutput& Step(const robot_state_t& state, const detections_t* latest,
                                  const sag_command_t& sag, int64_t utime);
  // No fresh ROBOT_STATE: hold the last good position with damping (MODE_HOLD_STALE_STATE).
  const ArmControllerOutput& HoldStale();
  // E-stop engaged (the driver damps the robot): a damping-only command at the measured joints
  // (kp = 0, no feed-forward), gripper held, base GAIT_DAMP, status MODE_ESTOP. No unit runs.
  const ArmControllerOutput& Estop(const robot_state_t& state);

  const ArmControllerOutput& output() const { return out_; }
  const ArmControllerCounters& counters() const { return counters_; }
  const WristCircle& circle() const { return circle_; }
  const ArmControlConfig& config() const { return config_; }
  const model::ArmModel& arm() const { return arm_; }
  UpperMode upper_mode() const { return upper_mode_; }
  LowerMode lower_mode() const { return lower_mode_; }
  // Latest wrist target (A) and camera orientation target (A), for plots and tests.
  const Eigen::Vector3d& wrist_target_A() const { return wrist_target_A_; }
  const servoing::WristServo& servo() const { return visual_servoing_.servo(); }

 private:
  ArmContext Context(const sag_command_t& sag, int32_t arm_units) const;
  ArmUnit& Unit(ArmUnitId id);
  BaseUnit& Unit(BaseUnitId id);
  void StartUnits(const sag_command_t& sag, int32_t arm_units, int32_t base_units);
  void RunArm(const sag_command_t& sag, int32_t arm_units);
  void RunBase(const sag_command_t& sag, int32_t base_units);
  void FillStatus(const robot_state_t& state, const sag_command_t& sag, int32_t arm_units,
                  int32_t base_units);
  void MakeHoldCommand(int64_t stamp);
  bool OutputFinite() const;

  model::ArmModel arm_;
  ArmControlConfig config_;
  WristCircle circle_;
  Eigen::Matrix3d R_CEE_ = Eigen::Matrix3d::Identity();  // camera -> end-effector, constant

  // Per-tick workspace.
  ArmTick tick_;
  ArmVector tau_ = ArmVector::Zero();
  double image_error_norm_ = 0;
  EeObjectGeometry ee_object_;
  int32_t reached_ = 0;
  Eigen::Vector3d wrist_target_A_ = Eigen::Vector3d::Zero();

  // The arm units (ArmUnitId), each owning its state.
  GraspPoseUnit grasp_pose_;
  WristAdjustHeightUnit wrist_adjust_height_;
  WristPositionUnit wrist_position_;
  WristCircleUnit wrist_circle_;
  PostureUnit look_near_;
  PostureUnit home_posture_;
  WristHoldUnit wrist_hold_;
  VisualServoingUnit visual_servoing_;
  EeLookBackUnit ee_look_back_;
  EeHeightRollUnit ee_height_roll_;
  JointHoldUnit joint_hold_;
  // The base units (BaseUnitId) and the gripper.
  MaintainPoseUnit maintain_pose_;
  RotateYawPiUnit rotate_yaw_pi_;
  MoveForwardDistanceUnit move_forward_distance_;
  RotateYawAsEeUnit rotate_yaw_as_ee_;
  MoveForwardGraspUnit move_forward_grasp_;
  AdjustPitchUnit adjust_pitch_;
  GripperUnit gripper_;

  // Explicit controller state.
  int32_t prev_arm_units_ = -1, prev_base_units_ = -1;
  int8_t prev_side_ = 0;
  UpperMode upper_mode_ = UpperMode::kJointHold;
  LowerMode lower_mode_ = LowerMode::kJointHold;
  bool has_mode_ = false;
  bool has_good_state_ = false;
  int64_t last_state_utime_ = 0;
  ArmVector q_last_good_ = ArmVector::Zero();
  ArmVector gravity_last_good_ = ArmVector::Zero();

  ArmControllerOutput out_;
  ArmControllerCounters counters_;
};

}  // namespace quadsag::arm_control
