#include "quadsag/model/types.hpp"

namespace quadsag::model {

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

MassProperties MassProperties::From(const InertialDescription& d) {
  return MassProperties{d.mass, d.com, d.inertia.ToMatrix()};
}

MassProperties MassProperties::Transformed(const Eigen::Isometry3d& X_GF) const {
  const Eigen::Matrix3d R = X_GF.linear();
  return MassProperties{mass, X_GF * com, R * inertia * R.transpose()};
}

MassProperties MassProperties::Combined(const MassProperties& other) const {
  const double m = mass + other.mass;
  if (m <= 0) return MassProperties{};
  const Eigen::Vector3d c = (mass * com + other.mass * other.com) / m;
  // Parallel-axis theorem: I_c + m (|d|^2 1 - d d^T), d from the new CoM.
  auto shifted = [&c](const MassProperties& b) -> Eigen::Matrix3d {
    const Eigen::Vector3d d = b.com - c;
    return b.inertia + b.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  return MassProperties{m, c, shifted(*this) + shifted(other)};
}

}  // namespace quadsag::model
