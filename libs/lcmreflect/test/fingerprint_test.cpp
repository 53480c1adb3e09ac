// The fingerprints lcmreflect computes from lcmtypes/*.lcm equal lcm-gen's getHash().
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bt_transition_t.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/camera_intrinsics_t.hpp"
#include "quadsag/detection_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/detector_target_t.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/grasp_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/leg_command_t.hpp"
#include "quadsag/object_truth_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/sim_control_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::lcmreflect {
namespace {

TypeRegistry LoadProjectTypes() {
  TypeRegistry registry;
  registry.AddDirectory(std::string(QUADSAG_SOURCE_DIR) + "/lcmtypes");
  registry.Finalize();
  return registry;
}

template <typename Message>
void ExpectFingerprint(const TypeRegistry& registry, const std::string& name,
                       std::set<std::string>& checked) {
  const StructDef* type = registry.FindByName("quadsag." + name);
  ASSERT_NE(type, nullptr) << name;
  EXPECT_EQ(registry.Fingerprint(*type), static_cast<uint64_t>(Message::getHash())) << name;
  EXPECT_EQ(registry.FindByFingerprint(static_cast<uint64_t>(Message::getHash())), type) << name;
  checked.insert(type->full_name);
}

TEST(FingerprintTest, EveryProjectTypeMatchesLcmGen) {
  const TypeRegistry registry = LoadProjectTypes();
  std::set<std::string> checked;
  ExpectFingerprint<quadsag::arm_command_t>(registry, "arm_command_t", checked);
  ExpectFingerprint<quadsag::arm_status_t>(registry, "arm_status_t", checked);
  ExpectFingerprint<quadsag::base_command_t>(registry, "base_command_t", checked);
  ExpectFingerprint<quadsag::bt_status_t>(registry, "bt_status_t", checked);
  ExpectFingerprint<quadsag::bt_transition_t>(registry, "bt_transition_t", checked);
  ExpectFingerprint<quadsag::camera_frame_t>(registry, "camera_frame_t", checked);
  ExpectFingerprint<quadsag::camera_intrinsics_t>(registry, "camera_intrinsics_t", checked);
  ExpectFingerprint<quadsag::detection_t>(registry, "detection_t", checked);
  ExpectFingerprint<quadsag::detections_t>(registry, "detections_t", checked);
  ExpectFingerprint<quadsag::detector_target_t>(registry, "detector_target_t", checked);
  ExpectFingerprint<quadsag::estop_t>(registry, "estop_t", checked);
  ExpectFingerprint<quadsag::grasp_candidates_t>(registry, "grasp_candidates_t", checked);
  ExpectFingerprint<quadsag::grasp_request_t>(registry, "grasp_request_t", checked);
  ExpectFingerprint<quadsag::grasp_t>(registry, "grasp_t", checked);
  ExpectFingerprint<quadsag::heartbeat_t>(registry, "heartbeat_t", checked);
  ExpectFingerprint<quadsag::leg_command_t>(registry, "leg_command_t", checked);
  ExpectFingerprint<quadsag::object_truth_t>(registry, "object_truth_t", checked);
  ExpectFingerprint<quadsag::robot_state_t>(registry, "robot_state_t", checked);
  ExpectFingerprint<quadsag::sag_command_t>(registry, "sag_command_t", checked);
  ExpectFingerprint<quadsag::sim_control_t>(registry, "sim_control_t", checked);
  ExpectFingerprint<quadsag::sim_truth_t>(registry, "sim_truth_t", checked);
  // A new .lcm file without a line above fails here, so no type goes unchecked.
  for (const StructDef* type : registry.Types()) {
    EXPECT_TRUE(checked.count(type->full_name)) << type->full_name << " is not checked";
  }
}

TEST(FingerprintTest, BaseHashIgnoresStructNameButNotMemberNames) {
  TypeRegistry registry;
  registry.AddText(
      "struct a_t { int32_t x; }\nstruct b_t { int32_t x; }\n"
      "struct c_t { int32_t y; }\nstruct d_t { int64_t x; }\n",
      "inline");
  registry.Finalize();
  const auto fingerprint = [&](const char* name) {
    return registry.Fingerprint(*registry.FindByName(name));
  };
  EXPECT_EQ(fingerprint("a_t"), fingerprint("b_t"));
  EXPECT_NE(fingerprint("a_t"), fingerprint("c_t"));
  EXPECT_NE(fingerprint("a_t"), fingerprint("d_t"));
}

}  // namespace
}  // namespace quadsag::lcmreflect
