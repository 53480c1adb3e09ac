#pragma once
// Small synthetic run logs for the viewer's tests, written with lcm::LogFile and the generated
// message types: CAMERA frames of a known image, DETECTIONS with a known box, BT_STATUS phases,
// ARM_STATUS, ROBOT_STATE and SIM_TRUTH over one second of sim time.
#include <string>

namespace quadsag::viz::testing {

struct SyntheticLog {
  bool camera = true;
  bool detections = true;
  bool phases = true;
  bool arm = true;
  bool robot = true;
  bool truth = true;
  int camera_width = 424;
  int camera_height = 240;
  bool bgr = false;         // COLOR_BGR8 instead of RGB8
  double duration_s = 1.0;  // camera at 10 Hz from t = 0: frames at 0, 0.1, ... < duration
};

// The synthetic camera image: uniform grey, with this colour (RGB) everywhere.
inline constexpr int kGrey = 100;
// The target box of every detection, in camera pixels.
inline constexpr double kBoxXMin = 100, kBoxYMin = 60, kBoxXMax = 180, kBoxYMax = 140;

// Writes the log; returns false with *error set when the file cannot be written.
bool WriteSyntheticLog(const std::string& path, const SyntheticLog& spec, std::string* error);
// A scenario matching the log's SIM_TRUTH (object "bottle1"), as YAML text.
std::string SyntheticScenarioYaml();
// A fresh, empty folder under the system's temporary directory.
std::string FreshTempDir(const std::string& name);

}  // namespace quadsag::viz::testing
