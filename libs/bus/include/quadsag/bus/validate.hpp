#pragma once
// Validation hooks, one per message type: sizes consistent, no NaN/Inf, enums and ranges valid.
// Subscribers drop (and count) what fails; Publishers refuse to send it. On failure `why` names
// the field, e.g. "robot_state_t.leg_q[3] is not finite".
#include <string>

#include "quadsag/arm_command_t.hpp"
#include "quadsag/arm_status_t.hpp"
#include "quadsag/base_command_t.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/detector_target_t.hpp"
#include "quadsag/estop_t.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/leg_command_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/sim_control_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::bus {

bool Validate(const robot_state_t& m, std::string* why);
// Whether `next` can follow `prev` (stamped before it) on a real robot: the base moved at most
// 5 m/s and turned at most 20 rad/s, no leg joint faster than 40 rad/s nor arm joint (angles
// compared on the circle: continuous joints wrap) faster than 20 rad/s since, plus a small
// margin. Garbled or forged states that decode and pass Validate are caught here. Gaps over
// 0.5 s are not judged (a paused driver). False with the first violation in *why.
bool StateContinues(const robot_state_t& prev, const robot_state_t& next, std::string* why);
bool Validate(const leg_command_t& m, std::string* why);
bool Validate(const arm_command_t& m, std::string* why);
bool Validate(const base_command_t& m, std::string* why);
bool Validate(const camera_frame_t& m, std::string* why);
bool Validate(const detections_t& m, std::string* why);
bool Validate(const detector_target_t& m, std::string* why);
bool Validate(const grasp_request_t& m, std::string* why);
bool Validate(const grasp_candidates_t& m, std::string* why);
bool Validate(const sag_command_t& m, std::string* why);
bool Validate(const arm_status_t& m, std::string* why);
bool Validate(const bt_status_t& m, std::string* why);
bool Validate(const heartbeat_t& m, std::string* why);
bool Validate(const sim_truth_t& m, std::string* why);
bool Validate(const sim_control_t& m, std::string* why);
// ENGAGE, RESET or RELEASED from a named source; the reason at most 256 bytes.
bool Validate(const estop_t& m, std::string* why);

// Limits the validators enforce, shared with the code that produces the messages.
inline constexpr int kMaxImageSide = 4096;
inline constexpr double kMaxBaseSpeed = 2.0;    // m/s
inline constexpr double kMaxBaseYawRate = 3.0;  // rad/s
inline constexpr double kMaxBodyAngle = 0.6;    // rad, commanded roll/pitch
inline constexpr double kUnitQuaternionTolerance = 1e-3;

// Contract bounds on commands (sim/DRIVER_CONTRACT.md, "Bounds"): generous next to what the
// controllers send, tight enough that no accepted value can overflow the joint law or reach the
// physics engine as a non-finite or absurd number.
inline constexpr double kMaxJointKp = 5000.0;            // N*m/rad, leg and arm
inline constexpr double kMaxJointKd = 500.0;             // N*m*s/rad
inline constexpr double kMaxFeedforwardTorque = 1000.0;  // N*m, |tau_ff| (the driver clamps to
                                                         // the effort limits as well)
inline constexpr double kMaxJointTarget = 1000.0;      // rad, |q_des| (arm joints may be unwrapped)
inline constexpr double kMaxJointRate = 100.0;         // rad/s, |qd_des|
inline constexpr double kMaxWorldCoordinate = 1000.0;  // m, |x|, |y|, |z| of a commanded position
inline constexpr double kMaxSimForce = 10000.0;        // N, each axis of a SIM_CONTROL force
inline constexpr double kMaxSimSpeed = 100.0;          // m/s and rad/s, SIM_CONTROL velocities
inline constexpr double kMaxGripperForce = 1000.0;     // N

// Sizes: the validators refuse more, and every subscriber drops a datagram claiming more before
// it is decoded (quadsag/bus/wire.hpp), so no message can make a process allocate without bound.
inline constexpr int kMaxDetections = 1024;        // detections_t.detections
inline constexpr int kMaxGrasps = 1000;            // grasp_candidates_t.grasps
inline constexpr int kMaxTransitions = 4096;       // bt_status_t.transitions
inline constexpr int kMaxCounters = 1024;          // heartbeat_t.counter_names / counter_values
inline constexpr int kMaxObjects = 1024;           // sim_truth_t.objects
inline constexpr int kMaxStringBytes = 4096;       // any string, without its NUL
inline constexpr int kMaxArrayElements = 1 << 16;  // any other variable array

}  // namespace quadsag::bus
