#pragma once
// Joint-space units of either group: a posture (ARM_HOME_POSTURE, ARM_LOOK_NEAR) and the joint
// hold every group falls back to.
#include "quadsag/arm_control/arm_unit.hpp"

namespace quadsag::arm_control {

// Joint PD to a fixed posture on the groups it owns.
class PostureUnit final : public ArmUnit {
 public:
  // bit: the unit's SAG_COMMAND bit; posture: its joint targets (from the config).
  PostureUnit(int32_t bit, const ArmVector& posture) : bit_(bit), posture_(posture) {}
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  // Completion is checked whenever the bit is on, owning or not: on joints 1-4, and on all
  // joints once it owns joints 5-7 too. Its bit or 0.
  int32_t CheckReached(const ArmContext& ctx, bool owns_lower) const;
  const ArmVector& posture() const { return posture_; }

 private:
  int32_t bit_;
  ArmVector posture_;
};

// Joint PD to where the joints were when the group fell back to it.
class JointHoldUnit final : public ArmUnit {
 public:
  void Acquire(const ArmContext& ctx, JointGroup group) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  const ArmVector& hold_q() const { return hold_q_; }

 private:
  ArmVector hold_q_ = ArmVector::Zero();
};

}  // namespace quadsag::arm_control
