#include "quadsag/arm_control/generators.hpp"

#include <algorithm>
#include <cmath>

#include "quadsag/arm_control/torque_laws.hpp"

namespace quadsag::arm_control {

double WrapAngle(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

double YawOf(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

double PitchOf(const Eigen::Matrix3d& R) {
  return std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
}

Eigen::Vector3d StepToward(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                           double max_step) {
  const Eigen::Vector3d d = to - from;
  const double n = d.norm();
  return n <= max_step ? to : Eigen::Vector3d(from + d * (max_step / n));
}

double StepToward(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

Eigen::Matrix3d LevelCameraRotation(double yaw, double down) {
  const Eigen::Vector3d z(std::cos(down) * std::cos(yaw), std::cos(down) * std::sin(yaw),
                          -std::sin(down));
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Eigen::Vector3d WristCircle::Point(double azimuth) const {
  return {radius * std::cos(azimuth), radius * std::sin(azimuth), height};
}

double WristCircle::Clamp(double azimuth) const {
  return std::clamp(WrapAngle(azimuth), right_limit, left_limit);
}

// ---------------------------------------------------------------- wrist circle

void WristCircleGenerator::Start(const WristCircle& circle, const Eigen::Vector3d& p_A_wrist) {
  circle_ = circle;
  azimuth_ = circle.Clamp(WristCircle::Azimuth(p_A_wrist));
  reached_ = false;
}

Eigen::Vector3d WristCircleGenerator::Step(const Eigen::Vector3d& p_A_wrist, int side, double rate,
                                           double dt, double tolerance) {
  const double limit = side >= 0 ? circle_.left_limit : circle_.right_limit;
  azimuth_ = StepToward(azimuth_, limit, rate * dt);
  const double measured = WristCircle::Azimuth(p_A_wrist);
  reached_ = std::abs(WrapAngle(measured - limit)) <= tolerance;
  return circle_.Point(azimuth_);
}

// ---------------------------------------------------------------- wrist position

void WristPositionGenerator::Start(const WristCircle& circle, const Eigen::Vector3d& p_A_wrist) {
  circle_ = circle;
  azimuth_ = circle.Clamp(WristCircle::Azimuth(p_A_wrist));
  goal_ = azimuth_;
  has_goal_ = false;
  reached_ = false;
}

Eigen::Vector3d WristPositionGenerator::Step(const Eigen::Vector3d& p_A_wrist,
                                             const std::optional<Eigen::Vector3d>& p_A_object,
                                             double rate, double dt, double azimuth_tolerance,
                                             double position_tolerance) {
  if (p_A_object && p_A_object->head<2>().norm() > 1e-6) {
    // The circle is centred on A's axis, so it meets the segment A -> object on its bearing.
    goal_ = circle_.Clamp(WristCircle::Azimuth(*p_A_object));
    has_goal_ = true;
  }
  azimuth_ = StepToward(azimuth_, goal_, rate * dt);
  const Eigen::Vector3d target = circle_.Point(azimuth_);
  reached_ = has_goal_ &&
             std::abs(WrapAngle(WristCircle::Azimuth(p_A_wrist) - goal_)) <= azimuth_tolerance &&
             (p_A_wrist - circle_.Point(goal_)).norm() <= position_tolerance;
  return target;
}

// ---------------------------------------------------------------- wrist height

Eigen::Vector3d WristHeightGenerator::Step(const Eigen::Vector3d& p_A_wrist,
                                           const std::optional<Eigen::Vector3d>& p_A_grasp,
                                           double above_grasp, double min_radius, double min_height,
                                           double speed, double dt, double tolerance) {
  if (p_A_grasp) {
    const double bearing = WristCircle::Azimuth(*p_A_grasp);
    goal_ = Eigen::Vector3d(min_radius * std::cos(bearing), min_radius * std::sin(bearing),
                            std::max(p_A_grasp->z() + above_grasp, min_height));
    has_goal_ = true;
  }
  if (has_goal_) target_ = StepToward(target_, goal_, speed * dt);
  reached_ = has_goal_ && (p_A_wrist - goal_).norm() <= tolerance;
  return target_;
}

// ---------------------------------------------------------------- end-effector

Eigen::Matrix3d EeHeightRollGenerator::Step(const Eigen::Vector3d& p_A_wrist, double down,
                                            const Eigen::Matrix3d& R_AC, double tolerance) {
  const Eigen::Matrix3d R_des = LevelCameraRotation(WristCircle::Azimuth(p_A_wrist), down);
  reached_ = OrientationError(R_des, R_AC).norm() <= tolerance;
  return R_des;
}

void EeLookBackGenerator::Start(const Eigen::Vector3d& p_A_wrist, int side, double angle) {
  yaw_ = WristCircle::Azimuth(p_A_wrist);
  end_ = yaw_ + (side >= 0 ? angle : -angle);
  reached_ = false;
}

Eigen::Matrix3d EeLookBackGenerator::Step(double down, double rate, double dt,
                                          const Eigen::Matrix3d& R_AC, double tolerance) {
  yaw_ = StepToward(yaw_, end_, rate * dt);
  const Eigen::Matrix3d R_des = LevelCameraRotation(yaw_, down);
  reached_ = yaw_ == end_ && OrientationError(R_des, R_AC).norm() <= tolerance;
  return R_des;
}

bool PostureReached(const Eigen::Matrix<double, 7, 1>& q, const Eigen::Matrix<double, 7, 1>& qd,
                    const Eigen::Matrix<double, 7, 1>& q_des, unsigned joint_mask, double tolerance,
                    double speed_tolerance) {
  for (int i = 0; i < 7; ++i) {
    if (!(joint_mask & (1u << i))) continue;
    if (std::abs(q[i] - q_des[i]) > tolerance || std::abs(qd[i]) > speed_tolerance) return false;
  }
  return true;
}

// ---------------------------------------------------------------- grasp

Eigen::Matrix3d ToolRotationFromGrasp(const Eigen::Matrix3d& R_WG) {
  Eigen::Matrix3d R;
  R.col(0) = R_WG.col(1);  // opening axis = closing direction
  R.col(1) = R_WG.col(2);
  R.col(2) = R_WG.col(0);  // out of the flange = approach
  return R;
}

void GraspPoseGenerator::Start(const Eigen::Isometry3d& X_W_start,
                               const Eigen::Vector3d& p_W_pregrasp,
                               const Eigen::Isometry3d& X_W_grasp, bool settle_at_pregrasp) {
  start_ = X_W_start;
  pregrasp_ = p_W_pregrasp;
  grasp_ = X_W_grasp;
  rise_to_ = start_.translation();
  if (p_W_pregrasp.z() - rise_to_.z() > rise_first_) rise_to_.z() = p_W_pregrasp.z();
  s_ = 0;
  settle_ = settle_at_pregrasp;
  waiting_ = false;
  waited_ = 0;
  reached_ = false;
}

Eigen::Isometry3d GraspPoseGenerator::Step(double speed, double dt, Eigen::Vector3d* v_W_des) {
  // The first leg is start -> rise_to -> pre-grasp (rise_to = start without a rise), by length.
  const Eigen::Vector3d& p0 = start_.translation();
  const double rise = (rise_to_ - p0).norm();
  const double first_length = rise + (pregrasp_ - rise_to_).norm();
  const double final_length = (grasp_.translation() - pregrasp_).norm();
  const bool first_leg = s_ < 1.0;
  const double length = first_leg ? first_length : final_length;
  const double leg_speed = first_leg ? speed : final_speed_fraction_ * speed;  // slower last bit
  if (!waiting_ && s_ < 2.0) {
    s_ = length < 1e-6 ? std::floor(s_) + 1.0 : s_ + leg_speed * dt / length;
    if (first_leg && s_ >= 1.0 && settle_) {
      s_ = 1.0;
      waiting_ = true;
    }
  }
  s_ = std::min(s_, 2.0);
  // The segment the path is on and the fraction u along it.
  Eigen::Vector3d a = pregrasp_, b = grasp_.translation();
  double u = s_ - 1.0;
  if (s_ < 1.0) {
    const double d = s_ * first_length;
    if (rise == 0) {
      a = p0, b = pregrasp_, u = s_;
    } else if (d < rise) {
      a = p0, b = rise_to_, u = d / rise;
    } else {
      const double l = first_length - rise;
      a = rise_to_, b = pregrasp_, u = l > 1e-9 ? (d - rise) / l : 1.0;
    }
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = a + u * (b - a);
  const Eigen::Quaterniond q0(start_.linear()), q1(grasp_.linear());
  X.linear() = q0.slerp(std::min(s_ / turn_until_, 1.0), q1).toRotationMatrix();
  if (v_W_des != nullptr) {
    const double l2 = (b - a).norm();
    *v_W_des = (waiting_ || s_ >= 2.0 || l2 < 1e-6) ? Eigen::Vector3d::Zero()
                                                    : Eigen::Vector3d((b - a) / l2 * leg_speed);
  }
  return X;
}

void GraspPoseGenerator::Settle(const Eigen::Isometry3d& X_W_tool, double position_tolerance,
                                double orientation_tolerance, double max_wait, double dt) {
  if (!waiting_) return;
  waited_ += dt;
  const bool there =
      (X_W_tool.translation() - pregrasp_).norm() <= position_tolerance &&
      OrientationError(grasp_.linear(), X_W_tool.linear()).norm() <= orientation_tolerance;
  if (there || waited_ >= max_wait) waiting_ = false;
}

void GraspPoseGenerator::UpdateReached(const Eigen::Isometry3d& X_W_tool, double position_tolerance,
                                       double orientation_tolerance) {
  reached_ = s_ >= 2.0 &&
             (X_W_tool.translation() - grasp_.translation()).norm() <= position_tolerance &&
             OrientationError(grasp_.linear(), X_W_tool.linear()).norm() <= orientation_tolerance;
}

// ---------------------------------------------------------------- base

void MaintainPoseGenerator::Start(const Eigen::Isometry3d& X_WB) {
  p_W_ = X_WB.translation();
  yaw_ = YawOf(X_WB.linear());
  reached_ = false;
}

BaseTwist MaintainPoseGenerator::Step(const Eigen::Isometry3d& X_WB, double kp, double max_speed,
                                      double max_yaw_rate, double tolerance, double yaw_tolerance) {
  BaseTwist t;
  Eigen::Vector3d e_W = p_W_ - X_WB.translation();
  e_W.z() = 0;
  Eigen::Vector3d v_B = X_WB.linear().transpose() * (kp * e_W);
  v_B.z() = 0;
  if (v_B.norm() > max_speed) v_B *= max_speed / v_B.norm();
  t.v_B = v_B;
  const double e_yaw = WrapAngle(yaw_ - YawOf(X_WB.linear()));
  t.w_B.z() = std::clamp(kp * e_yaw, -max_yaw_rate, max_yaw_rate);
  reached_ = e_W.norm() <= tolerance && std::abs(e_yaw) <= yaw_tolerance;
  return t;
}

void RotateYawPiGenerator::Start(const Eigen::Isometry3d& X_WB) {
  last_yaw_ = YawOf(X_WB.linear());
  turned_ = 0;
  reached_ = false;
}

BaseTwist RotateYawPiGenerator::Step(const Eigen::Isometry3d& X_WB, double kp, double max_yaw_rate,
                                     double tolerance) {
  const double yaw = YawOf(X_WB.linear());
  turned_ += WrapAngle(yaw - last_yaw_);  // unwrapped: the goal is exactly +pi
  last_yaw_ = yaw;
  const double e = M_PI - turned_;
  BaseTwist t;
  t.w_B.z() = std::clamp(kp * e, -max_yaw_rate, max_yaw_rate);
  reached_ = std::abs(e) <= tolerance;
  return t;
}

EeObjectGeometry ComputeEeObject(const Eigen::Vector3d& p_B_ee, const Eigen::Vector3d& p_B_object) {
  const Eigen::Vector2d d = (p_B_object - p_B_ee).head<2>();
  return {d.norm(), std::atan2(d.y(), d.x())};
}

BaseTwist MoveForwardDistance(double distance, double set_distance, double kp, double max_speed,
                              double max_backward_speed, double tolerance, bool* reached) {
  BaseTwist t;
  const double e = distance - set_distance;
  t.v_B.x() = std::clamp(kp * e, -max_backward_speed, max_speed);
  *reached = std::abs(e) <= tolerance;
  return t;
}

BaseTwist RotateYawAsEe(double yaw_error, double kp, double max_yaw_rate, double tolerance,
                        bool* reached) {
  BaseTwist t;
  t.w_B.z() = std::clamp(kp * yaw_error, -max_yaw_rate, max_yaw_rate);
  *reached = std::abs(yaw_error) <= tolerance;
  return t;
}

BaseTwist MoveForwardGrasp(const Eigen::Vector3d& p_A_pregrasp, double min_reach, double reach,
                           double kp, double max_speed, double max_backward_speed, double tolerance,
                           double yaw_kp, double max_yaw_rate, double max_bearing, bool* reached) {
  BaseTwist t;
  const double r = p_A_pregrasp.head<2>().norm();
  double e = 0;  // signed distance outside [min_reach, reach]
  if (r > reach) e = r - reach;
  if (r < min_reach) e = r - min_reach;
  t.v_B.x() = std::clamp(kp * e, -max_backward_speed, max_speed);
  // Face the grasp too: the arm reaches far less to the side, and the pitch only helps ahead.
  const double bearing = r > 1e-6 ? std::atan2(p_A_pregrasp.y(), p_A_pregrasp.x()) : 0.0;
  t.w_B.z() = std::clamp(yaw_kp * bearing, -max_yaw_rate, max_yaw_rate);
  *reached = e <= tolerance && e >= -tolerance && std::abs(bearing) <= max_bearing;
  return t;
}

GraspStance AdjustPitch(double grasp_height, double crouch_below, double crouch_height,
                        double pitch_per_metre, double max_pitch) {
  GraspStance s;
  const double missing = crouch_below - grasp_height;  // > 0: the grasp is low
  if (missing <= 0) return s;
  s.body_height = crouch_height;
  s.pitch = std::clamp(missing * pitch_per_metre, 0.0, max_pitch);
  return s;
}

}  // namespace quadsag::arm_control
