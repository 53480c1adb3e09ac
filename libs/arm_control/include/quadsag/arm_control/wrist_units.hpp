#pragma once
// Units of joints 1-4 under the wrist's Cartesian impedance (joints 1, 2, 4; joint 3 held by
// joint PD): one per wrist mode, and the wrist hold used while an end-effector unit runs alone.
#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/generators.hpp"

namespace quadsag::arm_control {

// Wrist impedance towards target_A on joints 1, 2, 4 and joint 3 held at q3.
void ApplyWristImpedance(const ArmContext& ctx, const Eigen::Vector3d& target_A, double q3,
                         ArmUnitOutput& out);

// ARM_WRIST_ADJUST_HEIGHT: the wrist above the grasp (WristHeightGenerator).
class WristAdjustHeightUnit final : public ArmUnit {
 public:
  void Start(const ArmContext& ctx) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;
  const WristHeightGenerator& generator() const { return generator_; }

 private:
  WristHeightGenerator generator_;
};

// ARM_WRIST_POSITION: the wrist on its circle towards the object (WristPositionGenerator).
class WristPositionUnit final : public ArmUnit {
 public:
  void Start(const ArmContext& ctx) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;
  const WristPositionGenerator& generator() const { return generator_; }

 private:
  WristPositionGenerator generator_;
};

// ARM_WRIST_CIRCLE: the wrist along the search circle to the side's limit.
class WristCircleUnit final : public ArmUnit {
 public:
  void Start(const ArmContext& ctx) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;
  const WristCircleGenerator& generator() const { return generator_; }

 private:
  WristCircleGenerator generator_;
};

// An end-effector unit alone: the wrist (and joint 3) held where they were when it took over.
class WristHoldUnit final : public ArmUnit {
 public:
  void Acquire(const ArmContext& ctx, JointGroup group) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  const Eigen::Vector3d& hold_A() const { return hold_A_; }

 private:
  Eigen::Vector3d hold_A_ = Eigen::Vector3d::Zero();
  double q3_ = 0;
};

}  // namespace quadsag::arm_control
