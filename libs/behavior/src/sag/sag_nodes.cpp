#include "quadsag/behavior/sag/sag_nodes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/base_command_t.hpp"

namespace quadsag::behavior::sag {
namespace {

using Cmd = sag_command_t;
constexpr int32_t kBaseShift = 16;
// lcm-gen constants are anonymous enums; combine them as plain integers.
constexpr int32_t Bit(int32_t b) {
  return b;
}  // ARM_STATUS.reached carries base bits << 16

enum class Completion {
  kReached,
  kAtSideLimit,
  kYawAligned,
  kObjectGrasped,
  kLifted,
  kHeldFor  // the object still in the gripper after the node's `msec`
};

struct UnitSpec {
  int32_t arm_units = 0;
  int32_t base_units = 0;
  int32_t done_bits = 0;  // in ARM_STATUS.reached
  Completion completion = Completion::kReached;
  int8_t gait = base_command_t::GAIT_STAND;
  int8_t gripper_mode = arm_command_t::GRIPPER_HOLD;
  bool uses_grasp = false;
  bool has_side = false;
  bool lift = false;  // the grasp pose raised by SagOptions::lift_height, from the grasp itself
};

bool HasGrasp(const SagContext& ctx) {
  return ctx.grasp_index >= 0 && ctx.grasp_index < ctx.num_grasps;
}

bool FreshTarget3d(const SagContext& ctx, int64_t within_us) {
  return ctx.has_target_3d && ctx.now_us - ctx.target_3d_us <= within_us;
}

// A fresh sighting whose box the image border does not cut: one to compare positions with.
bool FreshWholeTarget3d(const SagContext& ctx, int64_t within_us) {
  return FreshTarget3d(ctx, within_us) && ctx.target_3d_whole;
}

// Notes where the target is seen relative to the selected grasp (TargetNearGrasp's reference);
// false, and the reference unchanged, without a fresh 3D sighting.
bool NoteTargetOffset(SagContext* ctx) {
  const int64_t within_us = std::llround(ctx->options.detection_max_age_s * 1e6);
  if (!HasGrasp(*ctx) || !FreshWholeTarget3d(*ctx, within_us)) return false;
  const grasp_t& g = ctx->grasps[static_cast<std::size_t>(ctx->grasp_index)];
  ctx->grasp_target_offset = {ctx->p_W_target[0] - g.p_W_tcp[0], ctx->p_W_target[1] - g.p_W_tcp[1]};
  return true;
}

// Selects candidate `index` and notes where the target was seen relative to it.
void SelectGrasp(SagContext* ctx, int index) {
  ctx->grasp_index = index;
  ctx->grasp_target_offset = {0.0, 0.0};
  ctx->grasp_correction = {0.0, 0.0};
  NoteTargetOffset(ctx);
}

// ORs a unit's contribution into this tick's SAG_COMMAND.
void EmitUnits(SagContext* ctx, const UnitSpec& spec, Side side, double distance) {
  Cmd& cmd = ctx->out->command;
  cmd.arm_units |= spec.arm_units;
  cmd.base_units |= spec.base_units;
  if (spec.has_side) cmd.side = static_cast<int8_t>(side);
  if (spec.gait == base_command_t::GAIT_TROT) cmd.gait = spec.gait;
  if (spec.gripper_mode != arm_command_t::GRIPPER_HOLD) {
    cmd.gripper_mode = spec.gripper_mode;
    cmd.gripper_force = ctx->options.gripper_force;
  }
  if (spec.base_units & Cmd::BASE_MOVE_FORWARD_DISTANCE) cmd.ee_object_distance = distance;
  if (spec.uses_grasp && HasGrasp(*ctx)) {
    cmd.has_grasp = true;
    cmd.grasp = ctx->grasps[static_cast<std::size_t>(ctx->grasp_index)];
    for (int i = 0; i < 2; ++i) {  // the closed-loop reach's shift (TrackTarget)
      cmd.grasp.p_W_tcp[i] += ctx->grasp_correction[static_cast<std::size_t>(i)];
      cmd.grasp.p_W_pregrasp[i] += ctx->grasp_correction[static_cast<std::size_t>(i)];
    }
    if (spec.lift) {
      // A straight Cartesian lift at the grasp speed: the old grasp point is the "pre-grasp"
      // of the raised one. A joint-space move would swing the object out of the fingers.
      for (int i = 0; i < 3; ++i) cmd.grasp.p_W_pregrasp[i] = cmd.grasp.p_W_tcp[i];
      cmd.grasp.p_W_tcp[2] += ctx->options.lift_height;
    }
  }
}

class UnitAction : public StatefulActionNode {
 public:
  UnitAction(const NodeConfig& c, SagContext* ctx, UnitSpec spec)
      : StatefulActionNode(c), ctx_(ctx), spec_(spec) {}

 protected:
  NodeStatus OnStart() override {
    start_sequence_ = ctx_->out->command.sequence;
    side_ = Side::kLeft;
    if (spec_.has_side && !GetInput("side", &side_)) return NodeStatus::kFailure;
    if (FindPort("yaw_tolerance") && !GetInput("yaw_tolerance", &yaw_tolerance_)) {
      return NodeStatus::kFailure;
    }
    if (FindPort("ee_object_distance") && !GetInput("ee_object_distance", &distance_)) {
      return NodeStatus::kFailure;
    }
    if (FindPort("msec") && !GetInput("msec", &msec_)) return NodeStatus::kFailure;
    if (spec_.uses_grasp && !HasGrasp(*ctx_)) return NodeStatus::kFailure;  // none selected
    start_ee_height_ = ctx_->has_arm_status ? ctx_->arm_status.p_W_ee[2] : 0.0;
    start_us_ = ctx_->now_us;
    Emit();
    return NodeStatus::kRunning;
  }

  NodeStatus OnRunning() override {
    const NodeStatus s = Evaluate();
    if (s == NodeStatus::kRunning) Emit();
    return s;
  }

