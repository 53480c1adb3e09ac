// Issue 17: one malformed datagram must not abort or bloat a process. Every message type the
// processes subscribe to, through a real LCM bus into the real bus::Subscriber: truncated, wrong
// fingerprint, garbage, negative string lengths, huge array counts (20,000,000 detections), NaN
// and 1e300 at every field. Each datagram is either a valid message or a counted drop; nothing
// escapes, and peak memory stays within a few MB.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <string>
#include <vector>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/malformed.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/bus/validate.hpp"
#include "quadsag/testing/allocation_counter.hpp"

namespace quadsag::hostile {
namespace {

namespace samples = bus::samples;

template <class Msg>
Msg Sample();
template <>
robot_state_t Sample() {
  return samples::RobotState();
}
template <>
leg_command_t Sample() {
  return samples::LegCommand();
}
template <>
arm_command_t Sample() {
  return samples::ArmCommand();
}
template <>
base_command_t Sample() {
  return samples::BaseCommand();
}
template <>
camera_frame_t Sample() {
  return samples::CameraFrame(4, 3);
}
template <>
detections_t Sample() {
  return samples::Detections();
}
template <>
detector_target_t Sample() {
  return samples::DetectorTarget();
}
template <>
grasp_request_t Sample() {
  return samples::GraspRequest();
}
template <>
grasp_candidates_t Sample() {
  return samples::GraspCandidates();
}
template <>
sag_command_t Sample() {
  return samples::SagCommand();
}
template <>
arm_status_t Sample() {
  return samples::ArmStatus();
}
template <>
bt_status_t Sample() {
  return samples::BtStatus();
}
template <>
heartbeat_t Sample() {
  return samples::Heartbeat();
}
template <>
sim_truth_t Sample() {
  return samples::SimTruth();
}
template <>
sim_control_t Sample() {
  return samples::SimControl();
}
template <>
estop_t Sample() {
  return samples::Estop();
}

long PeakRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

template <class Msg>
class HostileDatagram : public ::testing::Test {};
using Types = ::testing::Types<robot_state_t, leg_command_t, arm_command_t, base_command_t,
                               camera_frame_t, detections_t, detector_target_t, grasp_request_t,
                               grasp_candidates_t, sag_command_t, arm_status_t, bt_status_t,
                               heartbeat_t, sim_truth_t, sim_control_t, estop_t>;
TYPED_TEST_SUITE(HostileDatagram, Types);

TYPED_TEST(HostileDatagram, EveryMalformedDatagramIsACountedDropAndNothingEscapes) {
  using Msg = TypeParam;
  std::string error;
  auto bus = bus::Bus::Open("memq://", &error);
  ASSERT_NE(bus, nullptr) << error;
  uint64_t delivered = 0;
  bus::Subscriber<Msg> sub(*bus, "CH", 200, [&](const Msg& m) {
    ++delivered;
    std::string why;
    EXPECT_TRUE(bus::Validate(m, &why)) << why;  // only valid messages get through
  });
  const Msg sample = Sample<Msg>();
  const auto good = Encode(sample);
  const auto other = std::is_same_v<Msg, robot_state_t> ? Encode(samples::LegCommand())
                                                        : Encode(samples::RobotState());
  const std::vector<Datagram> bad = Malformed(good, other);
  const long rss_before = PeakRssKb();
  uint64_t sent = 0;
  for (const Datagram& d : bad) {
    const auto before = sub.counters();
    bus->lcm().publish("CH", d.bytes.data(), static_cast<unsigned>(d.bytes.size()));
    ++sent;
    ASSERT_EQ(bus->HandleAvailable(), 1) << d.what;
    const auto after = sub.counters();
    const uint64_t counted = (after.messages - before.messages) +
                             (after.rejected - before.rejected) +
                             (after.decode_errors - before.decode_errors);
    ASSERT_EQ(counted, 1u) << d.what;
    // Structural damage is always a decode error, with its reason.
    if (d.what.rfind("truncated", 0) == 0 || d.what == "wrong fingerprint" ||
        d.what == "a message of another type") {
      EXPECT_EQ(after.decode_errors - before.decode_errors, 1u) << d.what;
      EXPECT_EQ(
          sub.last_error().rfind(std::string("cannot decode ") + std::to_string(d.bytes.size()) +
                                     " bytes as " + Msg::getTypeName() + ": ",
                                 0),
          0u)
          << d.what << ": " << sub.last_error();
    }
  }
  const bus::ChannelCounters c = sub.counters();
  EXPECT_EQ(c.messages + c.rejected + c.decode_errors, sent);
  EXPECT_EQ(c.messages, delivered);
  EXPECT_GT(c.decode_errors, 10u);
  // A 20,000,000-element claim allocated ~1.5 GB before the schema check: now a few MB at most.
  EXPECT_LT(PeakRssKb() - rss_before, 16 * 1024)
      << "peak RSS grew by " << PeakRssKb() - rss_before << " kB";
  // And the subscriber still works: a good message stamped after what it delivered (a driver's
  // ROBOT_STATE and CAMERA stamps must move forward).
  Msg next = sample;
  next.utime = std::max(sample.utime, sub.latest().utime) + 1000;
  const auto good_next = Encode(next);
  bus->lcm().publish("CH", good_next.data(), static_cast<unsigned>(good_next.size()));
  bus->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, c.messages + 1);
  EXPECT_EQ(Encode(sub.latest()), good_next);
  std::printf("%s: %llu datagrams, %llu delivered, %llu rejected, %llu decode errors\n",
              Msg::getTypeName(), static_cast<unsigned long long>(sent + 1),
              static_cast<unsigned long long>(sub.counters().messages),
              static_cast<unsigned long long>(sub.counters().rejected),
              static_cast<unsigned long long>(sub.counters().decode_errors));
}

// Offsets of detections_t as bus::samples::Detections() encodes it: fingerprint 8, utime 8,
// frame_id 8, image_width 4, image_height 4, then target_class (4 + its length + NUL).
size_t NumDetectionsOffset(const detections_t& m) {
  return 32 + 4 + m.target_class.size() + 1;
}

TEST(HostileDetections, TwentyMillionDetectionsCostNeitherMemoryNorAllocations) {
  auto bus = bus::Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  bus::Subscriber<detections_t> sub(*bus, "DETECTIONS");
  const detections_t sample = samples::Detections();
  auto bytes = Encode(sample);
  PutBigEndian(bytes, NumDetectionsOffset(sample), 20000000, 4);
  bus->lcm().publish("DETECTIONS", bytes.data(), static_cast<unsigned>(bytes.size()));  // warm-up
  bus->HandleAvailable();
  const long rss_before = PeakRssKb();
  const int64_t allocations_before = quadsag::testing::AllocationCount();
  for (int i = 0; i < 10; ++i) {
    bus->lcm().publish("DETECTIONS", bytes.data(), static_cast<unsigned>(bytes.size()));
    bus->HandleAvailable();
  }
  const int64_t allocations = quadsag::testing::AllocationCount() - allocations_before;
  EXPECT_EQ(sub.counters().decode_errors, 11u);
  EXPECT_FALSE(sub.has_message());
  EXPECT_EQ(sub.last_error(), "cannot decode " + std::to_string(bytes.size()) +
                                  " bytes as detections_t: quadsag.detections_t.detections: count "
                                  "20000000 exceeds the limit 1024");
  // The error message is built per drop (a few strings); nothing proportional to the count.
  EXPECT_LT(allocations, 10 * 12);
  EXPECT_LT(PeakRssKb() - rss_before, 4 * 1024);
  // Under the limit but more than the datagram holds: refused by the bytes left.
  PutBigEndian(bytes, NumDetectionsOffset(sample), 1000, 4);
  bus->lcm().publish("DETECTIONS", bytes.data(), static_cast<unsigned>(bytes.size()));
  bus->HandleAvailable();
  EXPECT_NE(sub.last_error().find("count 1000 needs at least 61 bytes each"), std::string::npos)
      << sub.last_error();
}

TEST(HostileStrings, NegativeStringLengthIsADecodeErrorNotAnException) {
  auto bus = bus::Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  bus::Subscriber<heartbeat_t> sub(*bus, "HEARTBEAT");
  auto bytes = Encode(samples::Heartbeat());
  PutBigEndian(bytes, 24, static_cast<uint32_t>(-5), 4);  // process: after hash, utime, wall_utime
  bus->lcm().publish("HEARTBEAT", bytes.data(), static_cast<unsigned>(bytes.size()));
  bus->HandleAvailable();
  EXPECT_EQ(sub.counters().decode_errors, 1u);
  EXPECT_EQ(sub.last_error(), "cannot decode " + std::to_string(bytes.size()) +
                                  " bytes as heartbeat_t: quadsag.heartbeat_t.process: string "
                                  "length -5 is outside 1..4097 (it counts the terminating NUL)");
}

}  // namespace
}  // namespace quadsag::hostile
