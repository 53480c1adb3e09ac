#include "quadsag/arm_control/gripper_unit.hpp"

#include <algorithm>

namespace quadsag::arm_control {

GripperUnit::GripperUnit(const ArmControlConfig& config)
    : open_opening_(config.gripper_open_opening),
      default_force_(config.default_grip_force),
      min_force_(config.min_grip_force),
      max_force_(config.max_grip_force),
      width_margin_(config.grasp_width_margin),
      dt_(config.dt) {
  held_options_.min_opening = config.object_min_opening;
  held_options_.settle_time = config.grip_settle_time;
  held_options_.settle_speed = config.grip_settle_speed;
  held_options_.min_force = config.grip_stall_force;
}

void GripperUnit::Command(double opening, const sag_command_t& sag, arm_command_t* c) const {
  c->gripper_mode = arm_command_t::GRIPPER_HOLD;
  c->gripper_opening = std::clamp(opening, 0.0, open_opening_);
  c->gripper_force = 0;
  switch (sag.gripper_mode) {
    case arm_command_t::GRIPPER_OPEN:
      c->gripper_mode = arm_command_t::GRIPPER_OPEN;
      c->gripper_opening = open_opening_;
      break;
    case arm_command_t::GRIPPER_CLOSE:
      c->gripper_mode = arm_command_t::GRIPPER_CLOSE;
      c->gripper_opening = 0;
      c->gripper_force = std::clamp(sag.gripper_force > 0 ? sag.gripper_force : default_force_,
                                    min_force_, max_force_);
      break;
    case arm_command_t::GRIPPER_POSITION:
      // SAG_COMMAND carries no opening: open to the grasp's width plus a margin.
      c->gripper_mode = arm_command_t::GRIPPER_POSITION;
      c->gripper_opening = sag.has_grasp
                               ? std::clamp(sag.grasp.width + width_margin_, 0.0, open_opening_)
                               : open_opening_;
      break;
    default:
      break;
  }
}

bool GripperUnit::UpdateHeld(bool closing, double opening, double force) {
  return held_.Update(closing, opening, force, dt_, held_options_);
}

}  // namespace quadsag::arm_control
