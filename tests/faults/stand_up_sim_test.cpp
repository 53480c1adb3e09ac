// A trunk controller that starts while the trunk has sagged in damping (its process crashed or
// stalled and the driver's watchdog took over) stands the robot up again instead of calling the
// low trunk a fall. On the real ODE simulator, with the trunk controller in the loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "sim_harness.hpp"

namespace quadsag::locomotion::testing {
namespace {

TEST(StandUp, AFreshControllerStandsUpFromTheDampingSag) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(0.5);
  const double standing = h.p_WB().z();
  // Damping (kp 0, kd as the driver's watchdog) until the trunk has settled low; a push down
  // takes it below the controller's fall height (0.30 m), as far as a longer outage would.
  h.command().gait = base_command_t::GAIT_DAMP;
  std::string error;
  ASSERT_TRUE(h.world().ApplyForce("trunk", Eigen::Vector3d(0, 0, -450), 3.0, &error)) << error;
  h.Run(4.0);
  const double sagged = h.controller().status().height;
  std::printf("standing %.3f m, sagged %.3f m above the feet (trunk z %.3f m)\n", standing, sagged,
              h.p_WB().z());
  ASSERT_LT(sagged, 0.30) << "the sag this test is about did not happen";
  EXPECT_FALSE(h.fallen());
  // A restarted process: a fresh controller state, a stand commanded.
  h.controller().Reset();
  h.command().gait = base_command_t::GAIT_STAND;
  double min_z = 1e9;
  h.Run(5.0, [&](double) { min_z = std::min(min_z, h.state().p_WB[2]); });
  std::printf("after the restart: %.3f m (lowest %.3f m), mode %d\n", h.p_WB().z(), min_z,
              static_cast<int>(h.controller().status().mode));
  EXPECT_FALSE(h.controller().status().fallen);
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStand);
  EXPECT_GT(h.p_WB().z(), standing - 0.05);
  EXPECT_FALSE(h.fallen());
}

}  // namespace
}  // namespace quadsag::locomotion::testing
