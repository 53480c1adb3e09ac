#include "quadsag/viz/video.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace quadsag::viz {
namespace {

namespace fs = std::filesystem;

bool IsFile(const std::string& p) {
  std::error_code ec;
  return !p.empty() && fs::is_regular_file(p, ec);
}

// White text with a dark outline: readable on any background.
void OutlinedText(cv::Mat* img, const std::string& text, cv::Point at, double scale,
                  const cv::Scalar& color = {255, 255, 255}) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

cv::Scalar PhaseColor(const std::string& phase) {
  if (phase == "search") return {255, 200, 120};
  if (phase == "approach") return {80, 190, 255};
  if (phase == "grasp") return {120, 255, 120};
  if (phase == "done") return {60, 230, 60};
  if (phase == "failed") return {80, 80, 255};
  return {255, 255, 255};
}

cv::Rect ScaledBox(const Box& b, double s) {
  const cv::Point p0(static_cast<int>(std::lround(b.x_min * s)),
                     static_cast<int>(std::lround(b.y_min * s)));
  const cv::Point p1(static_cast<int>(std::lround(b.x_max * s)),
                     static_cast<int>(std::lround(b.y_max * s)));
  return cv::Rect(p0, p1);
}

bool ValidBox(const Box& b) {
  return std::isfinite(b.x_min) && std::isfinite(b.y_min) && std::isfinite(b.x_max) &&
         std::isfinite(b.y_max) && b.x_max > b.x_min && b.y_max > b.y_min;
}

// Placeholder for a half that has nothing to show.
cv::Mat MessagePanel(int width, int height, const std::string& text) {
  cv::Mat m(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  OutlinedText(&m, text, {10, height / 2}, 0.5);
  return m;
}

}  // namespace

std::string ResolveScenario(const std::string& option, const std::string& log_path,
                            const std::string& truth_scenario, const std::string& scenarios_dir,
                            std::string* note) {
  auto by_name = [&](const std::string& name) -> std::string {
    if (name.empty() || scenarios_dir.empty()) return "";
    std::string file = name;
    if (file.size() < 5 || file.substr(file.size() - 5) != ".yaml") file += ".yaml";
    const std::string path = (fs::path(scenarios_dir) / file).string();
    return IsFile(path) ? path : "";
  };
  if (!option.empty()) {
    if (IsFile(option)) {
      *note = "scenario: " + option + " (--scenario)";
      return option;
    }
    if (option.find('/') == std::string::npos) {
      const std::string path = by_name(option);
      if (!path.empty()) {
        *note = "scenario: " + path + " (--scenario " + option + ")";
        return path;
      }
    }
    *note = "no scenario file '" + option + "'";
    return option;  // the caller fails on it: the user asked for this file
  }
  const std::string beside = (fs::path(log_path).parent_path() / "scenario.yaml").string();
  if (IsFile(beside)) {
    *note = "scenario: " + beside + " (next to the log)";
    return beside;
  }
  const std::string named = by_name(truth_scenario);
  if (!named.empty()) {
    *note = "scenario: " + named + " (named by SIM_TRUTH; pass --scenario if the run used another)";
    return named;
  }
  *note = "WARNING: no scenario file (no --scenario, no scenario.yaml next to the log" +
          std::string(truth_scenario.empty() ? "" : ", no file for '" + truth_scenario + "'") +
          "): the third-person view shows the robot only";
  return "";
}

cv::Mat CameraFrameToBgr(const camera_frame_t& wire, camera_codec::FrameDecoder* decoder,
                         std::string* error) {
  std::string why;
  const camera_frame_t* raw = decoder->Raw(wire, &why);
  if (raw == nullptr) {
    *error = "CAMERA frame " + std::to_string(wire.frame_id) + ": " + why;
    return {};
  }
  const camera_frame_t& f = *raw;
  const int w = f.color_intrinsics.width, h = f.color_intrinsics.height;
  if (w <= 0 || h <= 0 || w > 8192 || h > 8192) {
    *error = "CAMERA frame " + std::to_string(f.frame_id) + " has a bad size " + std::to_string(w) +
             "x" + std::to_string(h);
    return {};
  }
  const size_t need = static_cast<size_t>(w) * static_cast<size_t>(h) * 3;
  if (f.color.size() < need || f.color_size < static_cast<int64_t>(need)) {
    *error = "CAMERA frame " + std::to_string(f.frame_id) + " holds " +
             std::to_string(f.color.size()) + " colour bytes, " + std::to_string(w) + "x" +
             std::to_string(h) + " needs " + std::to_string(need);
    return {};
  }
  if (f.color_encoding != camera_frame_t::COLOR_RGB8 &&
      f.color_encoding != camera_frame_t::COLOR_BGR8) {
    *error = "CAMERA frame " + std::to_string(f.frame_id) + ": unknown colour encoding " +
             std::to_string(f.color_encoding);
    return {};
  }
  const cv::Mat src(h, w, CV_8UC3, const_cast<uint8_t*>(f.color.data()));
  cv::Mat bgr;
  if (f.color_encoding == camera_frame_t::COLOR_RGB8)
    cv::cvtColor(src, bgr, cv::COLOR_RGB2BGR);
  else
    bgr = src.clone();
  return bgr;
}

void DrawWristOverlay(const WristOverlay& o, cv::Mat* img) {
  const DetectionSample* d = o.detection;
  if (d) {
    for (const Box& b : d->other_boxes)
      if (ValidBox(b)) cv::rectangle(*img, ScaledBox(b, o.scale), {0, 200, 255}, 1);
    if (d->target_seen && ValidBox(d->target_box)) {
      const cv::Rect r = ScaledBox(d->target_box, o.scale);
      cv::rectangle(*img, r, kTargetBoxColor, 2);
      const cv::Point c = (r.tl() + r.br()) / 2;
      cv::drawMarker(*img, c, kTargetBoxColor, cv::MARKER_CROSS, 10, 1);
    }
  }
  // Image centre: where IBVS drives the target.
  cv::drawMarker(*img, {img->cols / 2, img->rows / 2}, {255, 255, 255}, cv::MARKER_CROSS, 14, 1);
  char line[128];
  std::snprintf(line, sizeof line, "t %.2f s", o.t_s);
  OutlinedText(img, line, {6, 18}, 0.5);
  if (!o.phase.empty()) OutlinedText(img, o.phase, {6, 38}, 0.55, PhaseColor(o.phase));
  // The detection's class and confidence go on the bottom line, not at the box: a box at the
  // top edge would put them over the time and phase.
  std::string target;
  char seen[160];
  if (d && d->target_seen)
    std::snprintf(seen, sizeof seen, "target: %s (%s %.2f)", d->target_class.c_str(),
                  d->target_label.c_str(), d->target_confidence);
  if (!d)
    target = "no detection";
  else if (d->target_seen)
    target = seen;
  else if (d->has_target)
    target = "target: " + d->target_class + " (lost)";
  else
    target = "target: " + d->target_class + " (not seen)";
  OutlinedText(img, target, {6, img->rows - 8}, 0.45);
}

bool MakeVideo(const RunLog& log, const VideoOptions& opt, VideoReport* report,
               std::string* error) {
  *report = VideoReport{};
  const auto wall0 = std::chrono::steady_clock::now();
  auto note = [&](const std::string& text) {  // kept for the caller, and shown as it happens
    report->notes.push_back(text);
    if (opt.progress) std::fprintf(opt.progress, "video: %s\n", text.c_str());
  };
  if (log.camera.empty()) {
    const auto it = log.channels.find("CAMERA");
    if (it != log.channels.end() && it->second.events > 0)
      *error = "none of the " + std::to_string(it->second.events) + " CAMERA events in '" +
               log.path + "' decodes as camera_frame_t (another message version?)";
    else
      *error = "no CAMERA frames in '" + log.path +
               "': a video needs the wrist camera (the plots do not; try 'plot')";
    return false;
  }
  if (!(opt.fps > 0 && opt.fps <= 240)) {
    *error = "--fps must be in (0, 240]";
    return false;
  }
  if (opt.out.empty()) {
    *error = "no output file";
    return false;
  }

  // Time range: the camera's, cut to --from/--to.
  double t0 = log.camera.front().utime * 1e-6, t1 = log.camera.back().utime * 1e-6;
  if (opt.from_s) t0 = std::max(t0, *opt.from_s);
  if (opt.to_s) t1 = std::min(t1, *opt.to_s);
  if (!(t1 >= t0)) {
    *error = "the range --from/--to holds no camera frames (the camera covers " +
             std::to_string(log.camera.front().utime * 1e-6) + " .. " +
             std::to_string(log.camera.back().utime * 1e-6) + " s)";
    return false;
  }
  const int frames = static_cast<int>(std::floor((t1 - t0) * opt.fps + 1e-9)) + 1;

  // Third-person view.
  std::unique_ptr<ThirdPersonView> view;
  if (log.robot.empty()) {
    note("WARNING: no ROBOT_STATE in the log: no third-person view");
  } else {
    std::string chosen;
    const std::string scenario_file =
        ResolveScenario(opt.scenario, log.path, log.scenario_name, opt.scenarios_dir, &chosen);
    note(chosen);
    std::optional<scenario::Scenario> scenario;
    if (!scenario_file.empty()) {
      scenario.emplace();
      std::string why;
      if (!scenario::LoadScenario(scenario_file, &*scenario, &why)) {
        *error = "scenario: " + why;
        return false;
      }
      report->scenario = scenario_file;
    }
    if (log.truth.empty())
      note("WARNING: no SIM_TRUTH in the log: objects stay where the scenario puts them");
    model::RobotDescription robot;
    std::string why;
    if (!model::LoadRobotDescription(opt.robot, &robot, &why)) {
      *error = "robot description: " + why;
      return false;
    }
    view = ThirdPersonView::Create(robot, scenario ? &*scenario : nullptr, opt.view, &why);
    if (!view) {
      *error = why;
      return false;
    }
    // The chase camera's reference: towards the target at the start, else the base's heading.
    const int64_t u0 = static_cast<int64_t>(std::llround(t0 * 1e6));
    const RobotSample& r0 = log.robot[static_cast<size_t>(NearestIndex(log.robot, u0))];
    double yaw = YawOf(r0.quat_WB);
    const int ti = NearestIndex(log.truth, u0);
    if (ti >= 0) {
      const TruthSample& truth = log.truth[static_cast<size_t>(ti)];
      const int target = truth.TargetIndex();
      if (target >= 0) {
        const Eigen::Vector3d d = truth.objects[static_cast<size_t>(target)].p_W - r0.p_WB;
        if (d.head<2>().norm() > 0.1) yaw = std::atan2(d.y(), d.x());
      }
    }
    view->set_reference_yaw(yaw);
  }

  CameraFrameReader reader;
  if (!reader.Open(log.path, error)) return false;

  // Output layout: the wrist image scaled to the view's height, then the view.
  const int out_h = opt.view.height;
  const CameraIndexEntry& first = log.camera.front();
  if (first.width <= 0 || first.height <= 0) {
    *error = "the first CAMERA frame has no size";
    return false;
  }
  const double scale = static_cast<double>(out_h) / first.height;
  const int wrist_w = static_cast<int>(std::lround(first.width * scale));
  const cv::Size size(wrist_w + opt.view.width, out_h);

  std::error_code ec;
  const fs::path out_dir = fs::path(opt.out).parent_path();
  if (!out_dir.empty()) fs::create_directories(out_dir, ec);
  // FFmpeg's MJPEG encoder (libavcodec comes with OpenCV's videoio on Debian) first: OpenCV's
  // own encoder in 4.6 writes some frames that decoders report as corrupt (opencv#24171). It
  // stays as the fallback, since it needs no codec library at all.
  cv::VideoWriter writer;
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  try {
    if (!writer.open(opt.out, cv::CAP_FFMPEG, fourcc, opt.fps, size, true)) {
      note("FFmpeg cannot write MJPG here; using OpenCV's own MJPEG encoder");
      writer.open(opt.out, cv::CAP_OPENCV_MJPEG, fourcc, opt.fps, size, true);
    }
  } catch (const cv::Exception& e) {
    *error = "cannot write '" + opt.out + "': " + e.what();
    return false;
  }
  if (!writer.isOpened()) {
    *error = "cannot write the video '" + opt.out + "' (MJPG .avi)";
    return false;
  }

  camera_frame_t frame;
  int loaded_camera = -1;
  cv::Mat wrist, third, composed(size, CV_8UC3);
  std::string why;
  int bad_frames = 0;
  camera_codec::FrameDecoder decoder;  // compressed frames to raw, its workspace reused
  for (int k = 0; k < frames; ++k) {
    const double t = t0 + k / opt.fps;
    const int64_t utime = static_cast<int64_t>(std::llround(t * 1e6));

    const int ci = NearestIndex(log.camera, utime);
    if (ci != loaded_camera) {
      loaded_camera = ci;
      const CameraIndexEntry& e = log.camera[static_cast<size_t>(ci)];
      cv::Mat bgr;
      if (reader.Read(e, &frame, &why)) bgr = CameraFrameToBgr(frame, &decoder, &why);
      if (bgr.empty()) {
        if (bad_frames++ == 0) note("WARNING: " + why);
        wrist = MessagePanel(wrist_w, out_h, "unreadable camera frame");
      } else {
        cv::resize(bgr, wrist, {wrist_w, out_h}, 0, 0,
                   scale == 1.0 ? cv::INTER_NEAREST : cv::INTER_AREA);
      }
    }
    cv::Mat left = wrist.clone();
    const int64_t frame_utime = log.camera[static_cast<size_t>(ci)].utime;
    WristOverlay overlay;
    overlay.t_s = t;
    overlay.scale = scale;
    // The detection of this very frame when there is one, else the nearest within 0.2 s.
    const int di = NearestIndex(log.detections, frame_utime);
    if (di >= 0) {
      const DetectionSample& d = log.detections[static_cast<size_t>(di)];
      if (std::abs(d.utime - frame_utime) <= 200000) overlay.detection = &d;
    }
    const int pi = LatestIndexAtOrBefore(log.phases, utime);
    if (pi >= 0) overlay.phase = log.phases[static_cast<size_t>(pi)].phase;
    DrawWristOverlay(overlay, &left);

    if (view) {
      const RobotSample& r = log.robot[static_cast<size_t>(NearestIndex(log.robot, utime))];
      const int ti = NearestIndex(log.truth, utime);
      const TruthSample* truth = ti >= 0 ? &log.truth[static_cast<size_t>(ti)] : nullptr;
      if (!view->Render(r, truth, &third, &why)) {
        *error = why;
        return false;
      }
      if (truth && truth->object_lifted) OutlinedText(&third, "target lifted", {6, 18}, 0.5);
      if (truth && truth->robot_fallen)
        OutlinedText(&third, "robot fallen", {6, 38}, 0.5, {80, 80, 255});
    } else {
      third = MessagePanel(opt.view.width, out_h, "no ROBOT_STATE");
    }
    left.copyTo(composed(cv::Rect(0, 0, wrist_w, out_h)));
    third.copyTo(composed(cv::Rect(wrist_w, 0, opt.view.width, out_h)));
    writer.write(composed);
    ++report->frames;
    if (opt.progress && (k % std::max(1, frames / 10) == 0 || k == frames - 1))
      std::fprintf(opt.progress, "video: frame %d/%d (t %.1f s)\n", k + 1, frames, t);
  }
  writer.release();
  if (view && view->unknown_objects() > 0)
    note("WARNING: " + std::to_string(view->unknown_objects()) +
         " SIM_TRUTH object(s) are not in the scenario and are not drawn");
  if (bad_frames > 1) note(std::to_string(bad_frames) + " camera frames could not be read");
  report->width = size.width;
  report->height = size.height;
  report->start_s = t0;
  report->end_s = t0 + (frames - 1) / opt.fps;
  report->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return true;
}

}  // namespace quadsag::viz
