#include "test_log.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "quadsag/arm_status_t.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/camera_frame_t.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::viz::testing {
namespace {

template <class Msg>
bool Write(lcm::LogFile* log, const std::string& channel, const Msg& msg) {
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent e;
  e.timestamp = 0;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(buf.size());
  e.data = buf.data();
  return log->writeEvent(&e) == 0;
}

void SetQuat(double* q) {
  q[0] = 1, q[1] = 0, q[2] = 0, q[3] = 0;
}

}  // namespace

bool WriteSyntheticLog(const std::string& path, const SyntheticLog& spec, std::string* error) {
  lcm::LogFile log(path, "w");
  if (!log.good()) {
    *error = "cannot write " + path;
    return false;
  }
  bool ok = true;
  const int64_t end_us = static_cast<int64_t>(std::llround(spec.duration_s * 1e6));
  for (int64_t t = 0; t < end_us && ok; t += 1000) {  // 1 kHz, in time order as a run is
    const double s = t * 1e-6;
    if (spec.robot) {
      robot_state_t r{};
      r.utime = t;
      r.p_WB[0] = 0.2 * s, r.p_WB[2] = 0.6;
      SetQuat(r.quat_WB);
      for (int leg = 0; leg < 4; ++leg) {
        const bool front = leg < 2;
        r.leg_q[3 * leg + 1] = front ? 0.7 : -0.7;
        r.leg_q[3 * leg + 2] = front ? -1.4 : 1.4;
      }
      // The arm sweeps: the third-person view must change.
      r.arm_q[0] = -1.2 * s, r.arm_q[1] = 0.3 + 0.8 * s, r.arm_q[3] = 1.5, r.arm_q[5] = 0.6;
      r.gripper_opening = 0.08;
      ok = ok && Write(&log, "ROBOT_STATE", r);
    }
    if (t % 10000 == 0) {
      if (spec.arm) {
        arm_status_t a{};
        a.utime = t;
        SetQuat(a.quat_B_ee);
        a.target_visible = s < 0.8;
        a.image_error_px[0] = 40 - 50 * s, a.image_error_px[1] = -20 + 20 * s;
        a.image_error_norm = 0.2 * (1 - s);
        a.p_B_wrist[0] = 0.4 + 0.1 * s, a.p_B_wrist[1] = 0.1 * s, a.p_B_wrist[2] = 0.3;
        a.p_B_ee[0] = 0.5 + 0.1 * s, a.p_B_ee[1] = 0.05, a.p_B_ee[2] = 0.25 - 0.1 * s;
        a.p_W_ee[0] = 0.5 + 0.3 * s, a.p_W_ee[1] = 0.05, a.p_W_ee[2] = 0.85 - 0.1 * s;
        ok = ok && Write(&log, "ARM_STATUS", a);
      }
      if (spec.truth) {
        sim_truth_t tr{};
        tr.utime = t;
        tr.p_WB[0] = 0.2 * s, tr.p_WB[2] = 0.6;
        SetQuat(tr.quat_WB);
        object_truth_t o{};
        o.name = "bottle1";
        o.class_name = "bottle";
        const double lift = s > 0.5 ? 0.2 * (s - 0.5) : 0.0;
        o.p_W[0] = 1.6, o.p_W[1] = 0.8, o.p_W[2] = 0.11 + lift;
        SetQuat(o.quat_W);
        tr.num_objects = 1;
        tr.objects = {o};
        tr.target_name = "bottle1";
        tr.target_lift = lift;
        tr.scenario = "synthetic";
        ok = ok && Write(&log, "SIM_TRUTH", tr);
      }
    }
    if (spec.phases && (t == 0 || t == 500000)) {
      bt_status_t b{};
      b.utime = t;
      b.tree_id = "SAG";
      b.phase = t == 0 ? "search" : "approach";
      ok = ok && Write(&log, "BT_STATUS", b);
    }
    if (t % 100000 == 0) {
      if (spec.camera) {
        camera_frame_t f{};
        f.utime = t;
        f.frame_id = t / 100000;
        camera_intrinsics_t k{spec.camera_width,       spec.camera_height,      200, 200,
                              0.5 * spec.camera_width, 0.5 * spec.camera_height};
        f.color_intrinsics = k;
        f.depth_intrinsics = k;
        f.color_encoding = spec.bgr ? camera_frame_t::COLOR_BGR8 : camera_frame_t::COLOR_RGB8;
        f.color_size = spec.camera_width * spec.camera_height * 3;
        f.color.assign(static_cast<size_t>(f.color_size), kGrey);
        f.depth_size = spec.camera_width * spec.camera_height * 2;
        f.depth.assign(static_cast<size_t>(f.depth_size), 0);
        SetQuat(f.quat_BC);
        SetQuat(f.quat_WC);
        ok = ok && Write(&log, "CAMERA", f);
      }
      if (spec.detections) {
        detections_t d{};
        d.utime = t;
        d.frame_id = t / 100000;
        d.image_width = spec.camera_width;
        d.image_height = spec.camera_height;
        d.target_class = "bottle";
        detection_t box{};
        box.class_name = "bottle";
        box.confidence = 0.9f;
        box.box[0] = kBoxXMin, box.box[1] = kBoxYMin, box.box[2] = kBoxXMax, box.box[3] = kBoxYMax;
        d.num_detections = 1;
        d.detections = {box};
        d.has_target = true;
        d.target_index = 0;
        ok = ok && Write(&log, "DETECTIONS", d);
      }
    }
  }
  if (!ok) *error = "writing " + path + " failed";
  return ok;
}

std::string SyntheticScenarioYaml() {
  return R"(name: synthetic
seed: 1
duration: 10
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
)";
}

std::string FreshTempDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("quadsag_viz_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace quadsag::viz::testing