  void OnHalted() override {}  // it stops contributing units from the next command on

 private:
  void Emit() { EmitUnits(ctx_, spec_, side_, distance_); }

  NodeStatus Evaluate() const {
    if (!ctx_->has_arm_status) return NodeStatus::kRunning;
    const arm_status_t& st = ctx_->arm_status;
    if (st.sag_sequence < start_sequence_) return NodeStatus::kRunning;  // not our command yet
    const bool reached = (st.reached & spec_.done_bits) == spec_.done_bits;
    switch (spec_.completion) {
      case Completion::kReached:
        return reached ? NodeStatus::kSuccess : NodeStatus::kRunning;
      case Completion::kAtSideLimit:
        return (side_ == Side::kLeft ? st.at_left_limit : st.at_right_limit) ? NodeStatus::kSuccess
                                                                             : NodeStatus::kRunning;
      case Completion::kYawAligned:
        return (st.target_visible && std::abs(st.yaw_error) <= yaw_tolerance_ && reached)
                   ? NodeStatus::kSuccess
                   : NodeStatus::kRunning;
      case Completion::kLifted:
        // Up by most of the lift with the object still held; the last centimetres under the
        // object's unmodelled weight do not matter.
        if (!st.object_in_gripper) return NodeStatus::kFailure;  // dropped
        return (reached ||
                st.p_W_ee[2] - start_ee_height_ >= kLiftFraction * ctx_->options.lift_height)
                   ? NodeStatus::kSuccess
                   : NodeStatus::kRunning;
      case Completion::kHeldFor:
        if (!st.object_in_gripper) return NodeStatus::kFailure;  // dropped while held up
        return ctx_->now_us - start_us_ >= int64_t{msec_} * 1000 ? NodeStatus::kSuccess
                                                                 : NodeStatus::kRunning;
      case Completion::kObjectGrasped:
        if (st.object_in_gripper) return NodeStatus::kSuccess;
        if (st.gripper_opening <= ctx_->options.empty_gripper_opening) {
          return NodeStatus::kFailure;  // closed on nothing
        }
        return NodeStatus::kRunning;
    }
    return NodeStatus::kFailure;
  }

  SagContext* ctx_;
  UnitSpec spec_;
  // 15 of the 20 cm: once done, the supervisor holds the joints, and the arm sags a little.
  static constexpr double kLiftFraction = 0.75;
  int64_t start_sequence_ = 0;
  int64_t start_us_ = 0;
  int msec_ = 0;
  double start_ee_height_ = 0;
  Side side_ = Side::kLeft;
  double yaw_tolerance_ = 0.05;
  double distance_ = 0.60;
};

// SUCCESS while the target was seen within the last within_msec of robot time.
class TargetVisible : public ConditionNode {
 public:
  TargetVisible(const NodeConfig& c, SagContext* ctx) : ConditionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<int>("within_msec", 300, "max age of the latest sighting")};
  }

 protected:
  NodeStatus Check() override {
    int within = 0;
    if (!GetInput("within_msec", &within)) return NodeStatus::kFailure;
    const bool seen =
        ctx_->last_seen_us >= 0 && ctx_->now_us - ctx_->last_seen_us <= int64_t{within} * 1000;
    return seen ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }

 private:
  SagContext* ctx_;
};

// FAILURE (and moved = true) when a fresh 3D sighting of the target is farther than
// `tolerance` (horizontally) from where it was seen relative to the selected grasp's tool
// centre when the grasp was selected: the object moved away from the spot the grasp was
// computed for. SUCCESS otherwise, also while the target is not seen (the close view loses
// small objects) and without a selected grasp.
// Condition nodes have no start or halt hook: one not ticked for a while (200 ms, ten ticks)
// is checking anew (a new reach), not continuing its last check.
class ResumeGap {
 public:
  // True on the first tick of a new activation.
  bool Begins(int64_t now_us) {
    const bool begins = now_us - last_us_ > kGapUs;
    last_us_ = now_us;
    return begins;
  }

 private:
  static constexpr int64_t kGapUs = 200000;
  int64_t last_us_ = std::numeric_limits<int64_t>::min() / 2;
};

class TargetNearGrasp : public ConditionNode {
 public:
  TargetNearGrasp(const NodeConfig& c, SagContext* ctx) : ConditionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("tolerance", 0.07, "m, how far the target may move"),
            InputPort<int>("within_msec", 300, "max age of the 3D sighting"),
            InputPort<int>("persist_msec", 0, "time the sightings must stay beyond tolerance"),
            InputPort<double>("cut_margin", 0.0,
                              "m more for a sighting whose box the image border cuts"),
            OutputPort<bool>("moved", "set true when it fails")};
  }

 protected:
  NodeStatus Check() override {
    double tolerance = 0, cut_margin = 0;
    int within = 0, persist = 0;
    if (!GetInput("tolerance", &tolerance) || !GetInput("within_msec", &within) ||
        !GetInput("persist_msec", &persist) || !GetInput("cut_margin", &cut_margin)) {
      return NodeStatus::kFailure;
    }
    // Not ticked for a while: a new check (a new reach), not the end of the last one.
    if (gap_.Begins(ctx_->now_us)) far_since_us_ = -1;
    if (!FreshTarget3d(*ctx_, int64_t{within} * 1000) || !HasGrasp(*ctx_)) {
      return NodeStatus::kSuccess;
    }
    const grasp_t& g = ctx_->grasps[static_cast<std::size_t>(ctx_->grasp_index)];
    const double d = std::hypot(ctx_->p_W_target[0] - g.p_W_tcp[0] - ctx_->grasp_target_offset[0],
                                ctx_->p_W_target[1] - g.p_W_tcp[1] - ctx_->grasp_target_offset[1]);
    if (d <= tolerance + (ctx_->target_3d_whole ? 0.0 : cut_margin)) {
      far_since_us_ = -1;
      return NodeStatus::kSuccess;
    }
    if (far_since_us_ < 0) far_since_us_ = ctx_->target_3d_us;
    if (ctx_->target_3d_us - far_since_us_ < int64_t{persist} * 1000) return NodeStatus::kSuccess;
    SetOutput("moved", true);
    return NodeStatus::kFailure;
  }

 private:
  SagContext* ctx_;
  int64_t far_since_us_ = -1;  // sighting time of the first of the far sightings in a row
  ResumeGap gap_;
};

