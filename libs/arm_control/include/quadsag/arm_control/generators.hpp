#pragma once
// Reference generators of the arm and of the base. Each is a small class: Start() when its
// SAG_COMMAND unit becomes active, Step() once per tick with what it needs, and a `reached`
// flag. Arm generators give targets in the arm base frame A; base generators give a twist in B
// (the controller sums them into BASE_COMMAND). No allocation, no I/O.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace quadsag::arm_control {

double WrapAngle(double a);  // to (-pi, pi]
double YawOf(const Eigen::Matrix3d& R_WB);
double PitchOf(const Eigen::Matrix3d& R_WB);
// Moves `from` towards `to` by at most max_step (Euclidean).
Eigen::Vector3d StepToward(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double max_step);
double StepToward(double from, double to, double max_step);

// Orientation of a level camera (optical z along the view, x horizontal to the right, y down)
// looking along azimuth `yaw` in A, `down` rad below A's horizontal plane.
Eigen::Matrix3d LevelCameraRotation(double yaw, double down);

// The search circle of the wrist about A's z axis.
struct WristCircle {
  double radius = 0.3;
  double height = 0.4;
  double left_limit = 1.75;  // rad, azimuth in A
  double right_limit = -1.75;
  Eigen::Vector3d Point(double azimuth) const;
  double Clamp(double azimuth) const;
  static double Azimuth(const Eigen::Vector3d& p_A) { return std::atan2(p_A.y(), p_A.x()); }
};

// ---------------------------------------------------------------- arm: wrist (joints 1, 2, 4)

// ARM_WRIST_CIRCLE: the wrist target runs along the circle towards the side's limit.
class WristCircleGenerator {
 public:
  void Start(const WristCircle& circle, const Eigen::Vector3d& p_A_wrist);
  // side: +1 left, -1 right. Returns the wrist target.
  Eigen::Vector3d Step(const Eigen::Vector3d& p_A_wrist, int side, double rate, double dt,
                       double tolerance);
  bool reached() const { return reached_; }
  double target_azimuth() const { return azimuth_; }

 private:
  WristCircle circle_;
  double azimuth_ = 0;
  bool reached_ = false;
};

// ARM_WRIST_POSITION: the wrist to where its circle meets the segment from A to the object
// (clamped to the limits). Without an object the target holds.
class WristPositionGenerator {
 public:
  void Start(const WristCircle& circle, const Eigen::Vector3d& p_A_wrist);
  Eigen::Vector3d Step(const Eigen::Vector3d& p_A_wrist,
                       const std::optional<Eigen::Vector3d>& p_A_object, double rate, double dt,
                       double azimuth_tolerance, double position_tolerance);
  bool reached() const { return reached_; }
  double goal_azimuth() const { return goal_; }

 private:
  WristCircle circle_;
  double azimuth_ = 0, goal_ = 0;
  bool has_goal_ = false;
  bool reached_ = false;
};

// ARM_WRIST_ADJUST_HEIGHT: wrist above the grasp (grasp height + offset, not below a minimum)
// on the grasp's bearing, as close to A's axis as allowed. Straight-line, rate-limited.
class WristHeightGenerator {
 public:
  void Start(const Eigen::Vector3d& p_A_wrist) { target_ = p_A_wrist; }
  Eigen::Vector3d Step(const Eigen::Vector3d& p_A_wrist,
                       const std::optional<Eigen::Vector3d>& p_A_grasp, double above_grasp,
                       double min_radius, double min_height, double speed, double dt,
                       double tolerance);
  bool reached() const { return reached_; }
  const Eigen::Vector3d& goal() const { return goal_; }

 private:
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  bool has_goal_ = false;
  bool reached_ = false;
};

// ---------------------------------------------------------------- arm: end-effector (5, 6, 7)

