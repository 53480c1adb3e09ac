#pragma once
// The gripper: the command from SAG_COMMAND's gripper mode (not arbitrated: no joint group), and
// whether it holds an object (HeldObjectDetector, options from the config).
#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_control/config.hpp"
#include "quadsag/arm_control/held_object.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::arm_control {

class GripperUnit {
 public:
  explicit GripperUnit(const ArmControlConfig& config);
  // Sets the gripper fields of c; `opening` is the measured opening (m).
  void Command(double opening, const sag_command_t& sag, arm_command_t* c) const;
  // One tick of the held-object detection (closing: the command sent).
  bool UpdateHeld(bool closing, double opening, double force);
  const HeldObjectDetector& held() const { return held_; }

 private:
  double open_opening_, default_force_, min_force_, max_force_, width_margin_, dt_;
  HeldObjectOptions held_options_;
  HeldObjectDetector held_;
};

}  // namespace quadsag::arm_control
