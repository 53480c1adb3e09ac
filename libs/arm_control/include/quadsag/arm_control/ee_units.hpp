#pragma once
// Units of joints 5-7: the visual servoing (IBVS targets sent as joint PD) and the two
// end-effector orientation impedance modes.
#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/generators.hpp"
#include "quadsag/servoing/ibvs.hpp"

namespace quadsag::arm_control {

// End-effector orientation impedance on joints 5-7 towards the camera orientation R_AC_des.
void ApplyEeOrientation(const ArmContext& ctx, const Eigen::Matrix3d& R_AC_des, ArmUnitOutput& out);

// ARM_VISUAL_SERVOING: the target centred in the image by joints 5-7; without a fresh detection
// the joint targets hold.
class VisualServoingUnit final : public ArmUnit {
 public:
  explicit VisualServoingUnit(const ServoConfig& config) : servo_(config.Options()) {}
  void Acquire(const ArmContext& ctx, JointGroup group) override;
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override { return reached_; }
  const servoing::WristServo& servo() const { return servo_; }

 private:
  servoing::WristServo servo_;
  int32_t reached_ = 0;
};

// ARM_EE_LOOK_BACK: the view sweeps towards the back on the command's side.
class EeLookBackUnit final : public ArmUnit {
 public:
  void Start(const ArmContext& ctx) override;
  void SideChanged(const ArmContext& ctx) override { Start(ctx); }
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;
  const EeLookBackGenerator& generator() const { return generator_; }

 private:
  EeLookBackGenerator generator_;
};

// ARM_EE_HEIGHT_ROLL: the camera level, looking out along the wrist's azimuth.
class EeHeightRollUnit final : public ArmUnit {
 public:
  void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) override;
  int32_t Reached() const override;

 private:
  EeHeightRollGenerator generator_;
};

}  // namespace quadsag::arm_control
