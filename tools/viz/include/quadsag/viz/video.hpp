#pragma once
// The run as a video: every output frame is the wrist camera image (the CAMERA frame nearest in
// time) with the detection box, target class, behavior-tree phase and sim time drawn on it,
// beside a third-person view of the robot and the objects at that instant (ThirdPersonView).
// Written with OpenCV's own MJPEG encoder into an .avi, which needs no codec library.
#include <cstdio>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/camera_codec/codec.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/viz/run_log.hpp"
#include "quadsag/viz/third_person.hpp"

namespace quadsag::viz {

struct VideoOptions {
  std::string out;            // .avi file
  std::string scenario;       // scenario file for the objects' shapes; empty: see ResolveScenario
  std::string robot;          // robot description (configs/robot/robot.yaml)
  std::string scenarios_dir;  // where bare scenario names are looked up (configs/scenarios)
  double fps = 10;            // output frames per second of sim time (also the playback rate)
  std::optional<double> from_s, to_s;  // sim time range; default: the camera frames' range
  ChaseCameraOptions view;             // third-person size and placement
  std::FILE* progress = nullptr;       // progress lines and notes go here when set
};

struct VideoReport {
  int frames = 0;
  int width = 0;
  int height = 0;
  double start_s = 0, end_s = 0;  // sim time covered
  double wall_s = 0;
  std::string scenario;            // the scenario file used ("" = robot only)
  std::vector<std::string> notes;  // warnings and decisions worth telling the user
};

// Which scenario file to draw the objects from: `option` (a path, or a bare name under
// scenarios_dir), else "scenario.yaml" next to the log, else the scenario SIM_TRUTH names under
// scenarios_dir, else none (""). *note says what was chosen and why.
std::string ResolveScenario(const std::string& option, const std::string& log_path,
                            const std::string& truth_scenario, const std::string& scenarios_dir,
                            std::string* note);

// The frame's colour image as 8-bit BGR, or an empty Mat with *error set when it is malformed.
// `decoder` turns a compressed frame raw; a video keeps one for all its frames.
cv::Mat CameraFrameToBgr(const camera_frame_t& frame, camera_codec::FrameDecoder* decoder,
                         std::string* error);

// What is drawn on the wrist image. `scale` maps detection pixels to image pixels.
struct WristOverlay {
  const DetectionSample* detection = nullptr;  // null: no detection near this frame
  std::string phase;                           // "" when no BT_STATUS yet
  double t_s = 0;
  double scale = 1;
};
void DrawWristOverlay(const WristOverlay& overlay, cv::Mat* bgr);
// Colour of the target box (BGR), so tests can find it.
inline const cv::Scalar kTargetBoxColor(0, 255, 0);

bool MakeVideo(const RunLog& log, const VideoOptions& options, VideoReport* report,
               std::string* error);

}  // namespace quadsag::viz