// Where the end-effector (ARM_STATUS.p_W_ee, the flange) is with the tool centre at p_W_tcp
// of the selected grasp, shifted by the reach correction: tool_centre_offset behind it along
// the approach (the grasp frame's x). False without a valid grasp orientation.
bool FlangeAtTcp(const SagContext& ctx, const double* p_W_tcp, Eigen::Vector3d* p_W_ee) {
  const grasp_t& g = ctx.grasps[static_cast<std::size_t>(ctx.grasp_index)];
  const Eigen::Quaterniond q(g.quat_WG[0], g.quat_WG[1], g.quat_WG[2], g.quat_WG[3]);
  if (!(q.norm() > 0.5)) return false;
  const Eigen::Vector3d approach = q.normalized().toRotationMatrix().col(0);
  Eigen::Vector3d p(p_W_tcp[0], p_W_tcp[1], p_W_tcp[2]);
  p.x() += ctx.grasp_correction[0];
  p.y() += ctx.grasp_correction[1];
  *p_W_ee = p - ctx.options.tool_centre_offset * approach;
  return true;
}

// The closed-loop reach (beside ReachGrasp in a ReactiveSequence). Each fresh 3D sighting goes
// into a ring; the median of the latest `sightings` of them, relative to the first full ring's
// median of this reach, is how far the object moved since the reach began. Up to max_shift
// (horizontally) it shifts the commanded grasp (SagContext::grasp_correction, on top of the
// shift it had when the reach began); beyond it, or with the median dropped by more than
// tip_drop (tipped), for persist_msec, it fails: the attempt ends before the hand meets the
// object, and the next one looks again and re-plans. No fresh sighting (the hand in the view
// at the end of the reach): the shift stays. The median, not the latest sighting: the wrist
// camera's centroid of a still object jitters with the view by a centimetre or two.
class TrackTarget : public ConditionNode {
 public:
  TrackTarget(const NodeConfig& c, SagContext* ctx) : ConditionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<bool>("enabled", true, "false: always SUCCESS, no shift"),
            InputPort<double>("max_shift", 0.02, "m, largest horizontal correction"),
            InputPort<double>("tip_drop", 0.04, "m, a centroid this much lower: tipped"),
            InputPort<int>("sightings", 5, "median over this many latest sightings"),
            InputPort<int>("within_msec", 300, "max age of the 3D sighting"),
            InputPort<int>("persist_msec", 300, "time beyond max_shift or tip_drop to fail"),
            InputPort<double>("from_pregrasp", 0.0,
                              "m; > 0: tracking starts with the hand this close to the pre-grasp")};
  }

 protected:
  NodeStatus Check() override {
    bool enabled = true;
    double max_shift = 0, tip_drop = 0, from_pregrasp = 0;
    int sightings = 0, within = 0, persist = 0;
    if (!GetInput("enabled", &enabled) || !GetInput("max_shift", &max_shift) ||
        !GetInput("tip_drop", &tip_drop) || !GetInput("sightings", &sightings) ||
        !GetInput("within_msec", &within) || !GetInput("persist_msec", &persist) ||
        !GetInput("from_pregrasp", &from_pregrasp) || sightings < 1 ||
        sightings > kMaxTrackSightings) {
      return NodeStatus::kFailure;
    }
    if (!enabled) return NodeStatus::kSuccess;
    if (gap_.Begins(ctx_->now_us)) Reset();  // a new reach
    if (!HasGrasp(*ctx_)) return NodeStatus::kSuccess;
    // From the pre-grasp on only: on the way there the hand turns and the view of the object
    // changes most (the centroid of a still box drifted 2 cm).
    if (from_pregrasp > 0 && !at_pregrasp_) {
      if (!HandAtPregrasp(from_pregrasp)) return NodeStatus::kSuccess;
      at_pregrasp_ = true;
    }
    if (!FreshWholeTarget3d(*ctx_, int64_t{within} * 1000) ||
        ctx_->target_3d_us == last_sighting_us_) {
      return NodeStatus::kSuccess;
    }
    last_sighting_us_ = ctx_->target_3d_us;
    ring_[static_cast<std::size_t>(next_ % kMaxTrackSightings)] = ctx_->p_W_target;
    ++next_;
    if (next_ < sightings) return NodeStatus::kSuccess;
    const std::array<double, 3> med = Median(sightings);
    if (!has_reference_) {
      reference_ = med;
      base_correction_ = ctx_->grasp_correction;
      has_reference_ = true;
      return NodeStatus::kSuccess;
    }
    const double dx = med[0] - reference_[0], dy = med[1] - reference_[1];
    const double drop = reference_[2] - med[2];
    if (std::hypot(dx, dy) <= max_shift && drop <= tip_drop) {
      ctx_->grasp_correction = {base_correction_[0] + dx, base_correction_[1] + dy};
      beyond_since_us_ = -1;
      return NodeStatus::kSuccess;
    }
    if (beyond_since_us_ < 0) beyond_since_us_ = ctx_->target_3d_us;
    if (ctx_->target_3d_us - beyond_since_us_ < int64_t{persist} * 1000) {
      return NodeStatus::kSuccess;
    }
    return NodeStatus::kFailure;
  }

 private:
  void Reset() {
    next_ = 0;
    has_reference_ = false;
    at_pregrasp_ = false;
    beyond_since_us_ = -1;
    last_sighting_us_ = -1;
  }
  // The end-effector within `within` of where it is with the tool centre at the pre-grasp.
  bool HandAtPregrasp(double within) const {
    if (!ctx_->has_arm_status) return false;
    const grasp_t& g = ctx_->grasps[static_cast<std::size_t>(ctx_->grasp_index)];
    Eigen::Vector3d p_ee_at_pre;
    if (!FlangeAtTcp(*ctx_, g.p_W_pregrasp, &p_ee_at_pre)) return false;
    const double* e = ctx_->arm_status.p_W_ee;
    return (Eigen::Vector3d(e[0], e[1], e[2]) - p_ee_at_pre).norm() <= within;
  }
  // Per-axis median of the latest n sightings (n odd or even: the upper middle).
  std::array<double, 3> Median(int n) {
    std::array<double, 3> m{};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (int i = 0; i < n; ++i) {
        const int k = (next_ - 1 - i) % kMaxTrackSightings;
        scratch_[static_cast<std::size_t>(i)] = ring_[static_cast<std::size_t>(k)][axis];
      }
      std::nth_element(scratch_.begin(), scratch_.begin() + n / 2, scratch_.begin() + n);
      m[axis] = scratch_[static_cast<std::size_t>(n / 2)];
    }
    return m;
  }

  SagContext* ctx_;
  std::array<std::array<double, 3>, kMaxTrackSightings> ring_{};
  std::array<double, kMaxTrackSightings> scratch_{};
  int next_ = 0;  // sightings pushed in this reach
  bool has_reference_ = false;
  bool at_pregrasp_ = false;
  std::array<double, 3> reference_{};
  std::array<double, 2> base_correction_{};
  int64_t beyond_since_us_ = -1;
  int64_t last_sighting_us_ = -1;
  ResumeGap gap_;
};