// ARM_EE_HEIGHT_ROLL: the camera looks outwards along the wrist's azimuth, `down` below the
// horizon (this sets the end-effector's height about the wrist), level (zero roll).
class EeHeightRollGenerator {
 public:
  // Returns R_AC desired (camera optical frame).
  Eigen::Matrix3d Step(const Eigen::Vector3d& p_A_wrist, double down, const Eigen::Matrix3d& R_AC,
                       double tolerance);
  bool reached() const { return reached_; }

 private:
  bool reached_ = false;
};

// ARM_EE_LOOK_BACK: the view sweeps a horizontal circle about the wrist from the wrist's
// azimuth towards the back on the given side, by `angle`.
class EeLookBackGenerator {
 public:
  void Start(const Eigen::Vector3d& p_A_wrist, int side, double angle);
  Eigen::Matrix3d Step(double down, double rate, double dt, const Eigen::Matrix3d& R_AC,
                       double tolerance);
  bool reached() const { return reached_; }
  double yaw() const { return yaw_; }

 private:
  double yaw_ = 0, end_ = 0;
  bool reached_ = false;
};

// Home posture (all joints): reached when every joint is within tolerance and slow.
bool PostureReached(const Eigen::Matrix<double, 7, 1>& q, const Eigen::Matrix<double, 7, 1>& qd,
                    const Eigen::Matrix<double, 7, 1>& q_des, unsigned joint_mask, double tolerance,
                    double speed_tolerance);

// ARM_GRASP_POSE: tool-centre trajectory in W, a straight line from the start to the pre-grasp
// (orientation slerped to the grasp's over the first 70 % of it, so the hand arrives turned),
// then to the grasp at half speed (both fractions: SetPathShape). A start more than rise_first
// below the pre-grasp first rises straight up to its height: the crouch for a low grasp leaves
// the hand a few centimetres above a tall box, and a straight line to a top-down pre-grasp swept
// the turning fingers through its top edge (sag_0041, sag_0118). With settling on, the final
// approach waits at the pre-grasp until the tool is there (Settle()): an impedance-tracked tool
// lags its reference, and starting the approach from behind cuts the corner into the object.
class GraspPoseGenerator {
 public:
  void Start(const Eigen::Isometry3d& X_W_start, const Eigen::Vector3d& p_W_pregrasp,
             const Eigen::Isometry3d& X_W_grasp, bool settle_at_pregrasp = false);
  // turn_until: fraction of the way to the pre-grasp by which the hand has turned;
  // final_speed_fraction: speed of the final approach relative to the first leg's.
  void SetPathShape(double turn_until, double final_speed_fraction, double rise_first = 1e9) {
    turn_until_ = turn_until;
    final_speed_fraction_ = final_speed_fraction;
    rise_first_ = rise_first;
  }
  // Moves the pre-grasp and the grasp by delta (W), keeping the progress along the path: the
  // closed-loop reach's correction of a target that moved a little.
  void Shift(const Eigen::Vector3d& delta) {
    pregrasp_ += delta;
    grasp_.translation() += delta;
  }
  // Advances along the path (speed m/s) and returns the desired tool-centre pose in W and its
  // linear velocity.
  Eigen::Isometry3d Step(double speed, double dt, Eigen::Vector3d* v_W_des);
  // While waiting at the pre-grasp: releases the final approach once the tool is within the
  // tolerances of the pre-grasp pose, or after max_wait s.
  void Settle(const Eigen::Isometry3d& X_W_tool, double position_tolerance,
              double orientation_tolerance, double max_wait, double dt);
  void UpdateReached(const Eigen::Isometry3d& X_W_tool, double position_tolerance,
                     double orientation_tolerance);
  bool reached() const { return reached_; }
  bool at_pregrasp() const { return s_ >= 1.0; }
  bool rises_first() const { return (rise_to_ - start_.translation()).norm() > 0; }
  bool waiting() const { return waiting_; }
  Eigen::Vector3d p_W_grasp() const { return grasp_.translation(); }

