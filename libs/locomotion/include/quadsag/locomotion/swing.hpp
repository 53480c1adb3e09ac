#pragma once
// Swing-foot trajectories and Raibert footholds, all in the world frame W.
#include <Eigen/Core>

namespace quadsag::locomotion {

struct SwingPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // foot centre
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // its velocity
};

// Foot from lift-off p0 to touch-down p1 over `duration` seconds, at progress s in [0, 1].
// Horizontal: smoothstep (zero velocity at both ends). Vertical: the same blend between the end
// heights plus a bump 64 s^3 (1 - s)^3 that peaks at `height` mid-swing, also with zero velocity
// at both ends, so the foot leaves and lands vertically.
SwingPoint SwingTrajectory(const Eigen::Vector3d& p0_W, const Eigen::Vector3d& p1_W, double height,
                           double duration, double s);

struct FootholdInput {
  Eigen::Vector3d p_W_nominal = Eigen::Vector3d::Zero();  // nominal foot place under the hip now
  Eigen::Vector3d r_W_nominal = Eigen::Vector3d::Zero();  // that place relative to the base, in W
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();          // measured base velocity
  Eigen::Vector3d v_W_des = Eigen::Vector3d::Zero();      // commanded base velocity
  double yaw_rate_des = 0;                                // rad/s
  double time_to_touchdown = 0;                           // s
  double stance_duration = 0;                             // s
  double capture_gain = 0;                                // s
  double max_step = 0.25;                                 // m
  double ground_z = 0;                                    // foot centre height on the ground
};

// Raibert foothold: the nominal place carried to touch-down by the commanded motion, plus half a
// stance of the hip's commanded velocity (linear plus yaw rate times the lever), plus the
// capture term k (v - v_des). The offset from the nominal place is clamped to max_step.
Eigen::Vector3d RaibertFoothold(const FootholdInput& in);

}  // namespace quadsag::locomotion
