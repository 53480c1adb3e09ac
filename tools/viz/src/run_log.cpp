#include "quadsag/viz/run_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>

#include "quadsag/arm_status_t.hpp"
#include "quadsag/bt_status_t.hpp"
#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/detections_t.hpp"
#include "quadsag/robot_state_t.hpp"
#include "quadsag/sag_command_t.hpp"
#include "quadsag/sim_truth_t.hpp"

namespace quadsag::viz {
namespace {

namespace ch = bus::channels;
namespace fs = std::filesystem;

constexpr uint32_t kLogMagic = 0xEDA1DA01;  // lcm_eventlog: every event starts with it

Eigen::Vector3d V3(const double* p) {
  return {p[0], p[1], p[2]};
}
Eigen::Quaterniond Q(const double* q) {
  Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
  if (!(r.norm() > 1e-9)) return Eigen::Quaterniond::Identity();
  return r.normalized();
}

// Schema-checked and guarded (quadsag/bus/wire.hpp): a hostile or corrupt event is a counted
// decode error, never an exception that ends the whole video or plot.
template <class Msg>
bool Decode(const lcm::LogEvent& e, Msg* msg) {
  if (e.datalen < 0) return false;
  // The message is what precedes the datagram's trailer (sender, sequence, MAC), if any.
  const std::size_t size = bus::ParseTrailer(e.data, static_cast<size_t>(e.datalen)).payload_size;
  return bus::SafeDecode(e.data, size, msg, nullptr) &&
         static_cast<std::size_t>(msg->getEncodedSize()) == size;
}

// Checks what lcm::LogFile would not: that the path is a readable, non-empty LCM log.
bool CheckLogFile(const std::string& path, int64_t* size, std::string* error) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    *error = "cannot read '" + path + "': no such file";
    return false;
  }
  if (fs::is_directory(st)) {
    *error = "'" + path + "' is a directory, not an LCM log";
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  unsigned char head[4] = {0, 0, 0, 0};
  const size_t n = std::fread(head, 1, 4, f);
  std::fseek(f, 0, SEEK_END);
  *size = std::ftell(f);
  std::fclose(f);
  if (*size == 0) {
    *error = "'" + path + "' is empty (no events were recorded)";
    return false;
  }
  const uint32_t magic = (uint32_t{head[0]} << 24) | (uint32_t{head[1]} << 16) |
                         (uint32_t{head[2]} << 8) | uint32_t{head[3]};
  if (n < 4 || magic != kLogMagic) {
    *error = "'" + path + "' is not an LCM log (it does not start with an lcm-logger event)";
    return false;
  }
  return true;
}

void AddRobot(const robot_state_t& m, RunLog* log) {
  RobotSample s;
  s.utime = m.utime;
  s.p_WB = V3(m.p_WB);
  s.quat_WB = Q(m.quat_WB);
  std::copy(std::begin(m.leg_q), std::end(m.leg_q), s.leg_q.begin());
  std::copy(std::begin(m.arm_q), std::end(m.arm_q), s.arm_q.begin());
  s.gripper_opening = m.gripper_opening;
  log->robot.push_back(s);
}

void AddDetections(const detections_t& m, RunLog* log) {
  DetectionSample s;
  s.utime = m.utime;
  s.frame_id = m.frame_id;
  s.image_width = m.image_width;
  s.image_height = m.image_height;
  s.target_class = m.target_class;
  s.has_target = m.has_target;
  const int n = std::min<int>(m.num_detections, static_cast<int>(m.detections.size()));
  for (int i = 0; i < n; ++i) {
    const detection_t& d = m.detections[i];
    const Box b{d.box[0], d.box[1], d.box[2], d.box[3]};
    if (m.has_target && i == m.target_index) {
      s.target_box = b;
      s.target_label = d.class_name;
      s.target_confidence = d.confidence;
      s.target_seen = m.frames_since_seen == 0;
    } else {
      s.other_boxes.push_back(b);
    }
  }
  log->detections.push_back(std::move(s));
}

void AddArm(const arm_status_t& m, RunLog* log) {
  ArmSample s;
  s.utime = m.utime;
  s.target_visible = m.target_visible;
  s.image_error_px = {m.image_error_px[0], m.image_error_px[1]};
  s.image_error_norm = m.image_error_norm;
  s.p_B_wrist = V3(m.p_B_wrist);
  s.p_B_ee = V3(m.p_B_ee);
  s.p_W_ee = V3(m.p_W_ee);
  s.ee_object_distance = m.ee_object_distance;
  s.yaw_error = m.yaw_error;
  log->arm.push_back(s);
}

void AddTruth(const sim_truth_t& m, RunLog* log) {
  TruthSample s;
  s.utime = m.utime;
  const int n = std::min<int>(m.num_objects, static_cast<int>(m.objects.size()));
  for (int i = 0; i < n; ++i) {
    const object_truth_t& o = m.objects[i];
    s.objects.push_back({o.name, o.class_name, V3(o.p_W), Q(o.quat_W), o.static_object != 0});
  }
  s.target_name = m.target_name;
  s.target_lift = m.target_lift;
  s.object_lifted = m.object_lifted;
  s.object_held = m.object_held;
  s.robot_fallen = m.robot_fallen;
  if (log->scenario_name.empty()) log->scenario_name = m.scenario;
  log->truth.push_back(std::move(s));
}

template <class T>
void SortByUtime(std::vector<T>* v) {
  std::stable_sort(v->begin(), v->end(), [](const T& a, const T& b) { return a.utime < b.utime; });
}

}  // namespace

