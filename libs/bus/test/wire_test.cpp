// The built-in schema check: every generated type is known, good messages pass without
// allocating, and SafeDecode turns malformed bytes into a reason instead of an exception.
#include "quadsag/bus/wire.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/object_truth_t.hpp"
#include "quadsag/testing/allocation_counter.hpp"

namespace quadsag::bus {
namespace {

template <class Msg>
std::vector<uint8_t> Encode(const Msg& m) {
  std::vector<uint8_t> out(static_cast<size_t>(m.getEncodedSize()));
  m.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

template <class Msg>
void ExpectGoodPasses(const Msg& m) {
  const int type = WireTypeIndex(Msg::getHash());
  ASSERT_GE(type, 0) << Msg::getTypeName();
  const auto bytes = Encode(m);
  std::string why;
  EXPECT_TRUE(CheckWire(type, bytes.data(), bytes.size(), &why)) << Msg::getTypeName() << why;
  Msg out{};
  EXPECT_TRUE(SafeDecode(bytes.data(), bytes.size(), &out, &why)) << why;
  EXPECT_EQ(Encode(out), bytes) << Msg::getTypeName();
}

TEST(Wire, EveryMessageTypeIsInTheBuiltInSchemaAndItsSamplesPass) {
  ExpectGoodPasses(samples::RobotState());
  ExpectGoodPasses(samples::LegCommand());
  ExpectGoodPasses(samples::ArmCommand());
  ExpectGoodPasses(samples::BaseCommand());
  ExpectGoodPasses(samples::CameraFrame(424, 240));
  ExpectGoodPasses(samples::CameraFrame(1280, 720));
  ExpectGoodPasses(samples::Detections());
  ExpectGoodPasses(samples::DetectorTarget());
  ExpectGoodPasses(samples::GraspRequest());
  ExpectGoodPasses(samples::GraspCandidates());
  ExpectGoodPasses(samples::SagCommand());
  ExpectGoodPasses(samples::ArmStatus());
  ExpectGoodPasses(samples::BtStatus());
  ExpectGoodPasses(samples::Heartbeat());
  ExpectGoodPasses(samples::SimTruth());
  ExpectGoodPasses(samples::SimControl());
  ExpectGoodPasses(object_truth_t{});
}

TEST(Wire, CheckingAGoodMessageDoesNotAllocate) {
  const auto state = Encode(samples::RobotState());
  const auto camera = Encode(samples::CameraFrame(424, 240));
  const int state_type = WireTypeIndex(robot_state_t::getHash());
  const int camera_type = WireTypeIndex(camera_frame_t::getHash());
  robot_state_t out{};
  ASSERT_TRUE(SafeDecode(state.data(), state.size(), &out, nullptr));  // first use parses
  const int64_t before = quadsag::testing::AllocationCount();
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(CheckWire(state_type, state.data(), state.size(), nullptr));
    EXPECT_TRUE(CheckWire(camera_type, camera.data(), camera.size(), nullptr));
    EXPECT_TRUE(SafeDecode(state.data(), state.size(), &out, nullptr));
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
}

TEST(Wire, ValidatorsAndWireLimitsAgree) {
  // The largest message a publisher may send passes the wire check; one more does not.
  detections_t m = samples::Detections();
  m.detections.resize(kMaxDetections, m.detections[0]);
  m.num_detections = kMaxDetections;
  std::string why;
  EXPECT_TRUE(Validate(m, &why)) << why;
  detections_t out;
  auto bytes = Encode(m);
  EXPECT_TRUE(SafeDecode(bytes.data(), bytes.size(), &out, &why)) << why;
  m.detections.push_back(m.detections[0]);
  m.num_detections = kMaxDetections + 1;
  EXPECT_FALSE(Validate(m, &why));
  EXPECT_EQ(why, "detections_t.num_detections = 1025 exceeds the limit 1024");
  bytes = Encode(m);
  EXPECT_FALSE(SafeDecode(bytes.data(), bytes.size(), &out, &why));
  EXPECT_EQ(why, "cannot decode " + std::to_string(bytes.size()) +
                     " bytes as detections_t: quadsag.detections_t.detections: count 1025 exceeds "
                     "the limit 1024");
  // Strings likewise.
  heartbeat_t hb = samples::Heartbeat();
  hb.detail = std::string(kMaxStringBytes, 'x');
  EXPECT_TRUE(Validate(hb, &why)) << why;
  bytes = Encode(hb);
  heartbeat_t hb_out;
  EXPECT_TRUE(SafeDecode(bytes.data(), bytes.size(), &hb_out, &why)) << why;
  hb.detail += 'x';
  EXPECT_FALSE(Validate(hb, &why));
  EXPECT_EQ(why, "heartbeat_t.detail is 4097 bytes long, over the limit 4096");
  bytes = Encode(hb);
  EXPECT_FALSE(SafeDecode(bytes.data(), bytes.size(), &hb_out, &why));
}

TEST(Wire, SafeDecodeNamesTheReason) {
  const auto bytes = Encode(samples::LegCommand());
  robot_state_t out;
  std::string why;
  EXPECT_FALSE(SafeDecode(bytes.data(), bytes.size(), &out, &why));
  EXPECT_NE(why.find("bytes as robot_state_t: fingerprint 0x"), std::string::npos) << why;
  EXPECT_NE(why.find(": a quadsag.leg_command_t"), std::string::npos) << why;
  EXPECT_FALSE(SafeDecode(bytes.data(), 3, &out, &why));
  EXPECT_EQ(why,
            "cannot decode 3 bytes as robot_state_t: 3 bytes, shorter than the 8-byte fingerprint "
            "of quadsag.robot_state_t");
}

// The input tests/fuzz found (corpus/messages/crash-heartbeat-nul-in-string): a HEARTBEAT whose
// process name holds a NUL decoded, but could not be encoded again (lcm-gen's encoder stops at
// the first NUL), so a process relaying the name could not publish. It is now a decode error.
TEST(Wire, AStringWithANulInsideIsADecodeError) {
  heartbeat_t hb = samples::Heartbeat();
  hb.process = "trunk_controller";
  auto bytes = Encode(hb);
  const std::string name = "trunk_controller";
  const auto at = std::search(bytes.begin(), bytes.end(), name.begin(), name.end());
  ASSERT_NE(at, bytes.end());
  *(at + 5) = 0;  // "trunk\0controller"
  heartbeat_t out{};
  std::string why;
  EXPECT_FALSE(SafeDecode(bytes.data(), bytes.size(), &out, &why));
  EXPECT_NE(why.find("quadsag.heartbeat_t.process: string of length 17 does not end with its only "
                     "NUL"),
            std::string::npos)
      << why;
}

}  // namespace
}  // namespace quadsag::bus
