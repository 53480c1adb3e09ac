// The datagram trailer and the authenticated bus: what a keyed subscriber takes (signed by the
// key, fresh, after its sender's latest) and what it drops and counts (unsigned, forged, signed
// by another key, moved to another channel, replayed); key files; a second sender is noticed.
#include "quadsag/bus/auth.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <vector>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"

namespace quadsag::bus {
namespace {

BusKey KeyOf(uint8_t fill) {
  BusKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(fill + i);
  return k;
}

std::vector<uint8_t> Encode(const robot_state_t& m) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()) + kSignedTrailerBytes);
  m.encode(bytes.data(), 0, m.getEncodedSize());
  return bytes;
}

// A sealed datagram of `m` from `auth` on `channel`.
std::vector<uint8_t> Sealed(BusAuth& auth, const char* channel, const robot_state_t& m) {
  std::vector<uint8_t> bytes = Encode(m);
  std::unique_ptr<Mac> mac = auth.keyed() ? std::make_unique<Mac>(*auth.key()) : nullptr;
  std::string why;
  const std::size_t size = Seal(auth, mac.get(), channel, bytes.data(),
                                static_cast<std::size_t>(m.getEncodedSize()), &why);
  EXPECT_GT(size, 0u) << why;
  bytes.resize(size);
  return bytes;
}

ChannelGuard::Verdict CheckNow(ChannelGuard& g, const std::vector<uint8_t>& d, std::string* why,
                               std::size_t* payload = nullptr) {
  std::size_t size = 0;
  const auto v = g.Check(d.data(), d.size(), WallClockUs(), &size, why);
  if (payload != nullptr) *payload = size;
  return v;
}

TEST(Trailer, ADatagramWithoutOneIsAllMessage) {
  const robot_state_t m = samples::RobotState();
  std::vector<uint8_t> bytes = Encode(m);
  bytes.resize(static_cast<std::size_t>(m.getEncodedSize()));
  const Trailer t = ParseTrailer(bytes.data(), bytes.size());
  EXPECT_FALSE(t.present);
  EXPECT_EQ(t.payload_size, bytes.size());
  EXPECT_FALSE(ParseTrailer(bytes.data(), 3).present);
  EXPECT_FALSE(ParseTrailer(nullptr, 0).present);
}

