#pragma once
// The whole robot: trunk, four legs and the arm, for the floating-base quantities the
// locomotion controller needs (feet in the world, total mass and centre of mass).
#include <array>

#include "quadsag/model/arm_model.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/model/leg_model.hpp"

namespace quadsag::model {

// 12 leg joints, leg-major in LF, RF, LH, RH order, each HAA, HFE, KFE.
using LegJointVector = Eigen::Matrix<double, 3 * kLegCount, 1>;
using FootPositions = std::array<Eigen::Vector3d, kLegCount>;

class RobotModel {
 public:
  explicit RobotModel(const RobotDescription& desc);

  const ArmModel& arm() const { return arm_; }
  ArmModel& mutable_arm() { return arm_; }
  const LegModel& leg(LegId id) const { return legs_[static_cast<int>(id)]; }

  // Foot centres in W for a base pose X_WB.
  FootPositions FootPositionsInWorld(const Eigen::Isometry3d& X_WB, const LegJointVector& q) const;
  FootPositions FootPositionsInBase(const LegJointVector& q) const;
  // Trunk + legs + arm (incl. gripper and any object payload).
  double total_mass() const;
  // p_BCom of the whole robot at the given joint angles.
  Eigen::Vector3d CenterOfMass(const LegJointVector& q_legs, const ArmVector& q_arm) const;
  LegJointVector home_leg_q() const;

 private:
  ArmModel arm_;
  std::array<LegModel, kLegCount> legs_;
  MassProperties trunk_;
};

}  // namespace quadsag::model
