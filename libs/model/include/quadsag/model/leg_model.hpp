#pragma once
// One 3-DoF HyQ leg (HAA, HFE, KFE): foot forward kinematics in the trunk frame B, the foot
// Jacobian and an analytic inverse kinematics. No allocation anywhere.
#include <array>

#include "quadsag/model/description.hpp"
#include "quadsag/model/types.hpp"

namespace quadsag::model {

enum class LegId : int { kLF = 0, kRF, kLH, kRH };
inline constexpr int kLegCount = 4;
const char* LegName(LegId leg);

enum class LegIkStatus {
  kOk,
  kOutOfReach,     // the foot is farther than the straight leg or nearer than the folded one
  kOutsideLimits,  // reachable, but only with a joint beyond its limit
  kInvalidInput,   // NaN
};
const char* LegIkStatusName(LegIkStatus status);

struct LegIkResult {
  LegIkStatus status = LegIkStatus::kInvalidInput;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  // HAA, HFE, KFE (valid when kOk)
};

class LegModel {
 public:
  LegModel(const LegsDescription& legs, LegId id);

  // p_BFoot: foot centre in B.
  Eigen::Vector3d FootPosition(const Eigen::Vector3d& q) const;
  // d p_BFoot / dq (3x3, in B).
  Eigen::Matrix3d FootJacobian(const Eigen::Vector3d& q) const;
  // Joint angles that put the foot centre at p_BFoot, with the knee on the side given by the
  // KFE limits (front knees bend backwards, hind knees forwards, as in the home posture).
  LegIkResult InverseKinematics(const Eigen::Vector3d& p_BFoot) const;
  // Link frames X_B{hip, upper, lower} at q.
  std::array<Eigen::Isometry3d, 3> LinkPoses(const Eigen::Vector3d& q) const;
  // Mass-weighted sum of the link CoMs in B (sum m_i p_BCom_i), for the whole-robot CoM.
  Eigen::Vector3d FirstMassMoment(const Eigen::Vector3d& q) const;

  LegId id() const { return id_; }
  double mass() const { return mass_; }
  const Eigen::Vector3d& lower_limits() const { return lower_; }
  const Eigen::Vector3d& upper_limits() const { return upper_; }
  const Eigen::Vector3d& home_q() const { return home_q_; }
  bool WithinLimits(const Eigen::Vector3d& q, double tolerance = 1e-9) const;

 private:
  LegId id_;
  Eigen::Vector3d p_BHaa_;
  double s_haa_, s_hfe_, s_kfe_;  // axis signs: HAA about s x, HFE/KFE about s y
  double d_, l1_, l2_;            // HFE offset, upper and lower lengths
  Eigen::Vector3d lower_, upper_, home_q_;
  std::array<MassProperties, 3> links_;
  double mass_ = 0;
};

}  // namespace quadsag::model
