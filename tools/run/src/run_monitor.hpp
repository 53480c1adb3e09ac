#pragma once
// Decides how a scenario run ended from what the bus shows: SIM_TRUTH alone judges the grasp
// (target lifted by success.lift_height and held for success.hold_time s of sim time) and a fall;
// BT_STATUS gives the phase times and, when the tree fails, the reason; SAG_COMMAND with SIM_TRUTH
// counts the grasp attempts and those on a target the hand had already displaced. No I/O: the
// process feeds it decoded messages and asks whether the run is over (unit-tested on fabricated
// ones).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/bt_status_t.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::run {

enum class Result {
  kNone,  // still running
  kGrasped,
  kNotFound,
  kLost,
  kApproachFailed,
  kGraspFailed,
  kFell,
  kTimeout,
  kDone,  // an experiment's mission tree succeeded (no grasp expected)
  kError,
};
const char* ResultName(Result r);  // "grasped", "not_found", ...; "running" for kNone

// m: a close counts as displaced when the target moved more than this (3D) since its reach began.
inline constexpr double kDisplacedDistance = 0.01;

struct MonitorConfig {
  double lift_height = 0.10;  // m above the start height
  double hold_time = 3.0;     // s of sim time
  double duration = 120.0;    // s of sim time, then timeout
  // True for the full SAG mission: the tree's success still needs SIM_TRUTH's grasp. False for
  // an experiment tree (scenario mission.tree): the tree's success ends the run as kDone.
  bool expect_grasp = true;
  // After the tree reports success, how long (s of sim time, beyond hold_time) SIM_TRUTH has to
  // confirm the grasp before the run is a grasp_failed.
  double confirm_grace = 3.0;
  // The E-stop's damping lets the trunk down onto the ground: while engaged, and for this long
  // (s of sim time) after the release while the robot stands up, a trunk on the ground is a
  // sit-down, not a fall, unless it tipped over (tilt beyond estop_sit_tilt, rad).
  double estop_stand_grace = 5.0;
  double estop_sit_tilt = 0.6;
};

struct Outcome {
  Result result = Result::kNone;
  std::string reason;                                                 // one line: why this result
  std::optional<double> t_found, t_aligned, t_approached, t_grasped;  // s of sim time
  double sim_time = 0.0;                                              // the last SIM_TRUTH time
  double max_lift = 0.0;                                              // m, highest target lift seen
  std::string last_phase;
  std::string held_instead;  // another object lifted and held (a distractor grasped), if any
  // Grasp attempts (SAG_COMMAND): the fingers commanded closed on the grasp pose after a reach,
  // and of those, the closes on a target that had moved more than kDisplacedDistance (SIM_TRUTH,
  // 3D) since that reach began: the open hand touched it on the way in.
  int closes = 0;
  int displaced_closes = 0;
};

class RunMonitor {
 public:
  explicit RunMonitor(const MonitorConfig& config) : config_(config) {}

  void OnSimTruth(const sim_truth_t& msg);
  void OnBtStatus(const bt_status_t& msg);
  // A reach begins on the rising edge of (ARM_GRASP_POSE and GRIPPER_OPEN): the target's position
  // in the latest SIM_TRUTH is kept (before any SIM_TRUTH showing the target, the next one's).
  // The rising edge of (ARM_GRASP_POSE and GRIPPER_CLOSE) after a reach is one close, displaced
  // when the target is now more than kDisplacedDistance from where it was; a close without a
  // reach since the last close, or with no target position at both ends, is not counted.
  void OnSagCommand(const sag_command_t& msg);
  // ESTOP: the driver's ENGAGE (repeated while latched) and RELEASED.
  void OnEstop(const estop_t& msg);
  // Ends the run as kError (a process died, no traffic, interrupted); the first call wins.
  void Fail(const std::string& reason);

  bool finished() const { return out_.result != Result::kNone; }
  bool has_truth() const { return has_truth_; }
  bool has_bt_status() const { return has_bt_; }
  const Outcome& outcome() const { return out_; }

 private:
  void Finish(Result r, const std::string& reason);
  // The reason a failed tree failed, from the phases the run reached (see tools/run/README.md).
  void ClassifyFailure(double t);

  MonitorConfig config_;
  Outcome out_;
  bool has_truth_ = false;
  std::vector<double> start_z_;  // per SIM_TRUTH object, its first height
  bool has_bt_ = false;
  std::optional<double> hold_start_;    // s, the current lifted-and-held interval began
  std::optional<double> tree_success_;  // s, the tree reported success
  // A tree failure waits for a grasp in progress (SIM_TRUTH decides, not the tree).
  std::optional<Result> pending_failure_;
  std::string pending_reason_;
  // The current attempt (the SAG tree re-searches after a lost target).
  std::string attempt_phase_;  // search, approach or grasp
  bool attempt_lost_ = false;  // a TargetTracked condition failed in this attempt
  int attempts_ = 0;
  // Grasp attempts: the target in the latest SIM_TRUTH, the previous SAG_COMMAND's edges, the
  // position the current reach began at (pending until a SIM_TRUTH shows the target).
  std::optional<std::array<double, 3>> target_p_;
  bool was_reach_ = false, was_close_ = false;
  bool reach_armed_ = false;  // a reach began and no close has ended it yet
  std::optional<std::array<double, 3>> reach_p_;
  bool estop_engaged_ = false;
  std::optional<double> estop_release_t_;  // s of sim time of the latest release
};

}  // namespace quadsag::run
