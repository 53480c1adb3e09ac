// Messages encoded by the lcm-gen C++ code decode, through lcmreflect, to every value put in.
#include "quadsag/lcmreflect/decoder.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "message_filler.hpp"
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

namespace quadsag {
using lcmreflect::test_support::Filler;

// Declaration order of each .lcm file; sizes of variable arrays chosen to be non-trivial.
void Fill(Filler& f, camera_intrinsics_t& m) {
  f.V(m.width), f.V(m.height), f.V(m.fx), f.V(m.fy), f.V(m.cx), f.V(m.cy);
}
void Fill(Filler& f, detection_t& m) {
  f.V(m.class_name), f.V(m.class_id), f.V(m.confidence), f.V(m.box), f.V(m.center_px);
}
void Fill(Filler& f, grasp_t& m) {
  f.V(m.p_W_tcp), f.V(m.quat_WG), f.V(m.p_W_pregrasp), f.V(m.width), f.V(m.score);
}
void Fill(Filler& f, bt_transition_t& m) {
  f.V(m.node_uid), f.V(m.node_path), f.V(m.previous), f.V(m.current);
}
void Fill(Filler& f, object_truth_t& m) {
  f.V(m.name), f.V(m.class_name), f.V(m.p_W), f.V(m.quat_W), f.V(m.v_W), f.V(m.gripper_contacts);
  f.Bool(m.static_object);
}
void Fill(Filler& f, arm_command_t& m) {
  f.V(m.utime), f.V(m.tau_ff), f.V(m.q_des), f.V(m.qd_des), f.V(m.kp), f.V(m.kd);
  f.V(m.gripper_mode), f.V(m.gripper_opening), f.V(m.gripper_force);
}
void Fill(Filler& f, arm_status_t& m) {
  f.V(m.utime), f.V(m.sag_sequence), f.V(m.p_B_wrist), f.V(m.p_B_ee), f.V(m.quat_B_ee);
  f.V(m.p_W_ee), f.Bool(m.target_visible), f.V(m.image_error_px), f.V(m.image_error_norm);
  f.V(m.ee_object_distance), f.V(m.yaw_error), f.V(m.active_arm_units), f.V(m.active_base_units);
  f.V(m.reached), f.Bool(m.at_left_limit), f.Bool(m.at_right_limit), f.V(m.gripper_opening);
  f.Bool(m.object_in_gripper), f.V(m.mode);
}
void Fill(Filler& f, base_command_t& m) {
  f.V(m.utime), f.V(m.gait), f.V(m.v_B), f.V(m.w_B), f.V(m.body_height), f.V(m.roll);
  f.V(m.pitch);
}
void Fill(Filler& f, bt_status_t& m) {
  f.V(m.utime), f.V(m.tick), f.V(m.tree_id), f.V(m.phase), f.V(m.root_status);
  f.Count(m.num_transitions, 3), f.V(m.transitions, 3);
}
void Fill(Filler& f, camera_frame_t& m) {
  f.V(m.utime), f.V(m.frame_id), f.V(m.color_intrinsics), f.V(m.color_encoding);
  f.Count(m.color_size, 300), f.Bytes(m.color, 300), f.V(m.depth_intrinsics);
  f.V(m.depth_encoding), f.Count(m.depth_size, 8), f.Bytes(m.depth, 8), f.V(m.depth_min);
  f.V(m.depth_max), f.V(m.p_BC), f.V(m.quat_BC), f.V(m.p_WC), f.V(m.quat_WC);
}
void Fill(Filler& f, detections_t& m) {
  f.V(m.utime), f.V(m.frame_id), f.V(m.image_width), f.V(m.image_height), f.V(m.target_class);
  f.Count(m.num_detections, 3), f.V(m.detections, 3), f.Bool(m.has_target);
  f.V(m.target_index), f.V(m.track_id), f.V(m.frames_since_seen), f.V(m.target_center_norm);
  f.Bool(m.target_3d_valid), f.V(m.target_depth), f.V(m.p_C_target), f.V(m.p_W_target);
  f.V(m.processing_time_ms);
}
void Fill(Filler& f, detector_target_t& m) {
  f.V(m.utime), f.V(m.class_name);
}
void Fill(Filler& f, grasp_candidates_t& m) {
  f.V(m.utime), f.V(m.request_id), f.V(m.frame_utime), f.Bool(m.success);
  f.V(m.failure_reason), f.Count(m.num_grasps, 2), f.V(m.grasps, 2), f.V(m.compute_time_ms);
}
void Fill(Filler& f, grasp_request_t& m) {
  f.V(m.utime), f.V(m.request_id), f.V(m.target_class), f.V(m.frame_utime), f.Bool(m.use_box);
  f.V(m.box), f.V(m.max_grasps);
}
void Fill(Filler& f, heartbeat_t& m) {
  f.V(m.utime), f.V(m.wall_utime), f.V(m.process), f.V(m.host), f.V(m.pid), f.V(m.state);
  f.V(m.detail), f.V(m.ticks), f.V(m.overruns), f.V(m.period_mean_us), f.V(m.period_max_us);
  f.V(m.compute_mean_us), f.V(m.compute_p99_us), f.V(m.compute_max_us);
  f.Count(m.num_counters, 4), f.V(m.counter_names, 4), f.V(m.counter_values, 4);
}
void Fill(Filler& f, leg_command_t& m) {
  f.V(m.utime), f.V(m.tau_ff), f.V(m.q_des), f.V(m.qd_des), f.V(m.kp), f.V(m.kd);
}
void Fill(Filler& f, robot_state_t& m) {
  f.V(m.utime), f.V(m.p_WB), f.V(m.quat_WB), f.V(m.v_WB_W), f.V(m.w_WB_B), f.V(m.imu_accel_B);
  f.V(m.imu_gyro_B), f.V(m.leg_q), f.V(m.leg_qd), f.V(m.leg_tau), f.Bools(m.foot_contact);
  f.V(m.foot_force), f.V(m.arm_q), f.V(m.arm_qd), f.V(m.arm_tau), f.V(m.gripper_opening);
  f.V(m.gripper_force), f.V(m.leg_mode), f.V(m.arm_mode);
}
void Fill(Filler& f, sag_command_t& m) {
  f.V(m.utime), f.V(m.sequence), f.V(m.arm_units), f.V(m.base_units), f.V(m.gait), f.V(m.side);
  f.V(m.ee_object_distance), f.Bool(m.has_grasp), f.V(m.grasp), f.V(m.gripper_mode);
  f.V(m.gripper_force);
}
void Fill(Filler& f, estop_t& m) { f.V(m.utime), f.V(m.command), f.V(m.source), f.V(m.reason); }
void Fill(Filler& f, sim_control_t& m) {
  f.V(m.utime), f.V(m.command), f.V(m.scenario_path), f.V(m.body), f.V(m.p_W), f.V(m.quat_W);
  f.V(m.v_W), f.V(m.w_W), f.V(m.force_W), f.V(m.duration);
}
void Fill(Filler& f, sim_truth_t& m) {
  f.V(m.utime), f.V(m.p_WB), f.V(m.quat_WB), f.V(m.v_WB_W), f.Count(m.num_objects, 2);
  f.V(m.objects, 2), f.V(m.target_name), f.Bool(m.object_lifted), f.Bool(m.object_held);
  f.V(m.target_lift), f.Bool(m.robot_fallen), f.Bool(m.paused), f.V(m.scenario);
}

}  // namespace quadsag

