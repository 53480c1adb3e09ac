// The arbiter's priority table: the order of each joint group, one unit per bit and group, the
// joint hold as fallback, and the grasp pose only with a grasp.
#include "quadsag/arm_control/arbiter.hpp"

#include <gtest/gtest.h>

#include <set>

namespace quadsag::arm_control {
namespace {

using Cmd = sag_command_t;
constexpr int32_t kAllArmBits =
    int32_t{Cmd::ARM_HOME_POSTURE} | Cmd::ARM_WRIST_CIRCLE | Cmd::ARM_WRIST_POSITION |
    Cmd::ARM_EE_HEIGHT_ROLL | Cmd::ARM_EE_LOOK_BACK | Cmd::ARM_VISUAL_SERVOING |
    Cmd::ARM_WRIST_ADJUST_HEIGHT | Cmd::ARM_GRASP_POSE | Cmd::ARM_LOOK_NEAR;

// Resolved at compile time: the table is data the compiler can evaluate.
static_assert(OwnerOf(JointGroup::kUpper, 0) == ArmUnitId::kJointHold);
static_assert(OwnerOf(JointGroup::kLower, int32_t{Cmd::ARM_VISUAL_SERVOING} |
                                              Cmd::ARM_HOME_POSTURE) == ArmUnitId::kVisualServoing);

TEST(ArbiterTest, NoUnitFallsBackToJointHold) {
  EXPECT_EQ(OwnerOf(JointGroup::kUpper, 0), ArmUnitId::kJointHold);
  EXPECT_EQ(OwnerOf(JointGroup::kLower, 0), ArmUnitId::kJointHold);
  // Bits no unit has.
  EXPECT_EQ(OwnerOf(JointGroup::kUpper, 1 << 20), ArmUnitId::kJointHold);
  EXPECT_EQ(OwnerOf(JointGroup::kLower, 1 << 20), ArmUnitId::kJointHold);
}

// Removing the owner's bit, one at a time from all bits, hands the group to the next unit.
TEST(ArbiterTest, PriorityOrderOfEachGroup) {
  const std::vector<ArmUnitId> upper = {ArmUnitId::kGraspPose,     ArmUnitId::kWristAdjustHeight,
                                        ArmUnitId::kWristPosition, ArmUnitId::kWristCircle,
                                        ArmUnitId::kLookNear,      ArmUnitId::kHomePosture,
                                        ArmUnitId::kWristHold,     ArmUnitId::kWristHold,
                                        ArmUnitId::kWristHold,     ArmUnitId::kJointHold};
  const std::vector<int32_t> upper_bits = {
      Cmd::ARM_GRASP_POSE,      Cmd::ARM_WRIST_ADJUST_HEIGHT, Cmd::ARM_WRIST_POSITION,
      Cmd::ARM_WRIST_CIRCLE,    Cmd::ARM_LOOK_NEAR,           Cmd::ARM_HOME_POSTURE,
      Cmd::ARM_VISUAL_SERVOING, Cmd::ARM_EE_LOOK_BACK,        Cmd::ARM_EE_HEIGHT_ROLL};
  int32_t units = kAllArmBits;
  for (std::size_t i = 0; i < upper.size(); ++i) {
    EXPECT_EQ(OwnerOf(JointGroup::kUpper, units), upper[i]) << i;
    if (i < upper_bits.size()) units &= ~upper_bits[i];
  }
  EXPECT_EQ(units, 0);

  const std::vector<ArmUnitId> lower = {ArmUnitId::kGraspPose,  ArmUnitId::kVisualServoing,
                                        ArmUnitId::kEeLookBack, ArmUnitId::kEeHeightRoll,
                                        ArmUnitId::kLookNear,   ArmUnitId::kHomePosture,
                                        ArmUnitId::kJointHold};
  const std::vector<int32_t> lower_bits = {Cmd::ARM_GRASP_POSE,   Cmd::ARM_VISUAL_SERVOING,
                                           Cmd::ARM_EE_LOOK_BACK, Cmd::ARM_EE_HEIGHT_ROLL,
                                           Cmd::ARM_LOOK_NEAR,    Cmd::ARM_HOME_POSTURE};
  // The wrist units do not take joints 5-7.
  units = kAllArmBits;
  for (std::size_t i = 0; i < lower.size(); ++i) {
    EXPECT_EQ(OwnerOf(JointGroup::kLower, units), lower[i]) << i;
    if (i < lower_bits.size()) units &= ~lower_bits[i];
  }
  EXPECT_EQ(units, int32_t{Cmd::ARM_WRIST_CIRCLE} | Cmd::ARM_WRIST_POSITION |
                       Cmd::ARM_WRIST_ADJUST_HEIGHT);
}

TEST(ArbiterTest, EachBitMapsToExactlyOneUnitPerGroup) {
  for (int bit = 0; bit < 31; ++bit) {
    const int32_t b = int32_t{1} << bit;
    for (JointGroup g : {JointGroup::kUpper, JointGroup::kLower}) {
      std::set<ArmUnitId> units;
      int entries = 0;
      for (const ArbiterEntry& e : kArmPriority)
        if (e.group == g && (e.bits & b) != 0) {
          units.insert(e.unit);
          ++entries;
        }
      EXPECT_LE(entries, 1) << "bit " << b;
      // Alone, a bit is owned by its entry's unit or (no entry) the hold.
      const ArmUnitId owner = OwnerOf(g, b);
      if (entries == 1)
        EXPECT_EQ(owner, *units.begin());
      else
        EXPECT_EQ(owner, ArmUnitId::kJointHold);
    }
  }
  // Every command bit has exactly one unit, and every unit with a bit is in the table.
  int32_t seen = 0;
  for (const ArmUnitBit& u : kArmUnitBits) {
    EXPECT_EQ(seen & u.bit, 0) << u.bit;
    seen |= u.bit;
    bool in_table = false;
    for (const ArbiterEntry& e : kArmPriority) in_table |= e.unit == u.unit && (e.bits & u.bit);
    EXPECT_TRUE(in_table) << u.bit;
  }
  EXPECT_EQ(seen, kAllArmBits);
}

TEST(ArbiterTest, GraspPoseNeedsAGrasp) {
  const int32_t units = int32_t{Cmd::ARM_GRASP_POSE} | Cmd::ARM_VISUAL_SERVOING;
  EXPECT_EQ(OwnerOf(JointGroup::kUpper, ArbitratedUnits(units, true)), ArmUnitId::kGraspPose);
  EXPECT_EQ(OwnerOf(JointGroup::kLower, ArbitratedUnits(units, true)), ArmUnitId::kGraspPose);
  EXPECT_EQ(OwnerOf(JointGroup::kUpper, ArbitratedUnits(units, false)), ArmUnitId::kWristHold);
  EXPECT_EQ(OwnerOf(JointGroup::kLower, ArbitratedUnits(units, false)), ArmUnitId::kVisualServoing);
}

TEST(ArbiterTest, ModesOfTheOwners) {
  EXPECT_EQ(UpperModeOf(ArmUnitId::kWristCircle), UpperMode::kWristImpedance);
  EXPECT_EQ(UpperModeOf(ArmUnitId::kWristHold), UpperMode::kWristHold);
  EXPECT_EQ(UpperModeOf(ArmUnitId::kLookNear), UpperMode::kHome);
  EXPECT_EQ(UpperModeOf(ArmUnitId::kGraspPose), UpperMode::kPose);
  EXPECT_EQ(UpperModeOf(ArmUnitId::kJointHold), UpperMode::kJointHold);
  EXPECT_EQ(LowerModeOf(ArmUnitId::kEeLookBack), LowerMode::kEeImpedance);
  EXPECT_EQ(LowerModeOf(ArmUnitId::kVisualServoing), LowerMode::kServo);
  EXPECT_EQ(LowerModeOf(ArmUnitId::kHomePosture), LowerMode::kHome);
  EXPECT_EQ(LowerModeOf(ArmUnitId::kGraspPose), LowerMode::kPose);
  EXPECT_EQ(LowerModeOf(ArmUnitId::kJointHold), LowerMode::kJointHold);
}

}  // namespace
}  // namespace quadsag::arm_control