TEST(Trailer, SequenceAndSourceReadBackAndTheMessageStillDecodes) {
  BusAuth auth(0xdeadbeef, std::nullopt);
  const robot_state_t m = samples::RobotState(3);
  const auto d = Sealed(auth, "ROBOT_STATE", m);
  EXPECT_EQ(d.size(), static_cast<std::size_t>(m.getEncodedSize()) + kUnsignedTrailerBytes);
  const Trailer t = ParseTrailer(d.data(), d.size());
  ASSERT_TRUE(t.present);
  EXPECT_FALSE(t.is_signed);
  EXPECT_EQ(t.source, 0xdeadbeefu);
  EXPECT_EQ(t.payload_size, static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_NEAR(static_cast<double>(t.sequence), static_cast<double>(WallClockUs()), 1e6);
  // Every LCM decoder stops at the message's end: the trailer is invisible to lcm-spy and logs.
  robot_state_t back{};
  EXPECT_EQ(back.decode(d.data(), 0, static_cast<int>(d.size())), m.getEncodedSize());
  EXPECT_EQ(back.utime, m.utime);
}

TEST(BusAuth, SequencesOnlyIncreaseEvenWithinOneMicrosecond) {
  BusAuth auth(1, std::nullopt);
  uint64_t last = 0;
  for (int i = 0; i < 10000; ++i) {
    const uint64_t s = auth.NextSequence();
    ASSERT_GT(s, last);
    last = s;
  }
}

TEST(ChannelGuard, AnOpenBusTakesEverythingAndCountsPublishers) {
  ChannelGuard guard("ROBOT_STATE", std::nullopt);
  BusAuth a(0x1111, std::nullopt), b(0x2222, std::nullopt);
  std::string why;
  const auto d = Sealed(a, "ROBOT_STATE", samples::RobotState());
  EXPECT_EQ(CheckNow(guard, d, &why), ChannelGuard::Verdict::kAccept);
  EXPECT_EQ(CheckNow(guard, d, &why), ChannelGuard::Verdict::kAccept);  // no replay check open
  EXPECT_EQ(guard.active_publishers(), 1);
  EXPECT_FALSE(guard.TakeSecondPublisher(&why));
  EXPECT_EQ(CheckNow(guard, Sealed(b, "ROBOT_STATE", samples::RobotState()), &why),
            ChannelGuard::Verdict::kAccept);
  EXPECT_EQ(guard.active_publishers(), 2);
  ASSERT_TRUE(guard.TakeSecondPublisher(&why));
  EXPECT_NE(why.find("2 publishers"), std::string::npos) << why;
  EXPECT_NE(why.find("00001111"), std::string::npos) << why;
  EXPECT_NE(why.find("00002222"), std::string::npos) << why;
  EXPECT_FALSE(guard.TakeSecondPublisher(&why));  // once per episode
}

TEST(ChannelGuard, AKeyedBusTakesOnlyFreshMessagesSignedWithItsKey) {
  ChannelGuard guard("ROBOT_STATE", KeyOf(7));
  BusAuth robot(0xabc, KeyOf(7));
  std::string why;
  const robot_state_t m = samples::RobotState();
  const auto good = Sealed(robot, "ROBOT_STATE", m);
  std::size_t payload = 0;
  EXPECT_EQ(CheckNow(guard, good, &why, &payload), ChannelGuard::Verdict::kAccept) << why;
  EXPECT_EQ(payload, static_cast<std::size_t>(m.getEncodedSize()));

  // The same datagram again (a recorded one sent back): a replay.
  EXPECT_EQ(CheckNow(guard, good, &why), ChannelGuard::Verdict::kReplayed);
  EXPECT_NE(why.find("not after its latest"), std::string::npos) << why;

  // Unsigned (an open-bus sender), or no trailer at all (lcm-logplayer, a plain LCM program).
  BusAuth open(0xabc, std::nullopt);
  EXPECT_EQ(CheckNow(guard, Sealed(open, "ROBOT_STATE", m), &why),
            ChannelGuard::Verdict::kUnauthenticated);
  EXPECT_NE(why.find("unsigned"), std::string::npos) << why;
  std::vector<uint8_t> bare = Encode(m);
  bare.resize(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(CheckNow(guard, bare, &why), ChannelGuard::Verdict::kUnauthenticated);
  EXPECT_NE(why.find("without a trailer"), std::string::npos) << why;

  // Signed with another key, moved to another channel, or one byte changed: forgeries.
  BusAuth other(0xabc, KeyOf(8));
  EXPECT_EQ(CheckNow(guard, Sealed(other, "ROBOT_STATE", m), &why),
            ChannelGuard::Verdict::kUnauthenticated);
  EXPECT_NE(why.find("bad MAC"), std::string::npos) << why;
  EXPECT_EQ(CheckNow(guard, Sealed(robot, "LEG_COMMAND", m), &why),
            ChannelGuard::Verdict::kUnauthenticated);
  auto flipped = Sealed(robot, "ROBOT_STATE", m);
  for (std::size_t at : {std::size_t{20}, payload + 3, flipped.size() - kTrailerMagicBytes - 1}) {
    auto bad = flipped;
    bad[at] ^= 0x01;
    EXPECT_EQ(CheckNow(guard, bad, &why), ChannelGuard::Verdict::kUnauthenticated) << at;
  }
  // The untouched one is still good (nothing above moved the sender's sequence).
  EXPECT_EQ(CheckNow(guard, flipped, &why), ChannelGuard::Verdict::kAccept) << why;
}

TEST(ChannelGuard, AStaleSequenceIsAReplayEvenFromANewSender) {
  ChannelGuard guard("CAMERA", KeyOf(1));
  BusAuth robot(0x55, KeyOf(1));
  const auto d = Sealed(robot, "CAMERA", samples::RobotState());
  std::size_t payload = 0;
  std::string why;
  // Received 10 s after it was sent, by a receiver that has never heard this sender.
  EXPECT_EQ(guard.Check(d.data(), d.size(), WallClockUs() + 10'000'000, &payload, &why),
            ChannelGuard::Verdict::kReplayed);
  EXPECT_NE(why.find("behind this clock"), std::string::npos) << why;
  EXPECT_EQ(guard.Check(d.data(), d.size(), WallClockUs() - 10'000'000, &payload, &why),
            ChannelGuard::Verdict::kReplayed);
  EXPECT_EQ(guard.Check(d.data(), d.size(), WallClockUs(), &payload, &why),
            ChannelGuard::Verdict::kAccept)
      << why;
}

TEST(ChannelGuard, ASenderRestartedContinuesAboveItsOldSequence) {
  ChannelGuard guard("LEG_COMMAND", KeyOf(2));
  std::string why;
  for (int restart = 0; restart < 3; ++restart) {
    BusAuth trunk(0x77, KeyOf(2));  // the same source id after a restart: the worst case
    for (int i = 0; i < 5; ++i)
      ASSERT_EQ(CheckNow(guard, Sealed(trunk, "LEG_COMMAND", samples::RobotState()), &why),
                ChannelGuard::Verdict::kAccept)
          << why;
  }
}

// ctest runs each test in its own process, two at a time: the pid keeps their files apart.
std::string TempPath(const std::string& name) {
  const std::string path =
      ::testing::TempDir() + "/quadsag_auth_" + std::to_string(getpid()) + "_" + name;
  std::remove(path.c_str());
  return path;
}

TEST(BusKeyFile, WrittenOnceWithMode600AndLoaded) {
  const std::string path = TempPath("key");
  std::string error;
  ASSERT_TRUE(WriteNewBusKey(path, &error)) << error;
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  BusKey a{}, b{};
  ASSERT_TRUE(LoadBusKey(path, &a, &error)) << error;
  EXPECT_FALSE(WriteNewBusKey(path, &error));
  EXPECT_NE(error.find("never overwritten"), std::string::npos) << error;
  ASSERT_TRUE(LoadBusKey(path, &b, &error));
  EXPECT_EQ(a, b);
  const std::string second = TempPath("key2");
  ASSERT_TRUE(WriteNewBusKey(second, &error));
  ASSERT_TRUE(LoadBusKey(second, &b, &error));
  EXPECT_NE(a, b);  // random
}

TEST(BusKeyFile, BadFilesAreRefusedWithTheReason) {
  std::string error;
  BusKey key{};
  EXPECT_FALSE(LoadBusKey(TempPath("missing"), &key, &error));
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;

  const std::string open_path = TempPath("readable");
  std::ofstream(open_path) << std::string(64, 'a') << "\n";
  chmod(open_path.c_str(), 0644);
  EXPECT_FALSE(LoadBusKey(open_path, &key, &error));
  EXPECT_NE(error.find("read by others (mode 644)"), std::string::npos) << error;
  chmod(open_path.c_str(), 0600);
  EXPECT_TRUE(LoadBusKey(open_path, &key, &error)) << error;
  EXPECT_EQ(key[0], 0xaa);

  EXPECT_FALSE(ParseBusKey("abc", &key, &error));
  EXPECT_NE(error.find("has 3 characters"), std::string::npos) << error;
  EXPECT_FALSE(ParseBusKey(std::string(63, '0') + "g", &key, &error));
  EXPECT_NE(error.find("found 'g' at position 64"), std::string::npos) << error;
  EXPECT_TRUE(ParseBusKey(" " + std::string(64, 'F') + "\n", &key, &error)) << error;
  EXPECT_EQ(key[31], 0xff);
}

// On a real bus object: a keyed process publishes and receives; what others inject is dropped
// and counted under the right name.
class KeyedBus : public ::testing::Test {
 protected:
  void SetUp() override {
    key_path_ = TempPath("bus_key");
    std::string error;
    ASSERT_TRUE(WriteNewBusKey(key_path_, &error)) << error;
    BusOptions options;
    options.key_file = key_path_;
    bus_ = Bus::Open("memq://", options, &error);
    ASSERT_NE(bus_, nullptr) << error;
    ASSERT_TRUE(bus_->auth().keyed());
  }
  // The bytes an open-bus process would send for `m` on `channel`.
  template <class Msg>
  std::vector<uint8_t> OpenBusDatagram(const char* channel, const Msg& m) {
    BusOptions options;
    options.ignore_environment = true;
    auto open = Bus::Open("memq://", options, nullptr);
    std::vector<uint8_t> captured;
    auto* sub = open->lcm().subscribeFunction(
        channel,
        +[](const lcm::ReceiveBuffer* rb, const std::string&, std::vector<uint8_t>* out) {
          const auto* p = static_cast<const uint8_t*>(rb->data);
          out->assign(p, p + rb->data_size);
        },
        &captured);
    Publisher<Msg> pub(*open, channel);
    EXPECT_TRUE(pub.Publish(m));
    open->HandleAvailable();
    open->lcm().unsubscribe(sub);
    return captured;
  }
  std::string key_path_;
  std::unique_ptr<Bus> bus_;
};

TEST_F(KeyedBus, SignedMessagesArriveAndForgedOnesAreCountedDrops) {
  Subscriber<robot_state_t> sub(*bus_, channels::kRobotState);
  std::vector<uint8_t> last;
  auto* spy = bus_->lcm().subscribeFunction(
      channels::kRobotState,
      +[](const lcm::ReceiveBuffer* rb, const std::string&, std::vector<uint8_t>* out) {
        const auto* p = static_cast<const uint8_t*>(rb->data);
        out->assign(p, p + rb->data_size);
      },
      &last);
  Publisher<robot_state_t> pub(*bus_, channels::kRobotState);
  robot_state_t m = samples::RobotState();
  ASSERT_TRUE(pub.Publish(m));
  bus_->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, 1u) << sub.last_error();
  EXPECT_TRUE(ParseTrailer(last.data(), last.size()).is_signed);

  // The recorded datagram sent again: replayed.
  bus_->lcm().publish(channels::kRobotState, last.data(), static_cast<unsigned>(last.size()));
  // A perfectly valid state from an open-bus sender (a forgery without the key): unauthenticated.
  robot_state_t forged = m;
  forged.utime += 1000;
  const auto unsigned_datagram = OpenBusDatagram(channels::kRobotState, forged);
  ASSERT_FALSE(unsigned_datagram.empty());
  bus_->lcm().publish(channels::kRobotState, unsigned_datagram.data(),
                      static_cast<unsigned>(unsigned_datagram.size()));
  bus_->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, 1u);
  EXPECT_EQ(sub.counters().replayed, 1u);
  EXPECT_EQ(sub.counters().unauthenticated, 1u);
  EXPECT_EQ(sub.latest().utime, m.utime);
  EXPECT_EQ(sub.counters().publishers, 1u);
  bus_->lcm().unsubscribe(spy);
}

