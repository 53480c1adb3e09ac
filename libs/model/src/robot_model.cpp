#include "quadsag/model/robot_model.hpp"

namespace quadsag::model {

RobotModel::RobotModel(const RobotDescription& desc)
    : arm_(desc),
      legs_{LegModel(desc.legs, LegId::kLF), LegModel(desc.legs, LegId::kRF),
            LegModel(desc.legs, LegId::kLH), LegModel(desc.legs, LegId::kRH)},
      trunk_(MassProperties::From(desc.trunk.link.inertial)) {}

FootPositions RobotModel::FootPositionsInBase(const LegJointVector& q) const {
  FootPositions p;
  for (int i = 0; i < kLegCount; ++i) p[i] = legs_[i].FootPosition(q.segment<3>(3 * i));
  return p;
}

FootPositions RobotModel::FootPositionsInWorld(const Eigen::Isometry3d& X_WB,
                                               const LegJointVector& q) const {
  FootPositions p = FootPositionsInBase(q);
  for (auto& f : p) f = X_WB * f;
  return p;
}

double RobotModel::total_mass() const {
  double m = trunk_.mass + arm_.total_mass();
  for (const auto& l : legs_) m += l.mass();
  return m;
}

Eigen::Vector3d RobotModel::CenterOfMass(const LegJointVector& q_legs,
                                         const ArmVector& q_arm) const {
  Eigen::Vector3d moment = trunk_.mass * trunk_.com;
  for (int i = 0; i < kLegCount; ++i) moment += legs_[i].FirstMassMoment(q_legs.segment<3>(3 * i));
  ArmKinematics kin;
  arm_.ForwardKinematics(q_arm, &kin);
  for (int b = 0; b <= kArmDof; ++b) {
    const MassProperties& L = arm_.link_mass(b);
    moment += L.mass * (arm_.X_BA() * (kin.X_AL[b] * L.com));
  }
  return moment / total_mass();
}

LegJointVector RobotModel::home_leg_q() const {
  LegJointVector q;
  for (int i = 0; i < kLegCount; ++i) q.segment<3>(3 * i) = legs_[i].home_q();
  return q;
}

}  // namespace quadsag::model