// Beside ReachGrasp: fails when the end-effector has moved less than `min_motion` for `msec`
// (robot time) while the reach is not done: the hand stopped against the object's rim or at a
// joint limit. Without it such a reach burned the whole reach timeout (12 s) pressing on the
// object; failing early starts the next attempt from a fresh view. The pre-grasp wait (at most
// pregrasp_max_wait, 2 s) is shorter than the window. Motion, not progress towards the goal:
// counted as progress (1 cm closer to the pre-grasp or grasp), the check gave up on hands that
// settle slowly within 2-4 cm of the grasp and grasp in the end (sag_0180, sag_0193: the right
// category fell to 14/16 in the 200-draw batch at 3898d76), and fixed nothing that failed.
class ReachProgressing : public ConditionNode {
 public:
  ReachProgressing(const NodeConfig& c, SagContext* ctx) : ConditionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("min_motion", 0.01, "m the end-effector must move per window"),
            InputPort<int>("msec", 3000, "the window; <= 0: never fails")};
  }

 protected:
  NodeStatus Check() override {
    double min_motion = 0;
    int msec = 0;
    if (!GetInput("min_motion", &min_motion) || !GetInput("msec", &msec)) {
      return NodeStatus::kFailure;
    }
    if (gap_.Begins(ctx_->now_us)) anchor_us_ = -1;  // a new reach
    if (msec <= 0 || !ctx_->has_arm_status) return NodeStatus::kSuccess;
    const double* p = ctx_->arm_status.p_W_ee;
    if (anchor_us_ < 0 ||
        std::hypot(p[0] - anchor_[0], p[1] - anchor_[1], p[2] - anchor_[2]) > min_motion) {
      anchor_ = {p[0], p[1], p[2]};
      anchor_us_ = ctx_->now_us;
      return NodeStatus::kSuccess;
    }
    return ctx_->now_us - anchor_us_ < int64_t{msec} * 1000 ? NodeStatus::kSuccess
                                                            : NodeStatus::kFailure;
  }

 private:
  SagContext* ctx_;
  std::array<double, 3> anchor_{};
  int64_t anchor_us_ = -1;
  ResumeGap gap_;
};

// Takes TargetNearGrasp's reference anew from the latest fresh sighting: once the wrist camera
// is above the object, whose centroid (a lying bottle's by 10 cm) differs from the far view's.
// SUCCESS also without a sighting (the reference stays).
class NoteTargetAtGrasp : public ActionNode {
 public:
  NoteTargetAtGrasp(const NodeConfig& c, SagContext* ctx) : ActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override {
    NoteTargetOffset(ctx_);
    return NodeStatus::kSuccess;
  }

 private:
  SagContext* ctx_;
};

// RUNNING until the target is seen in a camera frame taken after the node started: a view
// from where the robot is now (the timeout is a Timeout decorator in the tree).
class WaitForSighting : public StatefulActionNode {
 public:
  WaitForSighting(const NodeConfig& c, SagContext* ctx) : StatefulActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus OnStart() override {
    start_us_ = ctx_->now_us;
    return NodeStatus::kRunning;
  }
  NodeStatus OnRunning() override {
    return ctx_->last_seen_us >= start_us_ ? NodeStatus::kSuccess : NodeStatus::kRunning;
  }
  void OnHalted() override {}

 private:
  SagContext* ctx_;
  int64_t start_us_ = 0;
};

