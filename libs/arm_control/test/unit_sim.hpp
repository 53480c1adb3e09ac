#pragma once
// Test support for the unit tests: the robot's arm model and the config, a tick measured from
// (q, qd) like ArmController::ReadState does, and a small simulation of the arm (the driver's
// joint PD closed at 4 kHz, forward dynamics of the model) with a unit owning some joints and a
// joint hold the others.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "arm_fixture.hpp"
#include "quadsag/arm_control/arm_unit.hpp"
#include "quadsag/arm_control/joint_units.hpp"
#include "quadsag/model/description.hpp"

namespace quadsag::arm_control::testing {

class UnitSim : public ArmFixture {
 protected:
  void SetUp() override {
    ArmFixture::SetUp();
    if (HasFatalFailure()) return;
    arm_->set_gravity_A((X_WB_.linear() * arm_->X_BA().linear()).transpose() *
                        Eigen::Vector3d(0, 0, -9.81));
    model::ArmKinematics kin;
    arm_->ForwardKinematics(config_.home_q, &kin);
    const Eigen::Vector3d p_wrist = kin.pose(model::ArmFrame::kWrist).translation();
    circle_.radius = p_wrist.head<2>().norm();
    circle_.height = p_wrist.z();
    circle_.left_limit = config_.wrist_left_limit;
    circle_.right_limit = config_.wrist_right_limit;
    R_CEE_ = kin.pose(model::ArmFrame::kCamera).linear().transpose() *
             kin.pose(model::ArmFrame::kEndEffector).linear();
    Measure(config_.home_q, ArmVector::Zero());
  }

  void Measure(const ArmVector& q, const ArmVector& qd) {
    q_ = q;
    qd_ = qd;
    tick_.q = q;
    tick_.qd = qd;
    tick_.X_WB = X_WB_;
    arm_->ForwardKinematics(q, &tick_.kin);
    arm_->Jacobian(tick_.kin, model::ArmFrame::kEndEffector, &tick_.J_ee);
    arm_->Jacobian(tick_.kin, model::ArmFrame::kCamera, &tick_.J_cam);
    arm_->Jacobian(tick_.kin, model::ArmFrame::kToolCentre, &tick_.J_tool);
    tick_.p_A_wrist = tick_.kin.pose(model::ArmFrame::kWrist).translation();
  }

  ArmContext Context() const {
    return ArmContext{config_, *arm_, tick_, sag_, sag_.arm_units, circle_, R_CEE_};
  }

  // One 1 ms controller tick: `unit` owns the groups given, the joint hold the others.
  void Tick(ArmUnit& unit, bool upper, bool lower) {
    const ArmContext ctx = Context();
    for (int i = 0; i < 7; ++i) {
      command_.q_des[i] = q_[i];
      command_.qd_des[i] = 0;
      command_.kp[i] = 0;
      command_.kd[i] = config_.driver_damping[i];
    }
    tau_ = arm_->BiasTorque(q_, qd_);
    ArmUnitOutput out{command_, tau_, wrist_target_A_, image_error_norm_};
    unit.Step(ctx, upper, lower, out);
    if (!upper || !lower) hold_.Step(ctx, !upper, !lower, out);
    // The driver closes its joint PD on top of tau_ff.
    const int substeps = 4;
    const double h = config_.dt / substeps;
    for (int s = 0; s < substeps; ++s) {
      ArmVector tau = tau_;
      for (int i = 0; i < 7; ++i)
        tau[i] += command_.kp[i] * (command_.q_des[i] - q_[i]) +
                  command_.kd[i] * (command_.qd_des[i] - qd_[i]);
      qd_ += h * arm_->ForwardDynamics(q_, qd_, tau);
      q_ += h * qd_;
    }
    Measure(q_, qd_);
  }

  // Starts `unit` (and the hold of the other joints) from the current state.
  void Begin(ArmUnit& unit, bool upper, bool lower) {
    const ArmContext ctx = Context();
    unit.Start(ctx);
    if (upper) unit.Acquire(ctx, JointGroup::kUpper);
    if (lower) unit.Acquire(ctx, JointGroup::kLower);
    hold_.Acquire(ctx, JointGroup::kUpper);
    hold_.Acquire(ctx, JointGroup::kLower);
  }

  // Runs `unit` until it reports `bit` (returns the seconds it took) or max_s passes (-1).
  double RunUntilReached(ArmUnit& unit, bool upper, bool lower, int32_t bit, double max_s) {
    const int n = static_cast<int>(max_s / config_.dt);
    for (int i = 0; i < n; ++i) {
      Tick(unit, upper, lower);
      if (unit.Reached() & bit) return (i + 1) * config_.dt;
    }
    return -1;
  }

  WristCircle circle_;
  Eigen::Matrix3d R_CEE_ = Eigen::Matrix3d::Identity();
  sag_command_t sag_{};
  ArmTick tick_;
  ArmVector q_ = ArmVector::Zero(), qd_ = ArmVector::Zero(), tau_ = ArmVector::Zero();
  arm_command_t command_{};
  Eigen::Vector3d wrist_target_A_ = Eigen::Vector3d::Zero();
  double image_error_norm_ = 0;
  JointHoldUnit hold_;
};

}  // namespace quadsag::arm_control::testing
