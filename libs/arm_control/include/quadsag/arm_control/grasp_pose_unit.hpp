#pragma once
// ARM_GRASP_POSE: pose impedance of the tool centre on all joints along the grasp path
// (GraspPoseGenerator), restarted whenever the command's grasp moves, or shifted when the same
// grasp moved as a whole by at most grasp_shift_distance (the closed-loop reach's correction).
#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/config.hpp"
#include "quadsag/arm_control/generators.hpp"
#include "quadsag/arm_control/torque_laws.hpp"

namespace quadsag::arm_control {

class GraspPoseUnit final : public ArmUnit {
 public:
  // The path shape and the pose impedance gains come from `config`, once.
  explicit GraspPoseUnit(const ArmControlConfig& config);
  void Start(const ArmContext& ctx) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;
  const GraspPoseGenerator& generator() const { return generator_; }

 private:
  GraspPoseGenerator generator_;
  PoseImpedanceGains gains_;
  // The grasp the path was planned for; far away = none yet (the next Step plans one).
  Eigen::Vector3d started_for_ = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d started_pregrasp_ = Eigen::Vector3d::Constant(1e9);
  Eigen::Quaterniond started_quat_ = Eigen::Quaterniond::Identity();
};

}  // namespace quadsag::arm_control
