#pragma once
// Inputs, outputs, options and shared state of the SAG (search-approach-grasp) supervisor.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "quadsag/arm_status_t.hpp"
#include "quadsag/behavior/basic_types.hpp"
#include "quadsag/behavior/tree_node.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/detector_target_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"

namespace quadsag::behavior::sag {

// Search side of the circle and look-back units; values are sag_command_t.side.
enum class Side : int8_t { kRight = -1, kLeft = 1 };

enum class Phase : int8_t { kSearch, kApproach, kGrasp, kDone, kFailed };
const char* ToString(Phase p);  // "search", "approach", "grasp", "done", "failed"

inline constexpr int kMaxTrackSightings = 16;

struct SagOptions {
  std::string target_class = "ball";   // searched and approached
  std::string grasp_class;             // detected for the grasp; empty: target_class
  double ee_object_distance = 0.60;    // m, end of the walk (thesis value)
  double yaw_tolerance = 0.05;         // rad, alignment done below this ARM_STATUS.yaw_error
  double detection_max_age_s = 0.3;    // a detection this old still counts as "detected"
  double object_lost_timeout_s = 1.0;  // no fresh detection for this long: object lost
  double grasp_reply_timeout_s = 5.0;
  int max_grasps = 5;                    // top-K requested
  int max_grasp_attempts = 3;            // candidates tried per grasp phase
  int max_search_rotations = 2;          // base yaws by pi this many times, then not_found
  int max_reacquisitions = 3;            // re-searches after the object was lost
  double gripper_force = 40.0;           // N
  double lift_height = 0.20;             // m, the grasped object is raised this much
  double empty_gripper_opening = 0.004;  // m, gripper closed below this holds nothing
  // m: a fresh 3D sighting this far (horizontally) from where the target was seen relative to
  // the selected grasp when it was selected, while the base is placed for it: the object moved,
  // the grasp phase ends and the robot approaches it again. Measured in-process on 16 benchmark
  // draws: a still object's centroid moves with the view by up to 4.5 cm (3.5 typical for
  // boxes, 2.5 for bottles, 1.5 for balls); one sliding at 0.19 m/s passes 7 cm in 0.3 s.
  double target_moved_tolerance = 0.07;
  // s: the moved check fails only when the sightings stay beyond the tolerance this long. One
  // stray centroid (the wrist camera rising beside a tall box, sag_0041) is not a move; a
  // pushed object stays away.
  double target_moved_persist_s = 0.3;
  // m: a sighting whose box the image border cuts has a centroid biased towards the visible
  // part, by up to half the object's length (a lying bottle's sliver at the top edge read
  // 10 cm off): it counts as moved only beyond target_moved_tolerance plus this.
  double target_moved_cut_margin = 0.10;
  // s: how long a re-observation (close view, retry) waits for a fresh sighting.
  double reobserve_timeout_s = 2.0;
  // s: the lifted pose is held this long, then the object must still be in the gripper.
  double hold_verify_s = 1.5;
  // m: a close-view candidate whose pre-grasp is within this of the one the base was placed for
  // is reached from where the base is; standing up and walking again to re-place it moves the
  // hand over the object (it knocked a lying bottle away).
  double close_view_max_shift = 0.04;
  // Before the first grasp request the target must stay still: its sightings within
  // still_tolerance (m) of one another for still_window_s, waited for up to still_timeout_s;
  // still but farther than still_max_offset (m) from the approach's end distance, it is
  // approached again. In-process traces: a still object passes in 0.56-0.6 s (sag_0041,
  // sag_0142, bottle_moving_grasp), i.e. its sightings stay within 2 cm from the first.
  double still_tolerance = 0.02;
  double still_window_s = 0.6;
  double still_timeout_s = 8.0;
  double still_max_offset = 0.25;
  // Closed-loop reach: from the pre-grasp on, the median of the latest reach_track_sightings
  // 3D sightings, relative to the first such median of the reach, shifts the reach target
  // (horizontally) by up to reach_max_shift (m). A shift beyond it, or a centroid dropped by
  // more than reach_tip_drop (m: a bottle tipping over), kept target_moved_persist_s, aborts the
  // reach: the attempt fails and the next one looks again from above and re-plans.
  // Off by default: the wrist camera's centroid of a still object drifts by 2 cm and more as
  // the hand turns and rises towards the pre-grasp (a box in sag_0002: 1.7 cm in 0.35 s), so on
  // the detector's centroids the loop aborted sound reaches; on 32 benchmark draws in-process,
  // 15 grasped with it against 31 without, and started only at the pre-grasp 39 of 46 against
  // 44 of 46. It needs a view-independent object position.
  bool reach_correction = false;
  double reach_max_shift = 0.02;
  double reach_tip_drop = 0.04;
  int reach_track_sightings = 5;
  // m: tracking starts once the end-effector is this close to its pose at the pre-grasp
  // (0: from the start of the reach). tool_centre_offset: the tool centre ahead of the
  // end-effector frame along the approach (configs/robot/gripper.yaml).
  double reach_track_from_pregrasp = 0.03;
  double tool_centre_offset = 0.12;
  // s: a reach whose end-effector moved less than 1 cm for this long has stalled (the fingers on
  // the object's rim, a joint at its limit: sag_0012, sag_0142) and is given up. 0: never.
  double reach_stall_s = 3.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("target_class", &target_class);
    a->VisitOptional("grasp_class", &grasp_class);
    a->VisitOptional("ee_object_distance", &ee_object_distance, config::Bounds{0.2, 2.0});
    a->VisitOptional("yaw_tolerance", &yaw_tolerance, config::Bounds{1e-3, 0.5});
    a->VisitOptional("detection_max_age_s", &detection_max_age_s, config::Bounds{0.01, 5.0});
    a->VisitOptional("object_lost_timeout_s", &object_lost_timeout_s, config::Bounds{0.05, 30.0});
    a->VisitOptional("grasp_reply_timeout_s", &grasp_reply_timeout_s, config::Bounds{0.1, 60.0});
    a->VisitOptional("max_grasps", &max_grasps, config::Bounds{1, 16});
    a->VisitOptional("max_grasp_attempts", &max_grasp_attempts, config::Bounds{1, 16});
    a->VisitOptional("max_search_rotations", &max_search_rotations, config::Bounds{1, 20});
    a->VisitOptional("max_reacquisitions", &max_reacquisitions, config::Bounds{1, 20});
    a->VisitOptional("gripper_force", &gripper_force, config::Bounds{0.0, 200.0});
    a->VisitOptional("lift_height", &lift_height, config::Bounds{0.0, 1.0});
    a->VisitOptional("empty_gripper_opening", &empty_gripper_opening, config::Bounds{0.0, 0.085});
    a->VisitOptional("target_moved_tolerance", &target_moved_tolerance, config::Bounds{0.01, 1.0});
    a->VisitOptional("target_moved_persist_s", &target_moved_persist_s, config::Bounds{0.0, 5.0});
    a->VisitOptional("target_moved_cut_margin", &target_moved_cut_margin, config::Bounds{0.0, 1.0});
    a->VisitOptional("reobserve_timeout_s", &reobserve_timeout_s, config::Bounds{0.1, 30.0});
    a->VisitOptional("hold_verify_s", &hold_verify_s, config::Bounds{0.0, 10.0});
    a->VisitOptional("close_view_max_shift", &close_view_max_shift, config::Bounds{0.0, 0.5});
    a->VisitOptional("still_tolerance", &still_tolerance, config::Bounds{1e-3, 0.5});
    a->VisitOptional("still_window_s", &still_window_s, config::Bounds{0.0, 10.0});
    a->VisitOptional("still_timeout_s", &still_timeout_s, config::Bounds{0.1, 60.0});
    a->VisitOptional("still_max_offset", &still_max_offset, config::Bounds{0.01, 5.0});
    a->VisitOptional("reach_correction", &reach_correction);
    a->VisitOptional("reach_max_shift", &reach_max_shift, config::Bounds{0.0, 0.2});
    a->VisitOptional("reach_tip_drop", &reach_tip_drop, config::Bounds{0.005, 1.0});
    a->VisitOptional("reach_stall_s", &reach_stall_s, config::Bounds{0.0, 60.0});
    a->VisitOptional("reach_track_from_pregrasp", &reach_track_from_pregrasp,
                     config::Bounds{0.0, 0.5});
    a->VisitOptional("tool_centre_offset", &tool_centre_offset, config::Bounds{0.0, 0.5});
    a->VisitOptional("reach_track_sightings", &reach_track_sightings,
                     config::Bounds{1, kMaxTrackSightings});
  }
  bool IsValid(std::string* error) const;
};

