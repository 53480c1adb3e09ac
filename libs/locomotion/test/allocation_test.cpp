// TrunkController::Step must not allocate: a global operator new counts every allocation.
#include <gtest/gtest.h>

#include "quadsag/testing/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "controller_fixture.hpp"

// Allocations are counted by quadsag::testing (linked into this test).

namespace quadsag::locomotion::testing {
namespace {

TEST(TrunkControllerAllocation, StepDoesNotAllocate) {
  const model::RobotDescription desc = LoadRobot();
  TrunkController controller(desc, LoadConfig());
  robot_state_t s = HomeState(controller.model(), 0, desc.trunk.nominal_height);
  base_command_t c = Command(base_command_t::GAIT_TROT, 0);
  c.v_B[0] = 0.3;
  c.w_B[2] = 0.2;
  controller.Step(s, c, 0);  // warm-up
  const long before = quadsag::testing::AllocationCount();
  for (int k = 1; k < 2000; ++k) {
    s.utime = c.utime = 4000 * k;
    s.p_WB[0] = 0.0012 * k;
    s.v_WB_W[0] = 0.3;
    s.w_WB_B[2] = 0.2;
    s.leg_q[4] += 1e-4 * std::sin(0.1 * k);
    if (k == 500) c.gait = base_command_t::GAIT_STAND;
    if (k == 700) c.gait = base_command_t::GAIT_DAMP;
    if (k == 800) c.gait = base_command_t::GAIT_TROT;
    if (k == 900) c.utime = 0;  // stale
    if (k == 1000) s.leg_q[0] = std::nan("");
    if (k == 1001) s.leg_q[0] = 0;
    controller.Step(s, c, s.utime);
  }
  EXPECT_EQ(quadsag::testing::AllocationCount() - before, 0);
  EXPECT_GT(controller.status().ticks, 1000);
}

}  // namespace
}  // namespace quadsag::locomotion::testing