int TruthSample::TargetIndex() const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == target_name) return static_cast<int>(i);
  return -1;
}

int64_t RunLog::FirstUtime() const {
  int64_t t = INT64_MAX;
  auto take = [&](const auto& v) {
    if (!v.empty()) t = std::min<int64_t>(t, v.front().utime);
  };
  take(robot), take(camera), take(detections), take(phases), take(arm), take(truth), take(sag);
  return t == INT64_MAX ? 0 : t;
}

int64_t RunLog::LastUtime() const {
  int64_t t = INT64_MIN;
  auto take = [&](const auto& v) {
    if (!v.empty()) t = std::max<int64_t>(t, v.back().utime);
  };
  take(robot), take(camera), take(detections), take(phases), take(arm), take(truth), take(sag);
  return t == INT64_MIN ? 0 : t;
}

std::string RunLog::Warnings() const {
  std::string w;
  if (truncated)
    w += "the log ends inside an event (cut short?): read up to byte " +
         std::to_string(truncated_at) + " of " + std::to_string(file_size) + "\n";
  for (const auto& [name, c] : channels)
    if (c.decode_errors > 0)
      w += std::to_string(c.decode_errors) + " of " + std::to_string(c.events) + " events on " +
           name + " did not decode and were skipped\n";
  return w;
}

bool LoadRunLog(const std::string& path, RunLog* log, std::string* error) {
  *log = RunLog{};
  log->path = path;
  if (!CheckLogFile(path, &log->file_size, error)) return false;
  lcm::LogFile file(path, "r");
  if (!file.good()) {
    *error = "cannot open '" + path + "' as an LCM log";
    return false;
  }
  std::FILE* fp = file.getFilePtr();
  robot_state_t robot{};  // reused: robot_state_t is big and comes at 1 kHz
  int64_t end_of_last_event = 0;
  for (;;) {
    const int64_t offset = fp ? static_cast<int64_t>(std::ftell(fp)) : 0;
    const lcm::LogEvent* e = file.readNextEvent();
    if (!e) break;
    if (fp) end_of_last_event = static_cast<int64_t>(std::ftell(fp));
    ++log->events;
    ChannelCount& count = log->channels[e->channel];
    ++count.events;
    bool ok = true;
    const std::string& c = e->channel;
    if (c == ch::kRobotState) {
      if ((ok = Decode(*e, &robot))) AddRobot(robot, log);
    } else if (c == ch::kCamera) {
      // Keep the header fields only; the pixels are read again when a frame is drawn.
      camera_frame_t m{};
      if ((ok = Decode(*e, &m)))
        log->camera.push_back(
            {m.utime, m.frame_id, offset, m.color_intrinsics.width, m.color_intrinsics.height});
    } else if (c == ch::kDetections) {
      detections_t m{};
      if ((ok = Decode(*e, &m))) AddDetections(m, log);
    } else if (c == ch::kBtStatus) {
      bt_status_t m{};
      if ((ok = Decode(*e, &m))) log->phases.push_back({m.utime, m.phase});
    } else if (c == ch::kArmStatus) {
      arm_status_t m{};
      if ((ok = Decode(*e, &m))) AddArm(m, log);
    } else if (c == ch::kSimTruth) {
      sim_truth_t m{};
      if ((ok = Decode(*e, &m))) AddTruth(m, log);
    } else if (c == ch::kSagCommand) {
      sag_command_t m{};
      if ((ok = Decode(*e, &m))) log->sag.push_back({m.utime, m.arm_units, m.base_units});
    }
    if (!ok) ++count.decode_errors;
  }
  if (log->events == 0) {
    *error = "'" + path + "' holds no complete LCM event (truncated or not an LCM log)";
    return false;
  }
  // A cut-off event reads as the end of the log; what is left after the last whole event says
  // that the file was cut (or has a corrupt tail).
  if (fp && end_of_last_event < log->file_size) {
    log->truncated = true;
    log->truncated_at = end_of_last_event;
  }
  SortByUtime(&log->robot);
  SortByUtime(&log->camera);
  SortByUtime(&log->detections);
  SortByUtime(&log->phases);
  SortByUtime(&log->arm);
  SortByUtime(&log->truth);
  SortByUtime(&log->sag);
  return true;
}

CameraFrameReader::CameraFrameReader() = default;
CameraFrameReader::~CameraFrameReader() = default;

bool CameraFrameReader::Open(const std::string& path, std::string* error) {
  file_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!file_->good() || !file_->getFilePtr()) {
    *error = "cannot open '" + path + "' as an LCM log";
    file_.reset();
    return false;
  }
  return true;
}

bool CameraFrameReader::Read(const CameraIndexEntry& entry, camera_frame_t* frame,
                             std::string* error) {
  if (!file_) {
    *error = "camera reader is not open";
    return false;
  }
  std::FILE* fp = file_->getFilePtr();
  if (std::fseek(fp, static_cast<long>(entry.file_offset), SEEK_SET) != 0) {
    *error = "cannot seek to the CAMERA frame at byte " + std::to_string(entry.file_offset);
    return false;
  }
  const lcm::LogEvent* e = file_->readNextEvent();
  if (!e || e->channel != ch::kCamera || !Decode(*e, frame)) {
    *error = "cannot read the CAMERA frame at byte " + std::to_string(entry.file_offset);
    return false;
  }
  return true;
}

}  // namespace quadsag::viz
