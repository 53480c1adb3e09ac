#include "quadsag/locomotion/swing.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace quadsag::locomotion {

SwingPoint SwingTrajectory(const Eigen::Vector3d& p0_W, const Eigen::Vector3d& p1_W, double height,
                           double duration, double s) {
  s = std::clamp(s, 0.0, 1.0);
  const double inv_t = duration > 1e-6 ? 1.0 / duration : 0.0;
  const double blend = s * s * (3.0 - 2.0 * s);
  const double blend_rate = 6.0 * s * (1.0 - s) * inv_t;
  const double u = s * (1.0 - s);
  const double bump = 64.0 * u * u * u;
  const double bump_rate = 192.0 * u * u * (1.0 - 2.0 * s) * inv_t;
  SwingPoint out;
  out.p_W = p0_W + blend * (p1_W - p0_W);
  out.p_W.z() += height * bump;
  out.v_W = blend_rate * (p1_W - p0_W);
  out.v_W.z() += height * bump_rate;
  return out;
}

Eigen::Vector3d RaibertFoothold(const FootholdInput& in) {
  const Eigen::Vector3d w_des(0, 0, in.yaw_rate_des);
  const Eigen::Vector3d v_hip_des = in.v_W_des + w_des.cross(in.r_W_nominal);
  // Where the nominal place will be at touch-down if the base follows the command.
  const Eigen::Vector3d reference = in.p_W_nominal + v_hip_des * in.time_to_touchdown;
  Eigen::Vector3d offset =
      v_hip_des * (0.5 * in.stance_duration) + in.capture_gain * (in.v_W - in.v_W_des);
  offset.z() = 0;
  const double norm = offset.norm();
  if (norm > in.max_step && norm > 0) offset *= in.max_step / norm;
  Eigen::Vector3d p = reference + offset;
  p.z() = in.ground_z;
  return p;
}

}  // namespace quadsag::locomotion
