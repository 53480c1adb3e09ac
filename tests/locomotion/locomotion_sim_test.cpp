// The trunk controller on the real ODE simulator: standing, trotting, walking, turning,
// pitching, pushes and the safe behaviours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sim_harness.hpp"

namespace quadsag::locomotion::testing {
namespace {

TEST(LocomotionSim, StandsWhileTheArmSweeps) {
  SimHarness h;
  ASSERT_TRUE(h.ok()) << h.error();
  h.Run(1.0);
  const double start_height = h.p_WB().z();
  const model::FootPositions feet0 = h.FeetInWorld();
  const model::ArmVector home = h.world().model().arm().home_q();
  double min_h = 1e9, max_h = -1e9, max_slip = 0;
  h.Run(30.0, [&](double t) {
    if (std::getenv("LOCO_NOSWEEP") == nullptr) h.arm_q_des()[0] = home[0] + 0.8 * std::sin(2 * M_PI * 0.25 * (t - 1.0));
    const double z = h.state().p_WB[2];
    min_h = std::min(min_h, z);
    max_h = std::max(max_h, z);
    if (std::lround(t * 1000) % 100 == 0) {
      const model::FootPositions feet = h.FeetInWorld();
      for (int f = 0; f < 4; ++f) max_slip = std::max(max_slip, (feet[f] - feet0[f]).norm());
      if (std::getenv("LOCO_DEBUG") != nullptr && std::lround(t * 1000) % 1000 == 0) {
        std::printf("t %.1f p %.3f %.3f %.3f yaw %.4f feet", t, h.p_WB().x(), h.p_WB().y(),
                    h.p_WB().z(), h.yaw());
        for (int f = 0; f < 4; ++f)
          std::printf(" [%.3f %.3f %.3f]", feet[f].x() - feet0[f].x(), feet[f].y() - feet0[f].y(),
                      feet[f].z() - feet0[f].z());
        std::printf("\n");
        const auto& g = h.controller().grf();
        for (int f = 0; f < 4; ++f) std::printf(" f[%.1f %.1f %.1f]", g.f_W[f].x(), g.f_W[f].y(), g.f_W[f].z());
        std::printf(" wrench %s", "");
        for (int i = 0; i < 6; ++i) std::printf(" %.1f", h.controller().desired_wrench_W()[i]);
        std::printf("\n");
        for (int i = 0; i < 12; ++i) std::printf(" %.5f/%.5f", h.last_leg_command().q_des[i] - h.state().leg_q[i], h.last_leg_command().qd_des[i]);
        std::printf("\n");
      }
    }
  });
  std::printf("stand: height %.4f..%.4f (start %.4f), max foot slip %.4f m\n", min_h, max_h,
              start_height, max_slip);
  EXPECT_GT(min_h, start_height - 0.03);
  EXPECT_LT(max_h, start_height + 0.03);
  EXPECT_LT(max_slip, 0.02);
  EXPECT_FALSE(h.fallen());
  EXPECT_EQ(h.controller().status().mode, ControllerMode::kStand);
}

}  // namespace
}  // namespace quadsag::locomotion::testing

namespace quadsag::locomotion::testing {
namespace {
TEST(LocomotionSimDebug, DISABLED_JointPdOnlyCreep) {
  SimHarness h;
  ASSERT_TRUE(h.ok());
  auto& world = h.world();
  robot_state_t state;
  world.GetRobotState(&state);
  const model::FootPositions feet0 = world.model().FootPositionsInWorld(world.X_WB(), [&] {
    model::LegJointVector q; for (int i = 0; i < 12; ++i) q[i] = state.leg_q[i]; return q; }());
  const model::LegJointVector home = world.model().home_leg_q();
  const double weight = world.model().total_mass() * 9.81 / 4.0;
  for (int k = 0; k < 20000; ++k) {
    world.GetRobotState(&state);
    if (k % 4 == 0) {
      leg_command_t cmd{};
      cmd.utime = state.utime;
      for (int leg = 0; leg < 4; ++leg) {
        const auto& lm = world.model().leg(static_cast<model::LegId>(leg));
        const Eigen::Vector3d q(state.leg_q[3 * leg], state.leg_q[3 * leg + 1], state.leg_q[3 * leg + 2]);
        const Eigen::Vector3d tau = -lm.FootJacobian(q).transpose() * Eigen::Vector3d(0, 0, weight);
        for (int j = 0; j < 3; ++j) {
          cmd.q_des[3 * leg + j] = home[3 * leg + j];
          cmd.kp[3 * leg + j] = std::getenv("KP") ? std::atof(std::getenv("KP")) : 400;
          cmd.kd[3 * leg + j] = 26;
          cmd.tau_ff[3 * leg + j] = std::getenv("FF") ? tau[j] : 0;
        }
      }
      world.SetLegCommand(cmd);
    }
    arm_command_t a{};
    world.SetArmCommand(a);
    a.utime = state.utime;
    world.Step();
  }
  model::LegJointVector q; for (int i = 0; i < 12; ++i) q[i] = state.leg_q[i];
  const model::FootPositions feet = world.model().FootPositionsInWorld(world.X_WB(), q);
  for (int f = 0; f < 4; ++f) std::printf("foot %d moved %.4f %.4f\n", f, feet[f].x() - feet0[f].x(), feet[f].y() - feet0[f].y());
}
}  // namespace
}  // namespace quadsag::locomotion::testing
