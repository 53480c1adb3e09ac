#pragma once
// Channel names of the QuadSAG bus (design §1). One place, so a typo is a compile error.
namespace quadsag::bus::channels {

inline constexpr const char* kRobotState = "ROBOT_STATE";
inline constexpr const char* kLegCommand = "LEG_COMMAND";
inline constexpr const char* kArmCommand = "ARM_COMMAND";
inline constexpr const char* kBaseCommand = "BASE_COMMAND";
inline constexpr const char* kCamera = "CAMERA";
inline constexpr const char* kDetections = "DETECTIONS";
inline constexpr const char* kDetectorTarget = "DETECTOR_TARGET";
inline constexpr const char* kGraspRequest = "GRASP_REQUEST";
inline constexpr const char* kGraspCandidates = "GRASP_CANDIDATES";
inline constexpr const char* kSagCommand = "SAG_COMMAND";
inline constexpr const char* kArmStatus = "ARM_STATUS";
inline constexpr const char* kBtStatus = "BT_STATUS";
inline constexpr const char* kHeartbeat = "HEARTBEAT";
inline constexpr const char* kSimTruth = "SIM_TRUTH";
inline constexpr const char* kSimControl = "SIM_CONTROL";
inline constexpr const char* kEstop = "ESTOP";

}  // namespace quadsag::bus::channels