// RUNNING until the target has stayed still: its fresh 3D sightings within `tolerance` of one
// another for `msec` of frame time (the camera keeps servoing on it meanwhile, the base
// standing). A grasp computed on a sliding object is for a spot it has left. Once still, an
// object that slid out of the approach's reach (its end-effector distance off
// ee_object_distance by more than `max_offset`) fails the node with moved = true: the robot
// approaches it again. Without any 3D sighting (no depth) the window passes. The timeout is a
// Timeout decorator in the tree.
class WaitUntilStill : public StatefulActionNode {
 public:
  WaitUntilStill(const NodeConfig& c, SagContext* ctx) : StatefulActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("tolerance", 0.02, "m, how far a still target's sightings spread"),
            InputPort<int>("msec", 600, "time the target must stay within tolerance"),
            InputPort<double>("max_offset", 0.25, "m, off the approach's end distance"),
            OutputPort<bool>("moved", "set true when it slid out of reach")};
  }

 protected:
  NodeStatus OnStart() override {
    if (!GetInput("tolerance", &tolerance_) || !GetInput("msec", &msec_) ||
        !GetInput("max_offset", &max_offset_) || tolerance_ <= 0 || msec_ < 0 || max_offset_ <= 0)
      return NodeStatus::kFailure;
    has_reference_ = false;
    last_used_us_ = -1;
    start_us_ = ctx_->now_us;
    return OnRunning();
  }
  NodeStatus OnRunning() override {
    sag_command_t& cmd = ctx_->out->command;
    cmd.arm_units |= Bit(Cmd::ARM_WRIST_POSITION) | Bit(Cmd::ARM_VISUAL_SERVOING);
    const int64_t window_us = int64_t{msec_} * 1000;
    if (!has_reference_ && ctx_->now_us - start_us_ >= window_us &&
        !FreshTarget3d(*ctx_, window_us))
      return NodeStatus::kSuccess;
    if (!ctx_->has_target_3d || ctx_->target_3d_us == last_used_us_ ||
        ctx_->target_3d_us < start_us_ - window_us)
      return NodeStatus::kRunning;
    last_used_us_ = ctx_->target_3d_us;
    const auto& p = ctx_->p_W_target;
    if (!has_reference_ || std::hypot(p[0] - reference_[0], p[1] - reference_[1]) > tolerance_) {
      reference_ = {p[0], p[1]};
      reference_us_ = ctx_->target_3d_us;
      has_reference_ = true;
      return NodeStatus::kRunning;
    }
    if (ctx_->target_3d_us - reference_us_ < window_us) return NodeStatus::kRunning;
    if (ctx_->has_arm_status) {
      const arm_status_t& st = ctx_->arm_status;
      const double d = std::hypot(p[0] - st.p_W_ee[0], p[1] - st.p_W_ee[1]);
      if (std::abs(d - ctx_->options.ee_object_distance) > max_offset_) {
        SetOutput("moved", true);
        return NodeStatus::kFailure;
      }
    }
    return NodeStatus::kSuccess;
  }
  void OnHalted() override {}

 private:
  SagContext* ctx_;
  double tolerance_ = 0.02;
  int msec_ = 600;
  double max_offset_ = 0.25;
  bool has_reference_ = false;
  std::array<double, 2> reference_{};
  int64_t reference_us_ = 0;
  int64_t last_used_us_ = -1;
  int64_t start_us_ = 0;
};

// Keeps the robot placed for the selected grasp while its child runs (a view or a grasp request
// takes a while): the wrist above the grasp with the camera servoing on the target, the trunk
// crouched and pitched for it, the gripper open. Contributes only while the child is RUNNING,
// so the node after it starts from a command without these units.
class HoldPlacement : public DecoratorNode {
 public:
  HoldPlacement(const NodeConfig& c, SagContext* ctx, UnitSpec spec)
      : DecoratorNode(c), ctx_(ctx), spec_(spec) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override {
    if (!HasGrasp(*ctx_)) {
      child_->HaltNode();
      return NodeStatus::kFailure;
    }
    const NodeStatus s = child_->ExecuteTick();
    if (s != NodeStatus::kRunning) {
      child_->HaltNode();
      return s;
    }
    // The child may have replaced the candidates (a reply taken): the placement follows the
    // grasp selected now, if any.
    if (HasGrasp(*ctx_)) EmitUnits(ctx_, spec_, Side::kLeft, ctx_->options.ee_object_distance);
    return s;
  }

 private:
  SagContext* ctx_;
  UnitSpec spec_;
};

class ObjectInGripper : public ConditionNode {
 public:
  ObjectInGripper(const NodeConfig& c, SagContext* ctx) : ConditionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Check() override {
    return ctx_->has_arm_status && ctx_->arm_status.object_in_gripper ? NodeStatus::kSuccess
                                                                      : NodeStatus::kFailure;
  }

 private:
  SagContext* ctx_;
};

class CheckBool : public ConditionNode {
 public:
  using ConditionNode::ConditionNode;
  static PortList ProvidedPorts() {
    return {InputPort<bool>("value"), InputPort<bool>("expected", true, "")};
  }

 protected:
  NodeStatus Check() override {
    bool v = false;
    bool e = true;
    if (!GetInput("value", &v) || !GetInput("expected", &e)) return NodeStatus::kFailure;
    return v == e ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }
};

// Asks the detector for `class` (DETECTOR_TARGET, repeated every tick) until a DETECTIONS
// message reports that class; immediate SUCCESS when it already does.
class SetDetectorTarget : public StatefulActionNode {
 public:
  SetDetectorTarget(const NodeConfig& c, SagContext* ctx) : StatefulActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() { return {InputPort<std::string>("class", "object class")}; }

 protected:
  NodeStatus OnStart() override {
    const std::string* cls = GetInputPtr<std::string>("class");
    if (cls == nullptr || cls->empty()) return NodeStatus::kFailure;
    if (ctx_->detector_class == *cls && ctx_->last_class_confirmed_us >= 0) {
      return NodeStatus::kSuccess;
    }
    ctx_->detector_class.assign(cls->data(), cls->size());  // reserved: no allocation
    ctx_->last_class_confirmed_us = -1;
    start_us_ = ctx_->now_us;
    Emit();
    return NodeStatus::kRunning;
  }
  NodeStatus OnRunning() override {
    if (ctx_->last_class_confirmed_us >= start_us_) return NodeStatus::kSuccess;
    Emit();
    return NodeStatus::kRunning;
  }
  void OnHalted() override {}

 private:
  void Emit() {
    ctx_->out->has_detector_target = true;
    ctx_->out->detector_target.utime = ctx_->now_us;
    ctx_->out->detector_target.class_name.assign(ctx_->detector_class);
  }
  SagContext* ctx_;
  int64_t start_us_ = 0;
};

