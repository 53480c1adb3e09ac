// Held-object detection from the fingers (held_object.hpp).
#include "quadsag/arm_control/held_object.hpp"

#include <gtest/gtest.h>

namespace quadsag::arm_control {
namespace {

constexpr double kDt = 0.001;

TEST(HeldObjectDetector, FingersThatStallOnSomethingHoldItAfterTheSettleTime) {
  HeldObjectDetector d;
  const HeldObjectOptions o;
  // Closing from 0.085 at 0.1 m/s: moving, never held.
  double opening = 0.085;
  for (int i = 0; i < 200; ++i) {
    opening -= 0.1 * kDt;
    EXPECT_FALSE(d.Update(true, opening, 0.0, kDt, o));
  }
  // Stalled at 0.065 with a force and 0.2 mm of contact jitter: held after 0.1 s, not before.
  int ticks = 0;
  while (!d.Update(true, 0.065 + (ticks % 2 ? 2e-4 : 0.0), 40.0, kDt, o) && ticks < 1000) ++ticks;
  // (the last 0.5 mm of the closing already counts as still: within the settle band)
  EXPECT_NEAR(ticks * kDt, o.settle_time, 0.006);
  // A slip of 3 mm keeps it held (latched) ...
  EXPECT_TRUE(d.Update(true, 0.062, 40.0, kDt, o));
  // ... fingers closed past min_opening (the object slipped out) release it.
  EXPECT_FALSE(d.Update(true, 0.004, 40.0, kDt, o));
}

TEST(HeldObjectDetector, NoForceOrAnOpenCommandIsNotHolding) {
  HeldObjectDetector d;
  const HeldObjectOptions o;
  for (int i = 0; i < 500; ++i) EXPECT_FALSE(d.Update(true, 0.05, 0.0, kDt, o));  // no force
  for (int i = 0; i < 500; ++i) d.Update(true, 0.05, 30.0, kDt, o);
  EXPECT_TRUE(d.holding());
  EXPECT_FALSE(d.Update(false, 0.05, 30.0, kDt, o));  // opened
}

}  // namespace
}  // namespace quadsag::arm_control
