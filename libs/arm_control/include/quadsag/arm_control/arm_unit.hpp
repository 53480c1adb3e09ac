#pragma once
// The interface of the arm units: one class per SAG_COMMAND arm mode, each owning a joint group
// (joints 1-4, joints 5-7, or both) when the arbiter (arbiter.hpp) gives it to them.
//   Start():   the unit's command bit went on (the generator restarts from the current state).
//   Acquire(): the unit took over a joint group (holds and the servo start from here).
//   Step():    one tick as the group's owner: adds torques to tau / sets the driver joint PD.
//   Reached(): the unit's completion bit after Step(), 0 while running (the postures report
//              theirs whether they own a group or not: PostureUnit::CheckReached).
// Units hold only their own state; what the tick measured comes in ArmContext, the command they
// write in ArmUnitOutput. No allocation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_control/arm_tick.hpp"
#include "quadsag/arm_control/config.hpp"
#include "quadsag/arm_control/generators.hpp"
#include "quadsag/model/arm_model.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::arm_control {

enum class JointGroup : uint8_t { kUpper = 0, kLower = 1 };  // joints 1-4, joints 5-7

// Everything a unit reads in one tick.
struct ArmContext {
  const ArmControlConfig& config;
  const model::ArmModel& arm;
  const ArmTick& tick;
  const sag_command_t& sag;
  int32_t arm_units;             // active SAG_COMMAND arm units (0 without a fresh command)
  const WristCircle& circle;     // the search circle (from the wrist at home_q)
  const Eigen::Matrix3d& R_CEE;  // camera -> end-effector, constant
};

// What the units write in one tick.
struct ArmUnitOutput {
  arm_command_t& command;           // q_des, qd_des, kp, kd of the driver's joint PD
  ArmVector& tau;                   // tau_ff, h(q, qd) already in
  Eigen::Vector3d& wrist_target_A;  // for plots and tests
  double& image_error_norm;         // ARM_STATUS, kept while not servoing
};

// Joint-space PD on joint i: the driver's joint PD (joint_pd_in_driver), else a tau_ff term.
inline void SetJointPd(const ArmContext& ctx, ArmUnitOutput& out, int i, double q_des,
                       double qd_des, double kp, double kd) {
  if (ctx.config.joint_pd_in_driver) {
    out.command.q_des[i] = q_des;
    out.command.qd_des[i] = qd_des;
    out.command.kp[i] = kp;
    out.command.kd[i] = kd;
  } else {
    out.tau[i] += kp * (q_des - ctx.tick.q[i]) + kd * (qd_des - ctx.tick.qd[i]);
  }
}

class ArmUnit {
 public:
  virtual ~ArmUnit() = default;
  virtual void Start(const ArmContext& /*ctx*/) {}
  // The SAG_COMMAND side changed while the unit's bit stayed on.
  virtual void SideChanged(const ArmContext& /*ctx*/) {}
  virtual void Acquire(const ArmContext& /*ctx*/, JointGroup /*group*/) {}
  // `upper`/`lower`: the groups this call covers (a unit owning both is stepped once).
  virtual void Step(const ArmContext& ctx, bool upper, bool lower, ArmUnitOutput& out) = 0;
  virtual int32_t Reached() const { return 0; }

 protected:
  ArmUnit() = default;
  ArmUnit(const ArmUnit&) = default;
  ArmUnit& operator=(const ArmUnit&) = default;
};

}  // namespace quadsag::arm_control