// Sends one GRASP_REQUEST and waits for the GRASP_CANDIDATES with its request id; FAILURE on a
// failure reply or an empty one (the timeout is a Timeout decorator in the tree). A successful
// reply replaces the candidates (none selected: SelectBestGrasp takes its best); otherwise
// the current ones and the selection stay.
class RequestGrasps : public StatefulActionNode {
 public:
  RequestGrasps(const NodeConfig& c, SagContext* ctx) : StatefulActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<std::string>("class", "class to compute grasps for"),
            InputPort<int>("max_grasps", 5, "top-K wanted")};
  }

 protected:
  NodeStatus OnStart() override {
    const std::string* cls = GetInputPtr<std::string>("class");
    int max_grasps = 0;
    if (cls == nullptr || !GetInput("max_grasps", &max_grasps) || max_grasps < 1) {
      return NodeStatus::kFailure;
    }
    grasp_request_t& req = ctx_->out->grasp_request;
    req.utime = ctx_->now_us;
    req.request_id = ctx_->next_request_id++;
    req.target_class.assign(cls->data(), cls->size());
    req.frame_utime = 0;
    req.use_box = false;
    req.max_grasps = std::min(max_grasps, kMaxGrasps);
    ctx_->out->has_grasp_request = true;
    ctx_->pending_request_id = req.request_id;
    ctx_->pending_request_utime = req.utime;
    ctx_->reply_received = false;
    return NodeStatus::kRunning;
  }
  NodeStatus OnRunning() override {
    if (!ctx_->reply_received) return NodeStatus::kRunning;
    ctx_->pending_request_id = 0;
    if (!ctx_->reply_success) return NodeStatus::kFailure;
    ctx_->has_replaced_grasp = HasGrasp(*ctx_);
    if (ctx_->has_replaced_grasp) {
      ctx_->replaced_grasp = ctx_->grasps[static_cast<std::size_t>(ctx_->grasp_index)];
    }
    const int n = ctx_->num_reply_grasps;
    for (int i = 0; i < n; ++i) {
      ctx_->grasps[static_cast<std::size_t>(i)] = ctx_->reply_grasps[static_cast<std::size_t>(i)];
    }
    ctx_->num_grasps = n;
    ctx_->grasp_index = -1;
    return NodeStatus::kSuccess;
  }
  void OnHalted() override { ctx_->pending_request_id = 0; }

 private:
  SagContext* ctx_;
};

// Selects the next grasp candidate (best first); FAILURE when none is left.
class NextGraspCandidate : public ActionNode {
 public:
  NextGraspCandidate(const NodeConfig& c, SagContext* ctx) : ActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {OutputPort<int>("index", "index of the selected candidate")};
  }

 protected:
  NodeStatus Tick() override {
    if (ctx_->grasp_index + 1 >= ctx_->num_grasps) return NodeStatus::kFailure;
    SelectGrasp(ctx_, ctx_->grasp_index + 1);
    SetOutput("index", ctx_->grasp_index);
    return NodeStatus::kSuccess;
  }

 private:
  SagContext* ctx_;
};

// Selects the best candidate of a reply not used yet; FAILURE when the current candidates have
// been tried already (or there are none): a retry must look again first, never take the next
// candidate of an old view. With near_previous > 0 (m) after a reply replaced a selected
// candidate (the close view), it takes the best new candidate whose pre-grasp is within that
// distance of the replaced one horizontally, i.e. the same grasp seen better, reached from where
// the base already is; when there is none it keeps the replaced candidate: walking the base again
// with the hand above the object knocks it (a tall bottle, sag_0014).
class SelectBestGrasp : public ActionNode {
 public:
  SelectBestGrasp(const NodeConfig& c, SagContext* ctx) : ActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {OutputPort<int>("index", "index of the selected candidate"),
            InputPort<double>("near_previous", 0.0,
                              "m; > 0: only a candidate this close to the replaced one")};
  }

 protected:
  NodeStatus Tick() override {
    if (ctx_->grasp_index != -1 || ctx_->num_grasps < 1) return NodeStatus::kFailure;
    double near = 0;
    if (!GetInput("near_previous", &near)) return NodeStatus::kFailure;
    int pick = 0;
    if (near > 0 && ctx_->has_replaced_grasp) {
      const double* p_old = ctx_->replaced_grasp.p_W_pregrasp;
      pick = -1;
      for (int i = 0; i < ctx_->num_grasps && pick < 0; ++i) {
        const grasp_t& g = ctx_->grasps[static_cast<std::size_t>(i)];
        if (std::hypot(g.p_W_pregrasp[0] - p_old[0], g.p_W_pregrasp[1] - p_old[1]) <= near)
          pick = i;
      }
      if (pick < 0) {  // none near: the replaced candidate stays
        ctx_->grasps[0] = ctx_->replaced_grasp;
        ctx_->num_grasps = 1;
        pick = 0;
      }
    }
    SelectGrasp(ctx_, pick);
    SetOutput("index", ctx_->grasp_index);
    return NodeStatus::kSuccess;
  }

 private:
  SagContext* ctx_;
};

