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

// Limits the validators enforce, shared with the code that produces the messages.
inline constexpr int kMaxImageSide = 4096;
inline constexpr double kMaxBaseSpeed = 2.0;        // m/s
inline constexpr double kMaxBaseYawRate = 3.0;      // rad/s
inline constexpr double kMaxBodyAngle = 0.6;        // rad, commanded roll/pitch
inline constexpr double kUnitQuaternionTolerance = 1e-3;

}  // namespace quadsag::bus
