// quadsag_viz: videos and plots from a recorded run (an lcm-logger log).
//   quadsag_viz video LOG [--out FILE] [--scenario FILE] [--robot FILE] [--fps N]
//                         [--from T] [--to T] [--size WxH]
//   quadsag_viz plot LOG [--out DIR]
// Exit status: 0 done, 1 the input or output failed (the message says why), 2 bad usage.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "quadsag/viz/plots.hpp"
#include "quadsag/viz/run_log.hpp"
#include "quadsag/viz/video.hpp"

namespace {

namespace fs = std::filesystem;
using namespace quadsag::viz;

const char* const kUsage =
    "usage: quadsag_viz video LOG [--out FILE] [--scenario FILE] [--robot FILE] [--fps N]\n"
    "                             [--from T] [--to T] [--size WxH]\n"
    "       quadsag_viz plot LOG [--out DIR]\n"
    "video: the wrist camera with the detection box, target, phase and sim time beside a\n"
    "       third-person view, as MJPG .avi (default: LOG with .avi); --fps frames per second of\n"
    "       sim time (10); --from/--to sim time in s; --size of the third-person view (424x240);\n"
    "       --scenario for the objects' shapes (default: scenario.yaml next to the log).\n"
    "plot:  PNG figures of phases, image error, wrist/end-effector and base trajectories and\n"
    "       the target's lift, into DIR (default: the log's folder).\n";

int Usage(const std::string& why) {
  if (!why.empty()) std::fprintf(stderr, "quadsag_viz: %s\n", why.c_str());
  std::fputs(kUsage, stderr);
  return 2;
}

int Fail(const std::string& why) {
  std::fprintf(stderr, "quadsag_viz: %s\n", why.c_str());
  return 1;
}

bool ParseDouble(const std::string& s, double* v) {
  try {
    size_t n = 0;
    *v = std::stod(s, &n);
    return n == s.size() && std::isfinite(*v);
  } catch (const std::exception&) {
    return false;
  }
}

bool ParseSize(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  if (x == std::string::npos) return false;
  try {
    *w = std::stoi(s.substr(0, x));
    *h = std::stoi(s.substr(x + 1));
  } catch (const std::exception&) {
    return false;
  }
  return *w >= 32 && *h >= 32 && *w <= 1920 && *h <= 1080;
}

bool Load(const std::string& path, RunLog* log) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  if (!LoadRunLog(path, log, &error)) {
    std::fprintf(stderr, "quadsag_viz: %s\n", error.c_str());
    return false;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "log: %s: %lld events, sim %.2f .. %.2f s; ROBOT_STATE %zu, CAMERA %zu, DETECTIONS %zu, "
      "BT_STATUS %zu, ARM_STATUS %zu, SIM_TRUTH %zu (read in %.2f s)\n",
      path.c_str(), static_cast<long long>(log->events), log->FirstUtime() * 1e-6,
      log->LastUtime() * 1e-6, log->robot.size(), log->camera.size(), log->detections.size(),
      log->phases.size(), log->arm.size(), log->truth.size(), s);
  const std::string warnings = log->Warnings();
  if (!warnings.empty()) std::fprintf(stderr, "quadsag_viz: WARNING: %s", warnings.c_str());
  return true;
}

int Video(int argc, char** argv) {
  VideoOptions o;
  o.robot = QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml";
  o.scenarios_dir = QUADSAG_SOURCE_DIR "/configs/scenarios";
  o.progress = stdout;
  std::string log_path;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc) return false;
      *v = argv[++i];
      return true;
    };
    std::string v;
    double d = 0;
    if (a == "--out") {
      if (!value(&o.out)) return Usage("--out needs a file");
    } else if (a == "--scenario") {
      if (!value(&o.scenario)) return Usage("--scenario needs a file");
    } else if (a == "--robot") {
      if (!value(&o.robot)) return Usage("--robot needs a file");
    } else if (a == "--fps") {
      if (!value(&v) || !ParseDouble(v, &d) || d <= 0 || d > 240)
        return Usage("--fps needs a number in (0, 240]");
      o.fps = d;
    } else if (a == "--from" || a == "--to") {
      if (!value(&v) || !ParseDouble(v, &d)) return Usage(a + " needs a time in s");
      (a == "--from" ? o.from_s : o.to_s) = d;
    } else if (a == "--size") {
      if (!value(&v) || !ParseSize(v, &o.view.width, &o.view.height))
        return Usage("--size needs WxH (32x32 .. 1920x1080)");
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return Usage("unknown option '" + a + "'");
    } else if (log_path.empty()) {
      log_path = a;
    } else {
      return Usage("one log only");
    }
  }
  if (log_path.empty()) return Usage("video: which log?");
  if (o.out.empty()) o.out = fs::path(log_path).replace_extension(".avi").string();
  RunLog log;
  if (!Load(log_path, &log)) return 1;
  VideoReport r;
  std::string error;
  const bool ok = MakeVideo(log, o, &r, &error);
  // (the notes were printed as they came, through VideoOptions::progress)
  if (!ok) return Fail(error);
  std::printf(
      "video: wrote %s: %d frames, %dx%d, sim %.2f .. %.2f s at %.1f fps; wall %.2f s "
      "(%.1f frames/s)\n",
      o.out.c_str(), r.frames, r.width, r.height, r.start_s, r.end_s, o.fps, r.wall_s,
      r.wall_s > 0 ? r.frames / r.wall_s : 0.0);
  return 0;
}

int Plot(int argc, char** argv) {
  PlotsOptions o;
  std::string log_path;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out") {
      if (i + 1 >= argc) return Usage("--out needs a folder");
      o.out_dir = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return Usage("unknown option '" + a + "'");
    } else if (log_path.empty()) {
      log_path = a;
    } else {
      return Usage("one log only");
    }
  }
  if (log_path.empty()) return Usage("plot: which log?");
  if (o.out_dir.empty()) {
    o.out_dir = fs::path(log_path).parent_path().string();
    if (o.out_dir.empty()) o.out_dir = ".";
  }
  RunLog log;
  if (!Load(log_path, &log)) return 1;
  PlotsReport r;
  std::string error;
  const bool ok = MakePlots(log, o, &r, &error);
  for (const auto& n : r.notes) std::printf("plot: %s\n", n.c_str());
  if (!ok) return Fail(error);
  for (const auto& f : r.files) std::printf("plot: wrote %s\n", f.c_str());
  std::printf("plot: %zu figures in %.2f s\n", r.files.size(), r.wall_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage("");
  const std::string cmd = argv[1];
  try {
    if (cmd == "video") return Video(argc - 2, argv + 2);
    if (cmd == "plot") return Plot(argc - 2, argv + 2);
  } catch (const std::exception& e) {  // e.g. out of memory on a huge log: a message, no crash
    return Fail(std::string("unexpected error: ") + e.what());
  }
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  return Usage("unknown command '" + cmd + "'");
}
