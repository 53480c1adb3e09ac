#include "quadsag/locomotion/config.hpp"

namespace quadsag::locomotion {

bool TrunkControllerConfig::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  const BaseGainsConfig& b = base;
  if ((b.kp_position.array() < 0).any() || (b.kd_position.array() < 0).any() ||
      (b.kp_orientation.array() < 0).any() || (b.kd_orientation.array() < 0).any()) {
    return fail("base gains must be non-negative");
  }
  if (qp.min_normal_force >= qp.max_normal_force) {
    return fail("qp.min_normal_force must be below qp.max_normal_force");
  }
  if (limits.min_height >= limits.max_height) {
    return fail("limits.min_height must be below limits.max_height");
  }
  if (limits.nominal_height < limits.min_height || limits.nominal_height > limits.max_height) {
    return fail("limits.nominal_height must lie within [min_height, max_height]");
  }
  if (safety.fall_height >= limits.min_height) {
    return fail("safety.fall_height must be below limits.min_height");
  }
  return true;
}

bool LoadTrunkControllerConfig(const std::string& path, TrunkControllerConfig* config,
                               std::string* error) {
  return config::LoadYamlFile(path, config, error);
}

}  // namespace quadsag::locomotion
