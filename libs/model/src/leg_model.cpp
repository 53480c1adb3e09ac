#include "quadsag/model/leg_model.hpp"

#include <cmath>

namespace quadsag::model {
namespace {

Eigen::Matrix3d RotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix();
}
Eigen::Matrix3d RotY(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix();
}

double WrapToPi(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

}  // namespace

const char* LegName(LegId leg) {
  static const char* kNames[kLegCount] = {"lf", "rf", "lh", "rh"};
  const int i = static_cast<int>(leg);
  return i >= 0 && i < kLegCount ? kNames[i] : "unknown";
}

const char* LegIkStatusName(LegIkStatus status) {
  switch (status) {
    case LegIkStatus::kOk:
      return "ok";
    case LegIkStatus::kOutOfReach:
      return "out of reach";
    case LegIkStatus::kOutsideLimits:
      return "outside joint limits";
    case LegIkStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

LegModel::LegModel(const LegsDescription& legs, LegId id) : id_(id) {
  const LegDescription& leg = legs.legs.at(static_cast<std::size_t>(id));
  p_BHaa_ = leg.haa_position;
  s_haa_ = leg.haa_axis.x() > 0 ? 1.0 : -1.0;
  s_hfe_ = leg.hfe_axis.y() > 0 ? 1.0 : -1.0;
  s_kfe_ = leg.kfe_axis.y() > 0 ? 1.0 : -1.0;
  d_ = legs.hfe_offset;
  l1_ = legs.upper_leg_length;
  l2_ = legs.lower_leg_length;
  lower_ << leg.haa_limit.lower, leg.hfe_limit.lower, leg.kfe_limit.lower;
  upper_ << leg.haa_limit.upper, leg.hfe_limit.upper, leg.kfe_limit.upper;
  home_q_ = leg.home_q;
  links_ = {MassProperties::From(leg.hip.inertial), MassProperties::From(leg.upper.inertial),
            MassProperties::From(leg.lower.inertial)};
  mass_ = links_[0].mass + links_[1].mass + links_[2].mass;
}

bool LegModel::WithinLimits(const Eigen::Vector3d& q, double tolerance) const {
  return ((q - lower_).array() >= -tolerance).all() && ((upper_ - q).array() >= -tolerance).all();
}

// Sagittal-plane angles a = s_hfe q_hfe, b = s_kfe q_kfe (positive a swings the foot
// backwards); the leg plane is then rolled about x by t = s_haa q_haa.
Eigen::Vector3d LegModel::FootPosition(const Eigen::Vector3d& q) const {
  const double t = s_haa_ * q(0), a = s_hfe_ * q(1), b = s_kfe_ * q(2);
  const double x = -l1_ * std::sin(a) - l2_ * std::sin(a + b);
  const double z = -d_ - l1_ * std::cos(a) - l2_ * std::cos(a + b);
  return p_BHaa_ + Eigen::Vector3d(x, -std::sin(t) * z, std::cos(t) * z);
}

Eigen::Matrix3d LegModel::FootJacobian(const Eigen::Vector3d& q) const {
  const double t = s_haa_ * q(0), a = s_hfe_ * q(1), b = s_kfe_ * q(2);
  const double st = std::sin(t), ct = std::cos(t);
  const double z = -d_ - l1_ * std::cos(a) - l2_ * std::cos(a + b);
  // Partial derivatives of the sagittal x, z with respect to a and b.
  const double dx_da = -l1_ * std::cos(a) - l2_ * std::cos(a + b);
  const double dx_db = -l2_ * std::cos(a + b);
  const double dz_da = l1_ * std::sin(a) + l2_ * std::sin(a + b);
  const double dz_db = l2_ * std::sin(a + b);
  Eigen::Matrix3d J;
  J.col(0) << 0.0, -ct * z * s_haa_, -st * z * s_haa_;
  J.col(1) << dx_da * s_hfe_, -st * dz_da * s_hfe_, ct * dz_da * s_hfe_;
  J.col(2) << dx_db * s_kfe_, -st * dz_db * s_kfe_, ct * dz_db * s_kfe_;
  return J;
}

LegIkResult LegModel::InverseKinematics(const Eigen::Vector3d& p_BFoot) const {
  LegIkResult result;
  if (!p_BFoot.allFinite()) return result;
  const Eigen::Vector3d p = p_BFoot - p_BHaa_;
  // Leg plane: (y, z) = r (-sin t, cos t) * zs with zs the signed sagittal z; the foot may lie
  // below (zs < 0) or, with a strongly folded leg, above (zs > 0) the HAA axis.
  const double r = std::hypot(p.y(), p.z());
  const double u = -p.x();  // forward sagittal coordinate measured backwards
  bool reachable = false;
  bool have_solution = false;
  double best_distance = 0;
  for (int branch = 0; branch < 2; ++branch) {
    const double zs = branch == 0 ? -r : r;
    const double t = std::atan2(-p.y() / (zs == 0 ? -1.0 : zs), p.z() / (zs == 0 ? -1.0 : zs));
    const double h = -zs - d_;  // l1 cos a + l2 cos(a + b)
    const double cos_b = (u * u + h * h - l1_ * l1_ - l2_ * l2_) / (2 * l1_ * l2_);
    if (cos_b < -1.0 - 1e-12 || cos_b > 1.0 + 1e-12) continue;
    reachable = true;
    const double b_abs = std::acos(std::clamp(cos_b, -1.0, 1.0));
    for (double b : {b_abs, -b_abs}) {
      const double a = std::atan2(u, h) - std::atan2(l2_ * std::sin(b), l1_ + l2_ * std::cos(b));
      const Eigen::Vector3d q(WrapToPi(t) * s_haa_, WrapToPi(a) * s_hfe_, WrapToPi(b) * s_kfe_);
      if (!WithinLimits(q, 1e-9)) continue;
      const double distance = (q - home_q_).squaredNorm();
      if (!have_solution || distance < best_distance) {
        have_solution = true;
        best_distance = distance;
        result.q = q;
      }
    }
  }
  result.status = have_solution ? LegIkStatus::kOk
                  : reachable   ? LegIkStatus::kOutsideLimits
                                : LegIkStatus::kOutOfReach;
  return result;
}

std::array<Eigen::Isometry3d, 3> LegModel::LinkPoses(const Eigen::Vector3d& q) const {
  std::array<Eigen::Isometry3d, 3> X;
  X[0] = Eigen::Isometry3d::Identity();
  X[0].translation() = p_BHaa_;
  X[0].linear() = RotX(s_haa_ * q(0));
  X[1] = X[0] * Eigen::Translation3d(0, 0, -d_);
  X[1].linear() = X[0].linear() * RotY(s_hfe_ * q(1));
  X[2] = X[1] * Eigen::Translation3d(0, 0, -l1_);
  X[2].linear() = X[1].linear() * RotY(s_kfe_ * q(2));
  return X;
}

Eigen::Vector3d LegModel::FirstMassMoment(const Eigen::Vector3d& q) const {
  const auto X = LinkPoses(q);
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) s += links_[i].mass * (X[i] * links_[i].com);
  return s;
}

}  // namespace quadsag::model