inline constexpr int kMaxGrasps = 16;

// The latest message of each input (null until one arrived). Step reads them, never keeps them.
struct SagInputs {
  const robot_state_t* robot_state = nullptr;
  const arm_status_t* arm_status = nullptr;
  const detections_t* detections = nullptr;
  const grasp_candidates_t* grasp_candidates = nullptr;
};

struct SagOutputs {
  sag_command_t command;  // every step
  bool has_grasp_request = false;
  grasp_request_t grasp_request;
  bool has_detector_target = false;
  detector_target_t detector_target;
  Phase phase = Phase::kSearch;
  NodeStatus root_status = NodeStatus::kIdle;
  std::span<const Transition> transitions;  // valid until the next Step
};

// What the SAG nodes read (world) and write (outputs) during a tick.
struct SagContext {
  SagOptions options;
  int64_t now_us = 0;
  bool has_arm_status = false;
  arm_status_t arm_status{};
  // Detections of the class the detector currently tracks.
  std::string detector_class;  // requested through DETECTOR_TARGET (reserved storage)
  int64_t last_detection_utime = -1;
  int64_t last_class_confirmed_us = -1;  // latest DETECTIONS reporting detector_class
  int64_t last_seen_us = -1;             // frame time the target was last seen
  Side last_seen_side = Side::kLeft;
  // The latest fresh 3D sighting of the tracked target (world frame) and its frame time.
  bool has_target_3d = false;
  std::array<double, 3> p_W_target{};
  int64_t target_3d_us = -1;
  // Its detection box clear of the image border: a box cut by the border gives a biased
  // centroid (a lying bottle's sliver at the top edge read 10 cm off), so the grasp reference
  // and the closed-loop reach skip such sightings, and the moved check allows them
  // target_moved_cut_margin more.
  bool target_3d_whole = false;
  // Grasp request / reply.
  int64_t next_request_id = 1;
  int64_t pending_request_id = 0;
  // Its stamp: the generator answers with it, so a reply that only guessed the id (garbage
  // on GRASP_CANDIDATES carrying a small id) is not taken.
  int64_t pending_request_utime = 0;
  bool reply_received = false;
  bool reply_success = false;
  // The reply is kept apart until RequestGrasps takes it: a failed request keeps the selected
  // candidate (and the units that use it) as it was.
  std::array<grasp_t, kMaxGrasps> reply_grasps{};
  int num_reply_grasps = 0;
  std::array<grasp_t, kMaxGrasps> grasps{};
  int num_grasps = 0;
  int grasp_index = -1;
  // Horizontal offset of the target's sighting from the selected grasp's tool centre when it was
  // selected (x, y; zero without a fresh sighting then): a grasp along a lying bottle is some
  // centimetres from the centroid without the bottle having moved.
  std::array<double, 2> grasp_target_offset{};
  // The candidate selected when the latest reply replaced the candidates (the base was placed
  // for its pre-grasp; kept when no new one is near it); none if no candidate was selected then.
  bool has_replaced_grasp = false;
  grasp_t replaced_grasp{};
  // Closed-loop reach: the horizontal shift (x, y) added to the selected grasp's tool centre
  // and pre-grasp in every command that carries it (TrackTarget); zero when one is selected.
  std::array<double, 2> grasp_correction{};
  // Outputs under construction.
  SagOutputs* out = nullptr;
  Phase phase = Phase::kSearch;
};

}  // namespace quadsag::behavior::sag

namespace quadsag::behavior {
template <>
struct Convert<sag::Side> {
  static constexpr const char* kName = "Side";
  static bool FromString(std::string_view text, sag::Side* out, std::string* error);
  static std::string ToString(sag::Side s) { return s == sag::Side::kLeft ? "left" : "right"; }
};
}  // namespace quadsag::behavior

namespace quadsag::behavior {
template <>
struct Convert<sag::Phase> {
  static constexpr const char* kName = "Phase";
  static bool FromString(std::string_view text, sag::Phase* out, std::string* error);
  static std::string ToString(sag::Phase p) { return sag::ToString(p); }
};
}  // namespace quadsag::behavior
