#include "quadsag/locomotion/gait.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quadsag::locomotion {
namespace {

constexpr double kDt = 0.004;

TEST(GaitScheduler, StandsUntilATrotIsAsked) {
  GaitScheduler gait(GaitConfig{});
  for (int i = 0; i < 10; ++i) gait.Update(kDt, false);
  EXPECT_FALSE(gait.trotting());
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_TRUE(gait.InStance(leg));
}

TEST(GaitScheduler, TrotMovesDiagonalPairsTogetherWithTheDutyFactor) {
  GaitConfig config;
  config.period = 0.5;
  config.duty_factor = 0.6;
  GaitScheduler gait(config);
  gait.Update(kDt, true);
  ASSERT_TRUE(gait.trotting());
  int stance_ticks[kLegs] = {0, 0, 0, 0};
  const int ticks = 125;  // one period
  for (int i = 0; i < ticks; ++i) {
    gait.Update(kDt, true);
    EXPECT_EQ(gait.InStance(0), gait.InStance(3));  // LF with RH
    EXPECT_EQ(gait.InStance(1), gait.InStance(2));  // RF with LH
    // At least one pair always stands.
    EXPECT_TRUE(gait.InStance(0) || gait.InStance(1));
    for (int leg = 0; leg < kLegs; ++leg) stance_ticks[leg] += gait.InStance(leg) ? 1 : 0;
  }
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_NEAR(stance_ticks[leg], 0.6 * ticks, 1.5) << leg;
}

TEST(GaitScheduler, StartsWithAllFeetDownAndThePairBLiftingFirst) {
  GaitScheduler gait(GaitConfig{});
  gait.Update(kDt, true);
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_TRUE(gait.InStance(leg)) << leg;
  // Pair B lifts at phase duty - 0.5 = 0.1, i.e. after 0.05 s.
  for (int i = 0; i < 14; ++i) gait.Update(kDt, true);
  EXPECT_FALSE(gait.InStance(1));
  EXPECT_FALSE(gait.InStance(2));
  EXPECT_TRUE(gait.InStance(0));
  EXPECT_TRUE(gait.InStance(3));
}

TEST(GaitScheduler, SwingProgressRunsFromZeroToOne) {
  GaitScheduler gait(GaitConfig{});
  gait.Update(kDt, true);
  double last = -1;
  bool seen_swing = false;
  for (int i = 0; i < 125; ++i) {
    gait.Update(kDt, true);
    if (!gait.InStance(1)) {
      const double s = gait.SwingProgress(1);
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, 1.0);
      if (seen_swing) {
        EXPECT_GT(s, last);
      }
      EXPECT_NEAR(gait.SwingTimeLeft(1), (1 - s) * gait.swing_duration(), 1e-12);
      last = s;
      seen_swing = true;
    } else {
      EXPECT_EQ(gait.SwingProgress(1), 0.0);
    }
  }
  EXPECT_TRUE(seen_swing);
  EXPECT_GT(last, 0.9);
}

TEST(GaitScheduler, StopsOnlyAtATouchDown) {
  GaitScheduler gait(GaitConfig{});
  gait.Update(kDt, true);
  for (int i = 0; i < 30; ++i) gait.Update(kDt, true);  // phase 0.24: pair B swinging
  ASSERT_FALSE(gait.InStance(1));
  gait.Update(kDt, false);
  EXPECT_TRUE(gait.trotting());  // the swinging pair must land first
  EXPECT_TRUE(gait.stopping());
  int ticks = 1;
  while (gait.trotting() && ticks < 200) {
    // Until it stops, a stopping trot still keeps one pair down.
    EXPECT_TRUE(gait.InStance(0) || gait.InStance(1));
    gait.Update(kDt, false);
    ++ticks;
  }
  EXPECT_FALSE(gait.trotting());
  // Pair B touches down at phase 0.5: 0.26 cycles = 0.13 s = ~33 ticks after phase 0.24.
  EXPECT_NEAR(ticks, 33, 2);
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_TRUE(gait.InStance(leg));
}

TEST(GaitScheduler, AStopCanBeCancelled) {
  GaitScheduler gait(GaitConfig{});
  gait.Update(kDt, true);
  for (int i = 0; i < 30; ++i) gait.Update(kDt, true);
  gait.Update(kDt, false);
  gait.Update(kDt, true);
  EXPECT_FALSE(gait.stopping());
  for (int i = 0; i < 100; ++i) gait.Update(kDt, true);
  EXPECT_TRUE(gait.trotting());
}

TEST(GaitScheduler, BadTimeStepsDoNotAdvance) {
  GaitScheduler gait(GaitConfig{});
  gait.Update(kDt, true);
  gait.Update(kDt, true);
  const double phase = gait.phase();
  gait.Update(std::nan(""), true);
  gait.Update(-1.0, true);
  EXPECT_EQ(gait.phase(), phase);
}

}  // namespace
}  // namespace quadsag::locomotion
