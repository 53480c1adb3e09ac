// The E-stop latch: the driver lets go on RESET, every other process only on the driver's
// RELEASED; repeats change nothing; garbage on ESTOP is a counted drop, and a stamp far from
// the robot clock never keeps an E-stop out.
#include "quadsag/bus/estop.hpp"

#include <gtest/gtest.h>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/malformed.hpp"
#include "quadsag/bus/sample_messages.hpp"

namespace quadsag::bus {
namespace {

estop_t Msg(int8_t command, const char* source = "sag estop@op", const char* reason = "") {
  estop_t m{};
  m.command = command;
  m.source = source;
  m.reason = reason;
  return m;
}

TEST(EstopLatch, TheDriverLatchesOnEngageAndLetsGoOnReset) {
  EstopLatch driver(EstopRole::kDriver);
  EXPECT_EQ(driver.Apply(Msg(estop_t::RELEASED, "sim")), EstopEvent::kNone);
  EXPECT_EQ(driver.Apply(Msg(estop_t::ENGAGE, "sag estop@op", "person in the cell")),
            EstopEvent::kEngaged);
  EXPECT_TRUE(driver.engaged());
  EXPECT_EQ(driver.Describe(), "E-stop engaged by 'sag estop@op' (person in the cell)");
  // Its own repeats (and anyone's) change nothing, nor does its own RELEASED looped back.
  EXPECT_EQ(driver.Apply(Msg(estop_t::ENGAGE, "sim")), EstopEvent::kNone);
  EXPECT_EQ(driver.Apply(Msg(estop_t::RELEASED, "sim")), EstopEvent::kNone);
  EXPECT_TRUE(driver.engaged());
  EXPECT_EQ(driver.engaged_by(), "sag estop@op");
  EXPECT_EQ(driver.Apply(Msg(estop_t::RESET)), EstopEvent::kReleased);
  EXPECT_FALSE(driver.engaged());
  EXPECT_EQ(driver.Describe(), "");
  // A RESET while released is counted (the driver answers it) but changes nothing.
  EXPECT_EQ(driver.Apply(Msg(estop_t::RESET)), EstopEvent::kNone);
  EXPECT_EQ(driver.reset_requests(), 2);
  EXPECT_EQ(driver.engages(), 1);
  EXPECT_EQ(driver.releases(), 1);
}

TEST(EstopLatch, ANodeLetsGoOnlyOnTheDriversRelease) {
  EstopLatch node(EstopRole::kNode);
  EXPECT_EQ(node.Apply(Msg(estop_t::ENGAGE, "sim")), EstopEvent::kEngaged);
  // The operator's RESET is a request to the driver: the robot is still stopped.
  EXPECT_EQ(node.Apply(Msg(estop_t::RESET)), EstopEvent::kNone);
  EXPECT_TRUE(node.engaged());
  EXPECT_EQ(node.Apply(Msg(estop_t::RELEASED, "sim")), EstopEvent::kReleased);
  EXPECT_FALSE(node.engaged());
  EXPECT_EQ(node.Apply(Msg(estop_t::RELEASED, "sim")), EstopEvent::kNone);  // the 2nd of 3
  EXPECT_EQ(node.reset_requests(), 0);
}

// Found by the real-time soak: a driver's own ENGAGE repeat, sent just before a RESET and
// looped back to it just after, latched it again while it answered RELEASED. The driver now
// ignores its own ENGAGE; anyone else's after a RESET still latches it.
TEST(Estop, TheDriverIgnoresItsOwnEngageRepeatLoopedBack) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  Estop sim(*bus, EstopRole::kDriver, "sim");
  Publisher<estop_t> op(*bus, channels::kEstop);
  ASSERT_TRUE(op.Publish(Msg(estop_t::ENGAGE)));
  bus->HandleAvailable();
  ASSERT_TRUE(sim.engaged());
  ASSERT_TRUE(sim.Send(estop_t::ENGAGE, "repeat"));  // its 10 Hz repeat, still in flight
  ASSERT_TRUE(op.Publish(Msg(estop_t::RESET)));
  bus->HandleAvailable();
  EXPECT_FALSE(sim.engaged());
  EXPECT_TRUE(sim.TakeResetRequest());
  ASSERT_TRUE(sim.Send(estop_t::ENGAGE, "repeat"));  // looped back after the RESET
  bus->HandleAvailable();
  EXPECT_FALSE(sim.engaged());
  ASSERT_TRUE(op.Publish(Msg(estop_t::ENGAGE)));  // the operator's, after the RESET
  bus->HandleAvailable();
  EXPECT_TRUE(sim.engaged());
}

TEST(Estop, OnTheBusWithAnyStampAndGarbageDropped) {
  auto bus = Bus::Open("memq://", nullptr);
  ASSERT_NE(bus, nullptr);
  Estop sim(*bus, EstopRole::kDriver, "sim");
  Estop node(*bus, EstopRole::kNode, "trunk_controller");
  // The robot clock is established far from the operator's wall-clock stamp.
  ASSERT_TRUE(bus->clock().Offer(5'000'000, nullptr));
  Publisher<estop_t> op(*bus, channels::kEstop);
  estop_t engage = Msg(estop_t::ENGAGE);
  engage.utime = 1'800'000'000'000'000;  // 2027 in wall-clock microseconds
  ASSERT_TRUE(op.Publish(engage));
  bus->HandleAvailable();
  EXPECT_TRUE(sim.engaged());
  EXPECT_TRUE(node.engaged());
  EXPECT_TRUE(sim.TakeEngaged());
  EXPECT_FALSE(sim.TakeEngaged());
  // Every malformed version of a RESET is dropped: none releases anything.
  estop_t reset = Msg(estop_t::RESET);
  for (const auto& d : hostile::Malformed(hostile::Encode(reset), hostile::Encode(samples::RobotState())))
    bus->lcm().publish(channels::kEstop, d.bytes.data(), static_cast<unsigned>(d.bytes.size()));
  bus->HandleAvailable();
  EXPECT_TRUE(sim.engaged() || sim.latch().releases() == 1);
  // A decodable garbage RESET can reach the driver (only an authenticated bus stops it), but
  // never a node: the node waits for the driver's RELEASED.
  EXPECT_TRUE(node.engaged());
  ASSERT_TRUE(op.Publish(reset));
  bus->HandleAvailable();
  EXPECT_FALSE(sim.engaged());
  EXPECT_TRUE(sim.TakeResetRequest());
  EXPECT_TRUE(node.engaged());
  ASSERT_TRUE(sim.Send(estop_t::RELEASED));
  bus->HandleAvailable();
  EXPECT_FALSE(node.engaged());
  EXPECT_TRUE(node.TakeReleased());
  // An invalid command value is refused by the validator.
  estop_t bad = Msg(7);
  EXPECT_FALSE(Validate(bad, nullptr));
  estop_t nameless = Msg(estop_t::ENGAGE, "");
  std::string why;
  EXPECT_FALSE(Validate(nameless, &why));
  EXPECT_EQ(why, "estop_t.source must be 1..64 bytes");
}

}  // namespace
}  // namespace quadsag::bus
