#pragma once
// The trunk controller: one pure Step per 250 Hz tick from ROBOT_STATE and BASE_COMMAND to
// LEG_COMMAND. All state is explicit in the object, all workspace is preallocated: Step never
// allocates and gives the same output for the same inputs and history.
//
// Pipeline per tick: safety checks -> references (ramped command) -> gait schedule -> base PD on
// position/orientation/velocity giving a desired wrench about the whole robot's CoM (the arm's
// mass included through RobotModel::CenterOfMass and total_mass) -> ground-reaction-force QP over
// the stance feet -> tau_ff = G_leg(q) - J^T f for stance legs -> swing trajectories to Raibert
// footholds -> joint PD targets (stiff for swing, light for stance).
//
// State estimate: on hardware the base pose and twist would come from a state estimator. Here the
// controller takes robot_state_t's p_WB, quat_WB, v_WB_W and w_WB_B as that estimate (the
// simulator fills them with the true values).
//
// Safety (all on the robot clock):
//  - state stale (utime - state.utime > stale_timeout) or command stale
//    (|state.utime - command.utime| > stale_timeout, or the command not finite / out of range):
//    hold a stand at the height the robot had when the inputs went stale;
//  - a fall (|roll| or |pitch| > fall_tilt, trunk height above ground < fall_height): damping
//    (kp = 0, kd = damping_kd, tau_ff = 0), latched until Reset() or the robot clock restarts;
//    a controller that starts (or restarts: a crashed process, damping ended) with the trunk
//    upright but below fall_height (the driver's damping let it sag) stands up first: the
//    height check applies once the trunk is above fall_height again;
//  - GAIT_DAMP commanded: damping while it is commanded;
//  - non-finite state: damping for that tick, counted. NaN never leaves Step.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "quadsag/base_command_t.hpp"
#include "quadsag/leg_command_t.hpp"
#include "quadsag/locomotion/config.hpp"
#include "quadsag/locomotion/gait.hpp"
#include "quadsag/locomotion/grf_qp.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/model/robot_model.hpp"
#include "quadsag/robot_state_t.hpp"

namespace quadsag::locomotion {

enum class ControllerMode : int8_t {
  kStand,          // standing on command
  kTrot,           // trotting (also while stopping)
  kStaleHold,      // inputs stale: holding a stand
  kDampCommanded,  // GAIT_DAMP
  kFallen,         // fall detected: damping, latched
  kInvalidInput,   // non-finite state this tick: damping
};
const char* ControllerModeName(ControllerMode mode);

struct TrunkControllerStatus {
  ControllerMode mode = ControllerMode::kStand;
  bool trotting = false;
  bool state_stale = false;
  bool command_stale = false;
  bool fallen = false;
  const char* detail = "";  // static text: why the mode is not the commanded one
  GrfStatus qp_status = GrfStatus::kNoStance;
  int qp_iterations = 0;
  double wrench_error = 0;  // |achieved - desired| of the QP, N and N m mixed
  double roll = 0, pitch = 0, yaw = 0, height = 0;  // measured; height above the ground estimate
  int64_t ticks = 0;
  int64_t invalid_inputs = 0;
  int64_t stale_ticks = 0;
  int64_t ik_failures = 0;
  int64_t qp_failures = 0;
  int64_t clock_restarts = 0;
};

class TrunkController {
 public:
  TrunkController(const model::RobotDescription& robot, const TrunkControllerConfig& config);

  // One tick. `utime` is the robot time now (in the process: the utime of `state`).
  // The returned command is stamped with state.utime.
  leg_command_t Step(const robot_state_t& state, const base_command_t& command, int64_t utime);
  // Back to the initial state (counters kept); the next Step re-latches references.
  void Reset();

  const TrunkControllerStatus& status() const { return status_; }
  const TrunkControllerConfig& config() const { return config_; }
  const model::RobotModel& model() const { return model_; }
  const GaitScheduler& gait() const { return gait_; }
  // Last tick's internals, for tests and logging.
  const Vector6d& desired_wrench_W() const { return wrench_W_; }
  const GrfSolution& grf() const { return grf_; }
  const std::array<Eigen::Vector3d, kLegs>& foot_targets_W() const { return foot_target_W_; }

 private:
  struct Kinematics {
    Eigen::Matrix3d R_WB;
    Eigen::Vector3d p_WB, v_WB_W, w_WB_B;
    model::LegJointVector q, qd;
    std::array<Eigen::Vector3d, kLegs> p_BFoot, p_WFoot;
    std::array<Eigen::Matrix3d, kLegs> J_B;
    Eigen::Vector3d p_WCom;
    double roll = 0, pitch = 0, yaw = 0;
  };
  struct Command {
    int8_t gait = base_command_t::GAIT_STAND;
    double vx = 0, vy = 0, wz = 0, height = 0, roll = 0, pitch = 0;
  };

  bool ReadState(const robot_state_t& state);
  Command EffectiveCommand(const base_command_t& command, bool stale);
  void LatchReferences();
  void UpdateReferences(const Command& cmd, double dt);
  void ComputeWrench();
  Eigen::Vector3d LegGravityTorque(int leg) const;
  Eigen::Vector3d JointRates(int leg, const Eigen::Vector3d& v_BFoot_rel) const;
  void FillLeg(int leg, const Eigen::Vector3d& q_des, const Eigen::Vector3d& qd_des,
               const Eigen::Vector3d& tau_ff, double kp, double kd, leg_command_t* out) const;
  Eigen::Vector3d SqueezeForce(int leg, const std::array<bool, kLegs>& stance) const;
  leg_command_t Damping(const robot_state_t& state) const;

  TrunkControllerConfig config_;
  model::RobotModel model_;
  GaitScheduler gait_;
  GrfQp qp_;
  double mass_ = 0;
  double foot_radius_ = 0;
  double effort_limit_ = 0;
  std::array<Eigen::Vector3d, kLegs> nominal_BFoot_{};  // home foot places in B

  // Explicit controller state.
  bool clock_started_ = false;
  int64_t last_utime_ = 0;
  bool references_valid_ = false;
  bool holding_ = false;
  double hold_height_ = 0;
  bool fallen_ = false;
  bool rising_ = false;  // started upright below fall_height: standing up, no height check yet
  double prev_cmd_wz_ = 0;
  Eigen::Vector3d p_ref_W_ = Eigen::Vector3d::Zero();  // trunk origin; z unused (height_ref_)
  Eigen::Vector3d v_ref_W_ = Eigen::Vector3d::Zero();
  double yaw_ref_ = 0, wz_ref_ = 0, height_ref_ = 0, roll_ref_ = 0, pitch_ref_ = 0;
  double ground_foot_z_ = 0;  // foot-centre height of the stance feet
  std::array<bool, kLegs> was_stance_{};
  std::array<Eigen::Vector3d, kLegs> anchor_W_{};   // stance foot place
  std::array<Eigen::Vector3d, kLegs> liftoff_W_{};  // swing start
  std::array<Eigen::Vector3d, kLegs> foot_target_W_{};
  std::array<Eigen::Vector3d, kLegs> last_q_des_{};

  // Per-tick workspace.
  Kinematics kin_;
  GrfProblem problem_;
  GrfSolution grf_;
  Vector6d wrench_W_ = Vector6d::Zero();
  TrunkControllerStatus status_;
};

}  // namespace quadsag::locomotion
