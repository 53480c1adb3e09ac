// TrunkController::Step must not allocate: a global operator new counts every allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controller_fixture.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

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
  const long before = g_allocations.load();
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
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(controller.status().ticks, 1000);
}

}  // namespace
}  // namespace quadsag::locomotion::testing