// Search, once the target is seen: an object closer to the end-effector than `distance` (in the
// base xy plane) is under or behind the camera, where aligning with it swings the base (the
// end-effector's bearing to it flips) and loses it; the base steps back (BASE_MOVE_FORWARD_DISTANCE
// to `distance`, trotting, no turn), the wrist held at the near posture and the camera servoing
// on the object, until it is that far. SUCCESS at once when it already is; FAILURE when the
// target has not been seen for within_msec (the search starts over, from farther back).
class StepBack : public StatefulActionNode {
 public:
  StepBack(const NodeConfig& c, SagContext* ctx) : StatefulActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("distance", 0.35, "m, end-effector to object in base xy"),
            InputPort<int>("within_msec", 300, "max age of the latest sighting")};
  }

 protected:
  NodeStatus OnStart() override {
    if (!GetInput("distance", &distance_) || !GetInput("within_msec", &within_msec_) ||
        distance_ <= 0)
      return NodeStatus::kFailure;
    start_sequence_ = ctx_->out->command.sequence;
    stepping_ = false;
    return Check(/*any_status=*/true);
  }
  NodeStatus OnRunning() override { return Check(false); }
  void OnHalted() override {}

 private:
  NodeStatus Check(bool any_status) {
    if (ctx_->last_seen_us < 0 || ctx_->now_us - ctx_->last_seen_us > int64_t{within_msec_} * 1000)
      return NodeStatus::kFailure;
    if (!ctx_->has_arm_status) return NodeStatus::kRunning;
    const arm_status_t& st = ctx_->arm_status;
    // The distance from this tick's 3D sighting and the end-effector, else the arm controller's
    // (which may lag the sighting by a tick); unknown without either.
    double d = -1;
    if (ctx_->has_target_3d && ctx_->target_3d_us == ctx_->last_seen_us) {
      d = std::hypot(ctx_->p_W_target[0] - st.p_W_ee[0], ctx_->p_W_target[1] - st.p_W_ee[1]);
    } else if (st.target_visible && (any_status || st.sag_sequence >= start_sequence_)) {
      d = st.ee_object_distance;
    }
    if (d >= distance_ - kTolerance) return NodeStatus::kSuccess;
    if (d >= 0) stepping_ = true;
    if (stepping_) {
      sag_command_t& cmd = ctx_->out->command;
      cmd.arm_units |= Bit(Cmd::ARM_LOOK_NEAR) | Bit(Cmd::ARM_VISUAL_SERVOING);
      cmd.base_units |= Bit(Cmd::BASE_MOVE_FORWARD_DISTANCE);
      cmd.gait = base_command_t::GAIT_TROT;
      cmd.ee_object_distance = distance_;
    }
    return NodeStatus::kRunning;
  }

  static constexpr double kTolerance = 0.02;  // m, the unit's own distance tolerance
  SagContext* ctx_;
  double distance_ = 0.35;
  int within_msec_ = 300;
  int64_t start_sequence_ = 0;
  bool stepping_ = false;
};

// The search starts on the side where the target was last seen (left if never).
class SearchSides : public ActionNode {
 public:
  SearchSides(const NodeConfig& c, SagContext* ctx) : ActionNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {OutputPort<Side>("first", "side searched first"),
            OutputPort<Side>("second", "the other side")};
  }

 protected:
  NodeStatus Tick() override {
    const Side first = ctx_->last_seen_side;
    SetOutput("first", first);
    SetOutput("second", first == Side::kLeft ? Side::kRight : Side::kLeft);
    return NodeStatus::kSuccess;
  }

 private:
  SagContext* ctx_;
};

// Marks the SAG phase reported on BT_STATUS while its child is ticked.
class PhaseNode : public DecoratorNode {
 public:
  PhaseNode(const NodeConfig& c, SagContext* ctx) : DecoratorNode(c), ctx_(ctx) {}
  static PortList ProvidedPorts() {
    return {InputPort<Phase>("phase", "search, approach or grasp")};
  }

 protected:
  NodeStatus Tick() override {
    Phase p = Phase::kSearch;
    if (!GetInput("phase", &p)) return NodeStatus::kFailure;
    ctx_->phase = p;
    const NodeStatus s = child_->ExecuteTick();
    if (s != NodeStatus::kRunning) child_->HaltNode();
    return s;
  }

 private:
  SagContext* ctx_;
};

PortList SidePort() {
  return {InputPort<Side>("side", Side::kLeft, "left or right")};
}

}  // namespace