 private:
  Eigen::Isometry3d start_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d grasp_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d pregrasp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rise_to_ = Eigen::Vector3d::Zero();  // the first leg's corner (start if none)
  double s_ = 0;  // 0..1 start -> (rise_to ->) pre-grasp, 1..2 pre-grasp -> grasp
  double turn_until_ = 0.7;
  double final_speed_fraction_ = 0.5;
  double rise_first_ = 1e9;
  bool settle_ = false;
  bool waiting_ = false;
  double waited_ = 0;
  bool reached_ = false;
};

// Gripper frame G of grasp_t (x approach, y closing, z finger axis) to the arm's
// end-effector/tool orientation (z out of the flange = approach, x = opening axis).
Eigen::Matrix3d ToolRotationFromGrasp(const Eigen::Matrix3d& R_WG);

// ---------------------------------------------------------------- base

struct BaseTwist {
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
};

// BASE_MAINTAIN_POSE: hold the planar position and yaw the base had at Start.
class MaintainPoseGenerator {
 public:
  void Start(const Eigen::Isometry3d& X_WB);
  BaseTwist Step(const Eigen::Isometry3d& X_WB, double kp, double max_speed, double max_yaw_rate,
                 double tolerance, double yaw_tolerance);
  bool reached() const { return reached_; }

 private:
  Eigen::Vector3d p_W_ = Eigen::Vector3d::Zero();
  double yaw_ = 0;
  bool reached_ = false;
};

// BASE_ROTATE_YAW_PI: turn the base by pi (positive yaw) from its yaw at Start.
class RotateYawPiGenerator {
 public:
  void Start(const Eigen::Isometry3d& X_WB);
  BaseTwist Step(const Eigen::Isometry3d& X_WB, double kp, double max_yaw_rate, double tolerance);
  bool reached() const { return reached_; }
  double turned() const { return turned_; }

 private:
  double last_yaw_ = 0, turned_ = 0;
  bool reached_ = false;
};

// Geometry of the object relative to the end-effector in the base xy plane.
struct EeObjectGeometry {
  double distance = 0;   // m
  double yaw_error = 0;  // rad, bearing of the object from the EE (0 = straight ahead of B)
};
EeObjectGeometry ComputeEeObject(const Eigen::Vector3d& p_B_ee, const Eigen::Vector3d& p_B_object);

// BASE_MOVE_FORWARD_DISTANCE: forward speed from the EE-object distance error.
BaseTwist MoveForwardDistance(double distance, double set_distance, double kp, double max_speed,
                              double max_backward_speed, double tolerance, bool* reached);
// BASE_ROTATE_YAW_AS_EE: yaw rate from the EE's yaw error to the object.
BaseTwist RotateYawAsEe(double yaw_error, double kp, double max_yaw_rate, double tolerance,
                        bool* reached);
// BASE_MOVE_FORWARD_GRASP: walk until the pre-grasp is between min_reach and reach of A in the
// base xy plane (forward when too far, backward when too close: the arm cannot fold onto it),
// turning until its bearing from A is within max_bearing.
BaseTwist MoveForwardGrasp(const Eigen::Vector3d& p_A_pregrasp, double min_reach, double reach,
                           double kp, double max_speed, double max_backward_speed, double tolerance,
                           double yaw_kp, double max_yaw_rate, double max_bearing, bool* reached);

// BASE_ADJUST_PITCH: the stance that brings a grasp `grasp_height` above the ground within the
// arm's reach. From the trunk's nominal height the arm cannot reach below about 0.2 m, so a
// grasp lower than crouch_below gets the crouched height and a nose-down pitch (rad, + = down)
// growing with the missing height. body_height 0 = the trunk controller's nominal.
struct GraspStance {
  double body_height = 0;
  double pitch = 0;
};
GraspStance AdjustPitch(double grasp_height, double crouch_below, double crouch_height,
                        double pitch_per_metre, double max_pitch);

}  // namespace quadsag::arm_control
