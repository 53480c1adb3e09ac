#pragma once
// Who owns each joint group this tick: a priority table over the SAG_COMMAND arm unit bits.
// The first entry of a group whose bits are on owns it; with none, the joint hold does.
//   joints 1-4: grasp pose > wrist adjust height > wrist position > wrist circle > look near >
//               home posture > wrist hold (an end-effector unit alone) > joint hold
//   joints 5-7: grasp pose > visual servoing > EE look back > EE height roll > look near >
//               home posture > joint hold
// The grasp pose needs a grasp in the command (ArbitratedUnits clears its bit without one).
#include <array>
#include <cstdint>

#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::arm_control {

enum class ArmUnitId : uint8_t {
  kGraspPose,
  kWristAdjustHeight,
  kWristPosition,
  kWristCircle,
  kLookNear,
  kHomePosture,
  kWristHold,
  kVisualServoing,
  kEeLookBack,
  kEeHeightRoll,
  kJointHold,
};

// The control law of a group, coarser than the owner (reported, and a change restarts holds).
enum class UpperMode { kJointHold, kHome, kWristImpedance, kWristHold, kPose };
enum class LowerMode { kJointHold, kHome, kServo, kEeImpedance, kPose };

struct ArbiterEntry {
  int32_t bits;  // SAG_COMMAND arm unit bits, any of which selects the unit
  ArmUnitId unit;
  JointGroup group;
};

namespace detail {
using C = sag_command_t;
inline constexpr int32_t kEeBits =
    int32_t{C::ARM_VISUAL_SERVOING} | int32_t{C::ARM_EE_LOOK_BACK} | int32_t{C::ARM_EE_HEIGHT_ROLL};
}  // namespace detail

// In priority order within each group.
inline constexpr std::array<ArbiterEntry, 13> kArmPriority{{
    {detail::C::ARM_GRASP_POSE, ArmUnitId::kGraspPose, JointGroup::kUpper},
    {detail::C::ARM_WRIST_ADJUST_HEIGHT, ArmUnitId::kWristAdjustHeight, JointGroup::kUpper},
    {detail::C::ARM_WRIST_POSITION, ArmUnitId::kWristPosition, JointGroup::kUpper},
    {detail::C::ARM_WRIST_CIRCLE, ArmUnitId::kWristCircle, JointGroup::kUpper},
    {detail::C::ARM_LOOK_NEAR, ArmUnitId::kLookNear, JointGroup::kUpper},
    {detail::C::ARM_HOME_POSTURE, ArmUnitId::kHomePosture, JointGroup::kUpper},
    // The wrist is held where it was while an end-effector unit runs alone.
    {detail::kEeBits, ArmUnitId::kWristHold, JointGroup::kUpper},
    {detail::C::ARM_GRASP_POSE, ArmUnitId::kGraspPose, JointGroup::kLower},
    {detail::C::ARM_VISUAL_SERVOING, ArmUnitId::kVisualServoing, JointGroup::kLower},
    {detail::C::ARM_EE_LOOK_BACK, ArmUnitId::kEeLookBack, JointGroup::kLower},
    {detail::C::ARM_EE_HEIGHT_ROLL, ArmUnitId::kEeHeightRoll, JointGroup::kLower},
    {detail::C::ARM_LOOK_NEAR, ArmUnitId::kLookNear, JointGroup::kLower},
    {detail::C::ARM_HOME_POSTURE, ArmUnitId::kHomePosture, JointGroup::kLower},
}};
inline constexpr ArmUnitId kFallbackUnit = ArmUnitId::kJointHold;

// The unit of each SAG_COMMAND arm bit (started on the bit's rising edge, owner or not).
struct ArmUnitBit {
  int32_t bit;
  ArmUnitId unit;
};
inline constexpr std::array<ArmUnitBit, 9> kArmUnitBits{{
    {detail::C::ARM_HOME_POSTURE, ArmUnitId::kHomePosture},
    {detail::C::ARM_WRIST_CIRCLE, ArmUnitId::kWristCircle},
    {detail::C::ARM_WRIST_POSITION, ArmUnitId::kWristPosition},
    {detail::C::ARM_EE_HEIGHT_ROLL, ArmUnitId::kEeHeightRoll},
    {detail::C::ARM_EE_LOOK_BACK, ArmUnitId::kEeLookBack},
    {detail::C::ARM_VISUAL_SERVOING, ArmUnitId::kVisualServoing},
    {detail::C::ARM_WRIST_ADJUST_HEIGHT, ArmUnitId::kWristAdjustHeight},
    {detail::C::ARM_GRASP_POSE, ArmUnitId::kGraspPose},
    {detail::C::ARM_LOOK_NEAR, ArmUnitId::kLookNear},
}};

constexpr int32_t ArbitratedUnits(int32_t arm_units, bool has_grasp) {
  return has_grasp ? arm_units : arm_units & ~int32_t{detail::C::ARM_GRASP_POSE};
}

constexpr ArmUnitId OwnerOf(JointGroup group, int32_t arbitrated_units) {
  for (const ArbiterEntry& e : kArmPriority)
    if (e.group == group && (arbitrated_units & e.bits) != 0) return e.unit;
  return kFallbackUnit;
}

constexpr UpperMode UpperModeOf(ArmUnitId unit) {
  switch (unit) {
    case ArmUnitId::kGraspPose:
      return UpperMode::kPose;
    case ArmUnitId::kWristAdjustHeight:
    case ArmUnitId::kWristPosition:
    case ArmUnitId::kWristCircle:
      return UpperMode::kWristImpedance;
    case ArmUnitId::kLookNear:
    case ArmUnitId::kHomePosture:
      return UpperMode::kHome;
    case ArmUnitId::kWristHold:
      return UpperMode::kWristHold;
    default:
      return UpperMode::kJointHold;
  }
}

constexpr LowerMode LowerModeOf(ArmUnitId unit) {
  switch (unit) {
    case ArmUnitId::kGraspPose:
      return LowerMode::kPose;
    case ArmUnitId::kVisualServoing:
      return LowerMode::kServo;
    case ArmUnitId::kEeLookBack:
    case ArmUnitId::kEeHeightRoll:
      return LowerMode::kEeImpedance;
    case ArmUnitId::kLookNear:
    case ArmUnitId::kHomePosture:
      return LowerMode::kHome;
    default:
      return LowerMode::kJointHold;
  }
}

}  // namespace quadsag::arm_control