TEST_F(KeyedBus, AnUnsignedEngageStopsTheRobotButAnUnsignedResetDoesNot) {
  Subscriber<estop_t> sub(*bus_, channels::kEstop);
  estop_t engage = samples::Estop();
  engage.command = estop_t::ENGAGE;
  estop_t reset = engage;
  reset.command = estop_t::RESET;
  for (const estop_t& m : {engage, reset}) {
    const auto d = OpenBusDatagram(channels::kEstop, m);
    bus_->lcm().publish(channels::kEstop, d.data(), static_cast<unsigned>(d.size()));
  }
  bus_->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, 1u);
  EXPECT_EQ(sub.latest().command, int8_t{estop_t::ENGAGE});
  EXPECT_EQ(sub.counters().unauthenticated, 2u);
  // Signed, the reset is taken.
  Publisher<estop_t> pub(*bus_, channels::kEstop);
  ASSERT_TRUE(pub.Publish(reset));
  bus_->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, 2u);
  EXPECT_EQ(sub.latest().command, int8_t{estop_t::RESET});
}

TEST(OpenBus, ASubscriberCountsTheSendersOnItsChannel) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  EXPECT_FALSE(bus->auth().keyed());
  Subscriber<robot_state_t> sub(*bus, channels::kRobotState);
  Publisher<robot_state_t> pub(*bus, channels::kRobotState);
  robot_state_t m = samples::RobotState();
  ASSERT_TRUE(pub.Publish(m));
  bus->HandleAvailable();
  EXPECT_EQ(sub.counters().publishers, 1u);
  // A second process (its own source id) on the same channel: both are taken, and counted.
  BusAuth other(bus->auth().source() + 1, std::nullopt);
  m.utime += 1000;
  const auto d = Sealed(other, channels::kRobotState, m);
  bus->lcm().publish(channels::kRobotState, d.data(), static_cast<unsigned>(d.size()));
  bus->HandleAvailable();
  EXPECT_EQ(sub.counters().messages, 2u) << sub.last_error();
  EXPECT_EQ(sub.counters().publishers, 2u);
}

TEST(BusOptions, AKeyFileThatCannotBeLoadedFailsTheOpenWithItsReason) {
  BusOptions options;
  options.key_file = TempPath("nonexistent_key");
  std::string error;
  EXPECT_EQ(Bus::Open("memq://", options, &error), nullptr);
  EXPECT_NE(error.find("authenticated bus: bus key file"), std::string::npos) << error;
}

}  // namespace
}  // namespace quadsag::bus
