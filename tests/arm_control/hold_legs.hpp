#pragma once
// The arm tests' stand-in for the trunk controller: the legs held at the stance by joint PD plus
// each leg's static share of the weight, so the arm can be tested on a still trunk.
#include <Eigen/Core>

#include "quadsag/leg_command_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sim/world.hpp"

namespace quadsag::testing {

inline leg_command_t HoldLegs(const sim::World& world, const robot_state_t& state) {
  leg_command_t cmd{};
  cmd.utime = state.utime;
  const model::LegJointVector home = world.model().home_leg_q();
  const double weight = world.model().total_mass() * 9.81 / 4.0;
  for (int leg = 0; leg < 4; ++leg) {
    const auto& lm = world.model().leg(static_cast<model::LegId>(leg));
    const Eigen::Vector3d q(state.leg_q[3 * leg], state.leg_q[3 * leg + 1],
                            state.leg_q[3 * leg + 2]);
    const Eigen::Vector3d tau = -lm.FootJacobian(q).transpose() * Eigen::Vector3d(0, 0, weight);
    for (int j = 0; j < 3; ++j) {
      const int i = 3 * leg + j;
      cmd.q_des[i] = home[i];
      cmd.kp[i] = 400;
      cmd.kd[i] = 26;
      cmd.tau_ff[i] = tau[j];
    }
  }
  return cmd;
}

}  // namespace quadsag::testing