namespace quadsag::lcmreflect {
namespace {

TypeRegistry LoadProjectTypes() {
  TypeRegistry registry;
  registry.AddDirectory(std::string(QUADSAG_SOURCE_DIR) + "/lcmtypes");
  registry.Finalize();
  return registry;
}

template <typename Message>
std::vector<uint8_t> Encode(const Message& message) {
  std::vector<uint8_t> buffer(static_cast<size_t>(message.getEncodedSize()));
  EXPECT_EQ(message.encode(buffer.data(), 0, static_cast<int>(buffer.size())),
            static_cast<int>(buffer.size()));
  return buffer;
}

void ExpectLeavesEqual(const std::vector<Field>& fields,
                       const std::vector<test_support::ExpectedLeaf>& expected,
                       const std::string& type) {
  ASSERT_EQ(fields.size(), expected.size()) << type;
  std::set<std::string> names;
  for (size_t i = 0; i < fields.size(); ++i) {
    const Field& field = fields[i];
    const test_support::ExpectedLeaf& leaf = expected[i];
    EXPECT_TRUE(names.insert(field.name).second) << type << ": duplicate " << field.name;
    ASSERT_EQ(field.kind, leaf.kind) << type << "." << field.name;
    switch (leaf.kind) {
      case FieldKind::kInteger:
      case FieldKind::kBoolean:
        EXPECT_EQ(field.integer, leaf.integer) << type << "." << field.name;
        break;
      case FieldKind::kFloat:
      case FieldKind::kDouble:
        EXPECT_EQ(field.real, leaf.real) << type << "." << field.name;  // bit-exact
        break;
      case FieldKind::kString:
        EXPECT_EQ(field.text, leaf.text) << type << "." << field.name;
        break;
      case FieldKind::kBytes:
        EXPECT_EQ(field.integer, leaf.integer) << type << "." << field.name;
        if (field.bytes_included) {
          EXPECT_EQ(field.text, leaf.text) << type << "." << field.name;
        }
        break;
    }
  }
}

template <typename Message>
DecodedMessage RoundTrip(const TypeRegistry& registry, const std::string& name,
                         std::set<std::string>& checked, const DecodeOptions& options = {}) {
  Message message{};
  Filler filler;
  Fill(filler, message);
  const std::vector<uint8_t> bytes = Encode(message);
  DecodedMessage decoded;
  try {
    decoded = Decode(registry, bytes.data(), bytes.size(), options);
  } catch (const DecodeError& error) {
    ADD_FAILURE() << name << ": " << error.what();
    return decoded;
  }
  EXPECT_EQ(decoded.type, registry.FindByName("quadsag." + name));
  EXPECT_EQ(decoded.bytes_used, bytes.size()) << name;
  ExpectLeavesEqual(decoded.fields, filler.expected(), name);
  checked.insert("quadsag." + name);
  return decoded;
}

const Field* FindField(const DecodedMessage& message, const std::string& name) {
  for (const Field& field : message.fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

TEST(DecoderTest, EveryProjectTypeRoundTrips) {
  const TypeRegistry registry = LoadProjectTypes();
  std::set<std::string> checked;
  RoundTrip<quadsag::arm_command_t>(registry, "arm_command_t", checked);
  RoundTrip<quadsag::arm_status_t>(registry, "arm_status_t", checked);
  RoundTrip<quadsag::base_command_t>(registry, "base_command_t", checked);
  RoundTrip<quadsag::bt_status_t>(registry, "bt_status_t", checked);
  RoundTrip<quadsag::bt_transition_t>(registry, "bt_transition_t", checked);
  RoundTrip<quadsag::camera_frame_t>(registry, "camera_frame_t", checked);
  RoundTrip<quadsag::camera_intrinsics_t>(registry, "camera_intrinsics_t", checked);
  RoundTrip<quadsag::detection_t>(registry, "detection_t", checked);
  RoundTrip<quadsag::detections_t>(registry, "detections_t", checked);
  RoundTrip<quadsag::detector_target_t>(registry, "detector_target_t", checked);
  RoundTrip<quadsag::estop_t>(registry, "estop_t", checked);
  RoundTrip<quadsag::grasp_candidates_t>(registry, "grasp_candidates_t", checked);
  RoundTrip<quadsag::grasp_request_t>(registry, "grasp_request_t", checked);
  RoundTrip<quadsag::grasp_t>(registry, "grasp_t", checked);
  RoundTrip<quadsag::heartbeat_t>(registry, "heartbeat_t", checked);
  RoundTrip<quadsag::leg_command_t>(registry, "leg_command_t", checked);
  RoundTrip<quadsag::object_truth_t>(registry, "object_truth_t", checked);
  RoundTrip<quadsag::robot_state_t>(registry, "robot_state_t", checked);
  RoundTrip<quadsag::sag_command_t>(registry, "sag_command_t", checked);
  RoundTrip<quadsag::sim_control_t>(registry, "sim_control_t", checked);
  RoundTrip<quadsag::sim_truth_t>(registry, "sim_truth_t", checked);
  for (const StructDef* type : registry.Types()) {
    EXPECT_TRUE(checked.count(type->full_name)) << type->full_name << " is not round-tripped";
  }
}

TEST(DecoderTest, FlattenedNamesAreRowMajorWithNesting) {
  const TypeRegistry registry = LoadProjectTypes();
  std::set<std::string> checked;
  const DecodedMessage detections = RoundTrip<detections_t>(registry, "detections_t", checked);
  ASSERT_FALSE(detections.fields.empty());
  EXPECT_EQ(detections.fields[0].name, "utime");
  const Field* box = FindField(detections, "detections[2].box[3]");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->kind, FieldKind::kDouble);
  EXPECT_NE(FindField(detections, "detections[0].class_name"), nullptr);
  EXPECT_EQ(FindField(detections, "detections[3].box[0]"), nullptr);
  const DecodedMessage heartbeat = RoundTrip<heartbeat_t>(registry, "heartbeat_t", checked);
  EXPECT_NE(FindField(heartbeat, "counter_names[3]"), nullptr);
  EXPECT_NE(FindField(heartbeat, "counter_values[0]"), nullptr);
}

TEST(DecoderTest, LargeByteArraysAreLengthOnlyUnlessAsked) {
  const TypeRegistry registry = LoadProjectTypes();
  std::set<std::string> checked;
  const DecodedMessage skipped = RoundTrip<camera_frame_t>(registry, "camera_frame_t", checked);
  const Field* color = FindField(skipped, "color");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->kind, FieldKind::kBytes);
  EXPECT_EQ(color->integer, 300);
  EXPECT_FALSE(color->bytes_included);
  EXPECT_EQ(FieldValueText(*color), "");
  const Field* depth = FindField(skipped, "depth");
  ASSERT_NE(depth, nullptr);
  EXPECT_TRUE(depth->bytes_included);
  EXPECT_EQ(FieldValueText(*depth).size(), 16u);

  DecodeOptions all;
  all.include_all_bytes = true;
  const DecodedMessage full = RoundTrip<camera_frame_t>(registry, "camera_frame_t", checked, all);
  color = FindField(full, "color");
  ASSERT_NE(color, nullptr);
  EXPECT_TRUE(color->bytes_included);
  EXPECT_EQ(color->text.size(), 300u);
}

template <typename Message>
std::vector<uint8_t> FilledBytes() {
  Message message{};
  Filler filler;
  Fill(filler, message);
  return Encode(message);
}

TEST(DecoderTest, EveryTruncationIsAClearError) {
  const TypeRegistry registry = LoadProjectTypes();
  const std::vector<uint8_t> bytes = FilledBytes<detections_t>();
  for (size_t size = 0; size < bytes.size(); ++size) {
    try {
      Decode(registry, bytes.data(), size);
      ADD_FAILURE() << "no error at size " << size;
    } catch (const DecodeError& error) {
      EXPECT_EQ(error.reason(), DecodeError::Reason::kTruncated) << size << ": " << error.what();
      EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos);
    }
  }
}

TEST(DecoderTest, UnknownFingerprintAndWrongTypeAreErrors) {
  const TypeRegistry registry = LoadProjectTypes();
  std::vector<uint8_t> bytes = FilledBytes<robot_state_t>();
  bytes[3] ^= 0x40;
  try {
    Decode(registry, bytes.data(), bytes.size());
    ADD_FAILURE() << "no error";
  } catch (const DecodeError& error) {
    EXPECT_EQ(error.reason(), DecodeError::Reason::kUnknownFingerprint);
    EXPECT_NE(std::string(error.what()).find("unknown fingerprint 0x"), std::string::npos);
  }
  bytes[3] ^= 0x40;
  const StructDef* heartbeat = registry.FindByName("quadsag.heartbeat_t");
  ASSERT_NE(heartbeat, nullptr);
  try {
    DecodeAs(registry, *heartbeat, bytes.data(), bytes.size());
    ADD_FAILURE() << "no error";
  } catch (const DecodeError& error) {
    EXPECT_EQ(error.reason(), DecodeError::Reason::kWrongType);
  }
}

TEST(DecoderTest, ArraySizeOutOfRangeIsAnError) {
  const TypeRegistry registry = LoadProjectTypes();
  std::vector<uint8_t> bytes = FilledBytes<heartbeat_t>();
  // Offset of num_counters: the fixed-size fields and the three strings before it.
  heartbeat_t message{};
  Filler filler;
  Fill(filler, message);
  int counter_offset = 8 + 8 + 8 + (4 + static_cast<int>(message.process.size()) + 1) +
                       (4 + static_cast<int>(message.host.size()) + 1) + 4 + 1 +
                       (4 + static_cast<int>(message.detail.size()) + 1) + 8 + 8 + 5 * 8;
  ASSERT_EQ(bytes[static_cast<size_t>(counter_offset) + 3], 4);  // num_counters == 4
  for (const uint8_t top_byte : {uint8_t{0xff}, uint8_t{0x7f}}) {
    std::vector<uint8_t> bad = bytes;
    bad[static_cast<size_t>(counter_offset)] = top_byte;  // -16777212 or 2130706436
    try {
      Decode(registry, bad.data(), bad.size());
      ADD_FAILURE() << "no error";
    } catch (const DecodeError& error) {
      EXPECT_EQ(error.reason(), DecodeError::Reason::kArraySize) << error.what();
      EXPECT_NE(std::string(error.what()).find("'counter_names' sized by 'num_counters'"),
                std::string::npos)
          << error.what();
    }
  }
  // A size within the limit but beyond the buffer is a truncation.
  std::vector<uint8_t> long_count = bytes;
  long_count[static_cast<size_t>(counter_offset) + 2] = 1;  // 260 names
  EXPECT_THROW(Decode(registry, long_count.data(), long_count.size()), DecodeError);
}

// Corrupted messages (random bytes overwritten, fingerprint kept) decode or fail with a
// DecodeError; never a crash or an out-of-bounds read (run under QUADSAG_SANITIZE to see those).
TEST(DecoderTest, CorruptedMessagesNeverCrash) {
  const TypeRegistry registry = LoadProjectTypes();
  const std::vector<std::vector<uint8_t>> messages = {
      FilledBytes<detections_t>(), FilledBytes<heartbeat_t>(), FilledBytes<bt_status_t>(),
      FilledBytes<sim_truth_t>(), FilledBytes<camera_frame_t>()};
  std::mt19937 random(12345);
  int errors = 0;
  int decoded = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<uint8_t> bytes = messages[static_cast<size_t>(trial) % messages.size()];
    const int flips = 1 + static_cast<int>(random() % 4);
    for (int k = 0; k < flips; ++k) {
      const size_t at = 8 + random() % (bytes.size() - 8);
      bytes[at] = static_cast<uint8_t>(random());
    }
    bytes.resize(bytes.size() - random() % 3);
    try {
      const DecodedMessage message = Decode(registry, bytes.data(), bytes.size());
      EXPECT_LE(message.bytes_used, bytes.size());
      ++decoded;
    } catch (const DecodeError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
  EXPECT_GT(decoded, 0);
}

TEST(DecoderTest, ValueTextRoundTripsFloatingPoint) {
  Field field;
  field.kind = FieldKind::kDouble;
  field.real = 0.1;
  EXPECT_EQ(FieldValueText(field), "0.1");
  field.real = 1.0 / 3.0;
  EXPECT_EQ(std::stod(FieldValueText(field)), 1.0 / 3.0);
  field.kind = FieldKind::kFloat;
  field.real = static_cast<double>(0.1f);
  EXPECT_EQ(FieldValueText(field), "0.1");
  field.real = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(FieldValueText(field), "-inf");
  field.kind = FieldKind::kBoolean;
  field.integer = 1;
  EXPECT_EQ(FieldValueText(field), "1");
  field.kind = FieldKind::kBytes;
  field.text = std::string("\x00\xab\x10", 3);
  EXPECT_EQ(FieldValueText(field), "00ab10");
}

}  // namespace
}  // namespace quadsag::lcmreflect
