#include "quadsag/arm_control/config.hpp"

namespace quadsag::arm_control {

servoing::IbvsOptions ServoConfig::Options() const {
  servoing::IbvsOptions o;
  o.gain = gain;
  o.pinv_damping = pinv_damping;
  o.max_joint_rate = max_joint_rate;
  o.max_target_lead = max_target_lead;
  o.default_depth = default_depth;
  o.mapping = feature_space_mapping ? servoing::JointMapping::kFeatureSpace
                                    : servoing::JointMapping::kTwistSpace;
  return o;
}

bool ArmControlConfig::IsValid(std::string* error) const {
  if (wrist_right_limit >= wrist_left_limit) {
    *error = "wrist_right_limit must be below wrist_left_limit";
    return false;
  }
  if (min_grip_force > max_grip_force) {
    *error = "min_grip_force must not exceed max_grip_force";
    return false;
  }
  if (min_reach >= workspace_reach) {
    *error = "min_reach must be below workspace_reach";
    return false;
  }
  if (!home_q.allFinite() || !near_q.allFinite()) {
    *error = "home_q and near_q must be finite";
    return false;
  }
  return true;
}

bool LoadArmControlConfig(const std::string& file, ArmControlConfig* config, std::string* error) {
  return config::LoadYamlFile(file, config, error);
}

}  // namespace quadsag::arm_control