void RegisterSagNodes(NodeFactory* factory, SagContext* ctx) {
  using AC = arm_command_t;
  const int8_t kTrot = base_command_t::GAIT_TROT;
  auto unit = [&](const std::string& id, UnitSpec spec, PortList ports) {
    NodeManifest m{id, NodeKind::kAction, std::move(ports), 0, 0};
    factory->RegisterBuilder(std::move(m),
                             [ctx, spec](const NodeConfig& c) -> std::unique_ptr<TreeNode> {
                               return std::make_unique<UnitAction>(c, ctx, spec);
                             });
  };
  const int32_t kServo = Bit(Cmd::ARM_VISUAL_SERVOING);
  unit("HomePosture",
       {Bit(Cmd::ARM_HOME_POSTURE), 0, Bit(Cmd::ARM_HOME_POSTURE), Completion::kReached}, {});
  // The near search posture: the camera down at the ground 0.7-1.3 m ahead, below home's view.
  unit("LookNear", {Bit(Cmd::ARM_LOOK_NEAR), 0, Bit(Cmd::ARM_LOOK_NEAR), Completion::kReached}, {});
  // The end-effector keeps its height and roll while the wrist circles, so the camera looks
  // ahead again after a look-back.
  unit("WristCircle",
       {Bit(Cmd::ARM_WRIST_CIRCLE) | Bit(Cmd::ARM_EE_HEIGHT_ROLL), 0, 0, Completion::kAtSideLimit,
        base_command_t::GAIT_STAND, AC::GRIPPER_HOLD, false, true},
       SidePort());
  unit("LookBack",
       {Bit(Cmd::ARM_EE_LOOK_BACK), 0, Bit(Cmd::ARM_EE_LOOK_BACK), Completion::kReached,
        base_command_t::GAIT_STAND, AC::GRIPPER_HOLD, false, true},
       SidePort());
  unit("RotateBasePi",
       {Bit(Cmd::ARM_HOME_POSTURE), Bit(Cmd::BASE_ROTATE_YAW_PI),
        Bit(Cmd::BASE_ROTATE_YAW_PI) << kBaseShift, Completion::kReached, kTrot},
       {});
  unit("Align",
       {Bit(Cmd::ARM_WRIST_POSITION) | kServo, Bit(Cmd::BASE_ROTATE_YAW_AS_EE),
        Bit(Cmd::ARM_WRIST_POSITION), Completion::kYawAligned, kTrot},
       {InputPort<double>("yaw_tolerance", 0.05, "rad, |ARM_STATUS.yaw_error| below this")});
  unit("Walk",
       {Bit(Cmd::ARM_WRIST_POSITION) | kServo,
        Bit(Cmd::BASE_MOVE_FORWARD_DISTANCE) | Bit(Cmd::BASE_ROTATE_YAW_AS_EE),
        Bit(Cmd::BASE_MOVE_FORWARD_DISTANCE) << kBaseShift, Completion::kReached, kTrot},
       {InputPort<double>("ee_object_distance", 0.60, "m, end-effector to object in base xy")});
  // The thesis' decoupled servoing experiments: the wrist at its servoing position and the
  // camera centring the target, the base standing or trotting in place (BASE_MAINTAIN_POSE).
  unit("ServoStanding",
       {Bit(Cmd::ARM_WRIST_POSITION) | kServo, 0,
        Bit(Cmd::ARM_WRIST_POSITION) | Bit(Cmd::ARM_VISUAL_SERVOING), Completion::kReached},
       {});
  unit("ServoTrotting",
       {Bit(Cmd::ARM_WRIST_POSITION) | kServo, 0,
        Bit(Cmd::ARM_WRIST_POSITION) | Bit(Cmd::ARM_VISUAL_SERVOING), Completion::kReached, kTrot},
       {});
  unit("WristAdjustHeight",
       {Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT) | kServo, 0, Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT),
        Completion::kReached, base_command_t::GAIT_STAND, AC::GRIPPER_OPEN, true},
       {});
  unit("MoveForwardGrasp",
       {Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT) | kServo, Bit(Cmd::BASE_MOVE_FORWARD_GRASP),
        Bit(Cmd::BASE_MOVE_FORWARD_GRASP) << kBaseShift, Completion::kReached, kTrot,
        AC::GRIPPER_OPEN, true},
       {});
  unit("AdjustPitch",
       {Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT) | kServo, Bit(Cmd::BASE_ADJUST_PITCH),
        Bit(Cmd::BASE_ADJUST_PITCH) << kBaseShift, Completion::kReached, base_command_t::GAIT_STAND,
        AC::GRIPPER_OPEN, true},
       {});
  unit("ReachGrasp",
       {Bit(Cmd::ARM_GRASP_POSE), Bit(Cmd::BASE_ADJUST_PITCH), Bit(Cmd::ARM_GRASP_POSE),
        Completion::kReached, base_command_t::GAIT_STAND, AC::GRIPPER_OPEN, true},
       {});
  unit("CloseGripper",
       {Bit(Cmd::ARM_GRASP_POSE), Bit(Cmd::BASE_ADJUST_PITCH), 0, Completion::kObjectGrasped,
        base_command_t::GAIT_STAND, AC::GRIPPER_CLOSE, true},
       {});
  unit("Lift",
       {Bit(Cmd::ARM_GRASP_POSE), Bit(Cmd::BASE_ADJUST_PITCH), Bit(Cmd::ARM_GRASP_POSE),
        Completion::kLifted, base_command_t::GAIT_STAND, AC::GRIPPER_CLOSE, true, false, true},
       {});
  // The lifted pose kept for `msec`: a grip that lets the object slip fails here, not after
  // the mission was reported done.
  unit("HoldLifted",
       {Bit(Cmd::ARM_GRASP_POSE), Bit(Cmd::BASE_ADJUST_PITCH), 0, Completion::kHeldFor,
        base_command_t::GAIT_STAND, AC::GRIPPER_CLOSE, true, false, true},
       {InputPort<int>("msec", 1500, "time the lifted object must stay in the gripper")});
  // Re-observation before a retry: the wrist back above the last grasp (the camera servoing on
  // the target), the trunk kept crouched and pitched; done when both are there.
  const UnitSpec placed{
      Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT) | kServo,
      Bit(Cmd::BASE_ADJUST_PITCH),
      Bit(Cmd::ARM_WRIST_ADJUST_HEIGHT) | (Bit(Cmd::BASE_ADJUST_PITCH) << kBaseShift),
      Completion::kReached,
      base_command_t::GAIT_STAND,
      AC::GRIPPER_OPEN,
      true};
  unit("WristAboveGrasp", placed, {});
  {
    NodeManifest m{"HoldPlacement", NodeKind::kDecorator, {}, 1, 1};
    factory->RegisterBuilder(std::move(m),
                             [ctx, placed](const NodeConfig& c) -> std::unique_ptr<TreeNode> {
                               return std::make_unique<HoldPlacement>(c, ctx, placed);
                             });
  }
  factory->Register<TargetNearGrasp>("TargetNearGrasp", ctx);
  factory->Register<WaitForSighting>("WaitForSighting", ctx);
  factory->Register<WaitUntilStill>("WaitUntilStill", ctx);
  factory->Register<NoteTargetAtGrasp>("NoteTargetAtGrasp", ctx);
  factory->Register<SelectBestGrasp>("SelectBestGrasp", ctx);
  factory->Register<TargetVisible>("TargetVisible", ctx);
  factory->Register<ObjectInGripper>("ObjectInGripper", ctx);
  factory->Register<CheckBool>("CheckBool");
  factory->Register<SetDetectorTarget>("SetDetectorTarget", ctx);
  factory->Register<RequestGrasps>("RequestGrasps", ctx);
  factory->Register<NextGraspCandidate>("NextGraspCandidate", ctx);
  factory->Register<SearchSides>("SearchSides", ctx);
  factory->Register<TrackTarget>("TrackTarget", ctx);
  factory->Register<ReachProgressing>("ReachProgressing", ctx);
  factory->Register<StepBack>("StepBack", ctx);
  factory->Register<PhaseNode>("Phase", ctx);
}

}  // namespace quadsag::behavior::sag
