#pragma once
// The base units: each active SAG_COMMAND base bit adds its twist (in B) to BASE_COMMAND, in
// the order of kBaseUnitBits; BASE_ADJUST_PITCH sets the stance instead. Each reports its
// completion bit. Unlike the arm's joint groups there is no arbitration: the twists sum.
#include <array>
#include <cstdint>

#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/generators.hpp"

namespace quadsag::arm_control {

struct BaseContext {
  const ArmControlConfig& config;
  const model::ArmModel& arm;
  const ArmTick& tick;
  const sag_command_t& sag;
  const EeObjectGeometry& ee_object;  // valid with tick.p_W_object
};

struct BaseUnitOutput {
  BaseTwist& twist;     // the sum of the units' twists so far
  GraspStance& stance;  // nominal unless BASE_ADJUST_PITCH runs
};

inline void AddTwist(const BaseTwist& t, BaseUnitOutput& out) {
  out.twist.v_B += t.v_B;
  out.twist.w_B += t.w_B;
}

class BaseUnit {
 public:
  virtual ~BaseUnit() = default;
  virtual void Start(const BaseContext& /*ctx*/) {}
  // Whether the tick has what the unit needs (an object, a grasp); else it does not run.
  virtual bool Ready(const BaseContext& /*ctx*/) const { return true; }
  // One tick: adds to out; returns whether the unit's goal is reached.
  virtual bool Step(const BaseContext& ctx, BaseUnitOutput& out) = 0;

 protected:
  BaseUnit() = default;
  BaseUnit(const BaseUnit&) = default;
  BaseUnit& operator=(const BaseUnit&) = default;
};

enum class BaseUnitId : uint8_t {
  kMaintainPose,
  kRotateYawPi,
  kMoveForwardDistance,
  kRotateYawAsEe,
  kMoveForwardGrasp,
  kAdjustPitch,
};

struct BaseUnitBit {
  int32_t bit;
  BaseUnitId unit;
};
// The order the twists are summed in.
inline constexpr std::array<BaseUnitBit, 6> kBaseUnitBits{{
    {sag_command_t::BASE_MAINTAIN_POSE, BaseUnitId::kMaintainPose},
    {sag_command_t::BASE_ROTATE_YAW_PI, BaseUnitId::kRotateYawPi},
    {sag_command_t::BASE_MOVE_FORWARD_DISTANCE, BaseUnitId::kMoveForwardDistance},
    {sag_command_t::BASE_ROTATE_YAW_AS_EE, BaseUnitId::kRotateYawAsEe},
    {sag_command_t::BASE_MOVE_FORWARD_GRASP, BaseUnitId::kMoveForwardGrasp},
    {sag_command_t::BASE_ADJUST_PITCH, BaseUnitId::kAdjustPitch},
}};

// BASE_MAINTAIN_POSE: hold the planar pose of the start.
class MaintainPoseUnit final : public BaseUnit {
 public:
  void Start(const BaseContext& ctx) override { generator_.Start(ctx.tick.X_WB); }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;

 private:
  MaintainPoseGenerator generator_;
};

// BASE_ROTATE_YAW_PI: turn by pi from the start.
class RotateYawPiUnit final : public BaseUnit {
 public:
  void Start(const BaseContext& ctx) override { generator_.Start(ctx.tick.X_WB); }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;
  const RotateYawPiGenerator& generator() const { return generator_; }

 private:
  RotateYawPiGenerator generator_;
};

// BASE_MOVE_FORWARD_DISTANCE: the end-effector to the command's distance from the object.
class MoveForwardDistanceUnit final : public BaseUnit {
 public:
  bool Ready(const BaseContext& ctx) const override { return ctx.tick.p_W_object.has_value(); }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;
};

// BASE_ROTATE_YAW_AS_EE: the base turns the end-effector's bearing error to the object away.
class RotateYawAsEeUnit final : public BaseUnit {
 public:
  bool Ready(const BaseContext& ctx) const override { return ctx.tick.p_W_object.has_value(); }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;
};

// BASE_MOVE_FORWARD_GRASP: the command's pre-grasp into the arm's workspace.
class MoveForwardGraspUnit final : public BaseUnit {
 public:
  bool Ready(const BaseContext& ctx) const override { return ctx.sag.has_grasp; }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;
};

// BASE_ADJUST_PITCH: the stance (trunk height, pitch) that brings the grasp within reach.
class AdjustPitchUnit final : public BaseUnit {
 public:
  bool Ready(const BaseContext& ctx) const override { return ctx.sag.has_grasp; }
  bool Step(const BaseContext& ctx, BaseUnitOutput& out) override;
};

}  // namespace quadsag::arm_control
