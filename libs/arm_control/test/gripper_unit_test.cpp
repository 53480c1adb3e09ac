// The gripper unit: the command of each SAG_COMMAND gripper mode, and the held-object detection
// with the config's options.
#include "quadsag/arm_control/gripper_unit.hpp"

#include <gtest/gtest.h>

namespace quadsag::arm_control {
namespace {

TEST(GripperUnitTest, CommandOfEachMode) {
  ArmControlConfig k;
  GripperUnit gripper(k);
  sag_command_t sag{};
  arm_command_t c{};
  gripper.Command(0.03, sag, &c);  // none: hold where the fingers are
  EXPECT_EQ(c.gripper_mode, int8_t{arm_command_t::GRIPPER_HOLD});
  EXPECT_DOUBLE_EQ(c.gripper_opening, 0.03);
  sag.gripper_mode = arm_command_t::GRIPPER_OPEN;
  gripper.Command(0.03, sag, &c);
  EXPECT_DOUBLE_EQ(c.gripper_opening, k.gripper_open_opening);
  sag.gripper_mode = arm_command_t::GRIPPER_CLOSE;
  sag.gripper_force = 0;
  gripper.Command(0.03, sag, &c);
  EXPECT_DOUBLE_EQ(c.gripper_force, k.default_grip_force);
  sag.gripper_force = 1000;
  gripper.Command(0.03, sag, &c);
  EXPECT_DOUBLE_EQ(c.gripper_force, k.max_grip_force);
  sag.gripper_mode = arm_command_t::GRIPPER_POSITION;
  sag.has_grasp = true;
  sag.grasp.width = 0.05;
  gripper.Command(0.03, sag, &c);
  EXPECT_DOUBLE_EQ(c.gripper_opening, 0.05 + k.grasp_width_margin);
  sag.grasp.width = 0.08;  // wider than the hand opens
  gripper.Command(0.03, sag, &c);
  EXPECT_DOUBLE_EQ(c.gripper_opening, k.gripper_open_opening);
}

TEST(GripperUnitTest, HeldOnceTheClosingFingersSettleOnAnObject) {
  ArmControlConfig k;
  GripperUnit gripper(k);
  int ticks = 0;
  while (!gripper.UpdateHeld(true, 0.04, 5.0) && ticks < 1000) ++ticks;
  // settle_time at dt, within a tick.
  EXPECT_NEAR(ticks * k.dt, k.grip_settle_time, 1.5 * k.dt);
  EXPECT_TRUE(gripper.held().holding());
  EXPECT_FALSE(gripper.UpdateHeld(false, 0.04, 0.0));  // opened: released
  // Stalled below the stall force: not held.
  for (int i = 0; i < 1000; ++i)
    EXPECT_FALSE(gripper.UpdateHeld(true, 0.04, 0.5 * k.grip_stall_force));
}

}  // namespace
}  // namespace quadsag::arm_control
