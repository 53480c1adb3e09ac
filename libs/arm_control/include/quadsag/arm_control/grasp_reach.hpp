#pragma once
// Whether the arm can execute a grasp from the stance the grasp units will put the robot in:
// BASE_MOVE_FORWARD_GRASP turns the trunk to face the pre-grasp and walks until it is between
// min_reach and workspace_reach from the arm base A; BASE_ADJUST_PITCH crouches and pitches for
// a low grasp. From that predicted stance the tool centre's pre-grasp, grasp and lifted poses are
// solved with the arm model's IK, seeded from the search posture, and every joint must stay a
// margin inside its limits. A candidate that fails would burn the reach timeout: the supervisor
// drops it before trying and says why.
#include <string>

#include "quadsag/arm_control/config.hpp"
#include "quadsag/grasp_t.hpp"
#include "quadsag/model/arm_model.hpp"

namespace quadsag::arm_control {

struct GraspReachOptions {
  double joint_margin = 0.05;           // rad inside each joint limit
  double position_tolerance = 0.01;     // m, IK residual accepted
  double orientation_tolerance = 0.08;  // rad
  double lift_height = 0.20;            // m, the lifted pose above the grasp
};

struct GraspReachResult {
  bool reachable = false;
  std::string why;  // empty when reachable: "grasp: joint 4 at its limit", "pre-grasp: ..."
  Eigen::Isometry3d X_WB_stance = Eigen::Isometry3d::Identity();
};

// The trunk pose the grasp units reach for `grasp` starting from X_WB_now (standing height
// from X_WB_now unless the grasp crouches).
Eigen::Isometry3d PredictGraspStance(const grasp_t& grasp, const Eigen::Isometry3d& X_WB_now,
                                     const model::ArmModel& arm, const ArmControlConfig& config);

// q_now, when given, are the arm's present joints: the IK starts from them (else from home), as
// the grasp units' path does. The pose impedance converges locally: a pose solvable only on
// another branch (from home) is one the arm stalls short of, a joint at its limit (sag_0142).
GraspReachResult CheckGraspReach(const grasp_t& grasp, const Eigen::Isometry3d& X_WB_now,
                                 const model::ArmModel& arm, const ArmControlConfig& config,
                                 const GraspReachOptions& options,
                                 const model::ArmVector* q_now = nullptr);

}  // namespace quadsag::arm_control
