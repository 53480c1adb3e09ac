#include "quadsag/bus/bus.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/testing/allocation_counter.hpp"

namespace quadsag::bus {
namespace {

std::unique_ptr<Bus> OpenMemq() {
  std::string error;
  auto bus = Bus::Open("memq://", &error);
  EXPECT_NE(bus, nullptr) << error;
  return bus;
}

template <class Msg>
std::vector<uint8_t> Encode(const Msg& m) {
  std::vector<uint8_t> out(m.getEncodedSize());
  m.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

template <class Msg>
void ExpectRoundTrip(const Msg& sent) {
  auto bus = OpenMemq();
  Subscriber<Msg> sub(*bus, "CH");
  Publisher<Msg> pub(*bus, "CH");
  ASSERT_TRUE(pub.Publish(sent)) << pub.last_error();
  EXPECT_EQ(bus->Handle(100), 1);
  ASSERT_TRUE(sub.has_message()) << sub.last_error();
  EXPECT_EQ(Encode(sub.latest()), Encode(sent)) << Msg::getTypeName();
  EXPECT_EQ(sub.counters().messages, 1u);
  EXPECT_EQ(sub.counters().rejected, 0u);
  EXPECT_TRUE(sub.TakeNew());
  EXPECT_FALSE(sub.TakeNew());
}

TEST(BusRoundTrip, EveryMessageType) {
  ExpectRoundTrip(samples::RobotState());
  ExpectRoundTrip(samples::LegCommand());
  ExpectRoundTrip(samples::ArmCommand());
  ExpectRoundTrip(samples::BaseCommand());
  ExpectRoundTrip(samples::CameraFrame(424, 240));
  ExpectRoundTrip(samples::CameraFrame(640, 480));
  ExpectRoundTrip(samples::Detections());
  ExpectRoundTrip(samples::DetectorTarget());
  ExpectRoundTrip(samples::GraspRequest());
  ExpectRoundTrip(samples::GraspCandidates());
  ExpectRoundTrip(samples::SagCommand());
  ExpectRoundTrip(samples::ArmStatus());
  ExpectRoundTrip(samples::BtStatus());
  ExpectRoundTrip(samples::Heartbeat());
  ExpectRoundTrip(samples::SimTruth());
  ExpectRoundTrip(samples::SimControl());
}

TEST(BusRoundTrip, CallbackSeesEveryMessageInOrder) {
  auto bus = OpenMemq();
  std::vector<int64_t> seen;
  Subscriber<robot_state_t> sub(*bus, "ROBOT_STATE", 200,
                                [&](const robot_state_t& m) { seen.push_back(m.utime); });
  Publisher<robot_state_t> pub(*bus, "ROBOT_STATE");
  for (int i = 1; i <= 50; ++i) ASSERT_TRUE(pub.Publish(samples::RobotState(i)));
  EXPECT_EQ(bus->HandleAvailable(), 50);
  ASSERT_EQ(seen.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(seen[i], 1000 * (i + 1));
  EXPECT_EQ(sub.latest().utime, 50000);
}

// Raw bytes published around the typed Publisher, as a faulty or foreign sender would.
template <class Msg>
void PublishUnchecked(Bus& bus, const std::string& channel, const Msg& m) {
  const auto bytes = Encode(m);
  bus.lcm().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

TEST(BusRoundTrip, LatestBeforeGivesTheNewestMessageStampedEarlier) {
  auto bus = OpenMemq();
  Subscriber<base_command_t> sub(*bus, "BASE_COMMAND");
  Publisher<base_command_t> pub(*bus, "BASE_COMMAND");
  EXPECT_EQ(sub.LatestBefore(1000), nullptr);
  ASSERT_TRUE(pub.Publish(samples::BaseCommand(4)));  // utime 4000
  bus->HandleAvailable();
  EXPECT_EQ(sub.LatestBefore(4000), nullptr);  // an answer to the same state: not yet
  ASSERT_NE(sub.LatestBefore(4001), nullptr);
  EXPECT_EQ(sub.LatestBefore(4001)->utime, 4000);
  ASSERT_TRUE(pub.Publish(samples::BaseCommand(8)));  // utime 8000
  bus->HandleAvailable();
  ASSERT_NE(sub.LatestBefore(8000), nullptr);
  EXPECT_EQ(sub.LatestBefore(8000)->utime, 4000);
  EXPECT_EQ(sub.LatestBefore(9000)->utime, 8000);
  EXPECT_EQ(sub.latest().utime, 8000);
}

TEST(BusValidation, NanIsRejectedCountedAndNotDelivered) {
  auto bus = OpenMemq();
  int delivered = 0;
  Subscriber<robot_state_t> sub(*bus, "ROBOT_STATE", 200,
                                [&](const robot_state_t&) { ++delivered; });
  robot_state_t bad = samples::RobotState(2);
  bad.arm_q[4] = std::nan("");
  PublishUnchecked(*bus, "ROBOT_STATE", samples::RobotState(1));
  PublishUnchecked(*bus, "ROBOT_STATE", bad);
  bus->HandleAvailable();
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(sub.counters().messages, 1u);
  EXPECT_EQ(sub.counters().rejected, 1u);
  EXPECT_EQ(sub.latest().utime, 1000);  // the bad one did not replace the good one
  EXPECT_EQ(sub.last_error(), "robot_state_t.arm_q[4] is not finite");
}

TEST(BusValidation, WrongImageSizeIsRejected) {
  auto bus = OpenMemq();
  Subscriber<camera_frame_t> sub(*bus, "CAMERA");
  camera_frame_t bad = samples::CameraFrame(424, 240);
  bad.color_intrinsics.width = 640;  // bytes no longer match the declared size
  PublishUnchecked(*bus, "CAMERA", bad);
  bus->HandleAvailable();
  EXPECT_FALSE(sub.has_message());
  EXPECT_EQ(sub.counters().rejected, 1u);
  EXPECT_EQ(sub.last_error(),
            "camera_frame_t.color_size does not match width * height * 3 of color_intrinsics");
}

TEST(BusValidation, MalformedBytesAreDecodeErrors) {
  auto bus = OpenMemq();
  Subscriber<robot_state_t> sub(*bus, "ROBOT_STATE");
  const std::vector<uint8_t> garbage(37, 0xAB);
  bus->lcm().publish("ROBOT_STATE", garbage.data(), static_cast<unsigned>(garbage.size()));
  // A leg command on the state channel: right length class, wrong fingerprint.
  PublishUnchecked(*bus, "ROBOT_STATE", samples::LegCommand());
  // A truncated state.
  auto bytes = Encode(samples::RobotState());
  bus->lcm().publish("ROBOT_STATE", bytes.data(), static_cast<unsigned>(bytes.size() / 2));
  bus->HandleAvailable();
  EXPECT_FALSE(sub.has_message());
  EXPECT_EQ(sub.counters().decode_errors, 3u);
}

TEST(BusValidation, PublisherRefusesInvalidMessages) {
  auto bus = OpenMemq();
  Subscriber<arm_command_t> sub(*bus, "ARM_COMMAND");
  Publisher<arm_command_t> pub(*bus, "ARM_COMMAND");
  arm_command_t cmd = samples::ArmCommand();
  cmd.tau_ff[6] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(pub.Publish(cmd));
  EXPECT_EQ(pub.counters().rejected, 1u);
  EXPECT_EQ(pub.last_error(), "arm_command_t.tau_ff[6] is not finite");
  cmd = samples::ArmCommand();
  cmd.kd[0] = -1;
  EXPECT_FALSE(pub.Publish(cmd));
  EXPECT_EQ(pub.last_error(), "arm_command_t.kd[0] is negative");
  // A variable array whose count disagrees with its contents must never be encoded.
  detections_t det = samples::Detections();
  det.num_detections = 5;
  Publisher<detections_t> det_pub(*bus, "DETECTIONS");
  EXPECT_FALSE(det_pub.Publish(det));
  EXPECT_EQ(det_pub.last_error(), "detections_t.num_detections = 5 but the array holds 2");
  bus->HandleAvailable();
  EXPECT_FALSE(sub.has_message());
}

TEST(BusUrl, ExplicitThenEnvironmentThenConfigThenDefault) {
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(ResolveLcmUrl("", ""), kDefaultLcmUrl);
  EXPECT_EQ(ResolveLcmUrl("", "memq://"), "memq://");
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7668?ttl=0", 1);
  EXPECT_EQ(ResolveLcmUrl("", "memq://"), "udpm://239.255.76.67:7668?ttl=0");
  EXPECT_EQ(ResolveLcmUrl("memq://", "x"), "memq://");
  ::unsetenv("LCM_DEFAULT_URL");
}

TEST(BusUrl, BadUrlIsAClearError) {
  std::string error;
  EXPECT_EQ(Bus::Open("nosuchprovider://x", &error), nullptr);
  EXPECT_EQ(error, "cannot open the LCM bus at 'nosuchprovider://x'");
}

}  // namespace
}  // namespace quadsag::bus

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::bus {
namespace {

TEST(BusAllocation, SteadyStatePublishAndReceiveOfFixedSizeMessagesDoNotAllocate) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  int64_t last = 0;
  Subscriber<robot_state_t> sub(*bus, "ROBOT_STATE", 200,
                                [&](const robot_state_t& m) { last = m.utime; });
  Publisher<robot_state_t> pub(*bus, "ROBOT_STATE");
  Publisher<leg_command_t> cmd_pub(*bus, "LEG_COMMAND");
  robot_state_t state = samples::RobotState();
  const leg_command_t cmd = samples::LegCommand();
  state.utime = 0;
  ASSERT_TRUE(pub.Publish(state));  // warm-up
  bus->HandleAvailable();
  const int64_t before = quadsag::testing::AllocationCount();
  for (int i = 1; i <= 100; ++i) {  // the driver's stamps only move forward
    state.utime = 1000 * i;
    ASSERT_TRUE(pub.Publish(state));
    ASSERT_TRUE(cmd_pub.Publish(cmd));
    bus->HandleAvailable();
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
  EXPECT_EQ(last, 100000);
}

}  // namespace
}  // namespace quadsag::bus
