// quadsag_driver_check: attaches to a running driver (the simulator, or a hardware driver) and
// checks it against the driver contract (sim/DRIVER_CONTRACT.md): rates, monotonic robot clock,
// message sizes and ranges, camera intrinsics, heartbeat, and that each subsystem goes to
// damping when commands stop. One line per check; exit 1 when one fails.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "checks.hpp"
#include "quadsag/arm_command_t.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/leg_command_t.hpp"

namespace quadsag::driver_check {
namespace {

namespace ch = bus::channels;

constexpr char kUsage[] =
    R"(usage: quadsag_driver_check [--lcm-url URL] [--duration S] [--driver-name NAME]
                            [--robot FILE] [--rate-tolerance R] [--camera-fps F[,F]]
                            [--passive]

Attaches to a running driver and checks the driver contract (sim/DRIVER_CONTRACT.md):
  ROBOT_STATE 1 kHz, CAMERA 15 or 30 Hz (wall clock within --rate-tolerance, default 0.10,
  and robot clock), HEARTBEAT 1-10 Hz from --driver-name (default sim), utime strictly
  increasing, every message valid (sizes, finite values, unit quaternions, joint limits of
  --robot, default configs/robot/robot.yaml), camera intrinsics present and equal to a mode of
  the robot description, and, unless --passive, the watchdog: it answers every state with a
  damping-only command (kp = 0, tau_ff = 0, small kd) for 0.5 s, stops, and expects
  MODE_DAMPING 50 ms (+- 10 ms) of robot time after the last command, per subsystem, and a
  DEGRADED heartbeat; then the E-stop: with damping-only commands flowing it sends ESTOP
  ENGAGE and expects MODE_DAMPING in both subsystems within 10 ms of robot time, latched while
  commands keep coming, the driver's ENGAGE repeat, and after RESET its RELEASED and
  MODE_COMMANDED again. Stop every controller first: the check must be the only commander.
  Observes for --duration s (default 3) first.
Exit status: 0 every check passed, 1 a check failed, 2 bad usage or no bus.
)";

struct Args {
  std::string url, robot_path = QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml";
  double duration_s = 3;
  bool passive = false;
  CheckOptions check;
};

bool ParseNumber(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(*value);
}

int Usage(const std::string& why) {
  std::fprintf(stderr, "quadsag_driver_check: %s\n%s", why.c_str(), kUsage);
  return 2;
}

class Checker {
 public:
  Checker(bus::Bus& bus, const model::RobotDescription& robot, const Args& args)
      : bus_(bus),
        args_(args),
        observer_(robot, args.check),
        legs_("legs", args.check),
        arm_("arm", args.check),
        estop_(args.check),
        estop_bus_(bus, bus::EstopRole::kNode, "driver-check"),
        estop_seen_(
            bus, ch::kEstop, 64, [this](const estop_t& m) { estop_.OnEstop(m); }, nullptr),
        leg_pub_(bus, ch::kLegCommand),
        arm_pub_(bus, ch::kArmCommand),
        foreign_legs_(bus, ch::kLegCommand, 2000),
        foreign_arm_(bus, ch::kArmCommand, 2000),
        camera_(
            bus, ch::kCamera, 8, [this](const camera_frame_t& f) { observer_.OnCamera(f, Now()); },
            nullptr),
        heartbeat_(
            bus, ch::kHeartbeat, 200, [this](const heartbeat_t& h) { OnHeartbeat(h); }, nullptr),
        state_(
            bus, ch::kRobotState, 4000, [this](const robot_state_t& s) { OnState(s); }, nullptr) {}

  // Returns false when the bus fails.
  bool Run() {
    std::printf("driver-check: observing for %.1f s on %s\n", args_.duration_s, bus_.url().c_str());
    if (!Pump(args_.duration_s, [] { return false; })) return false;
    observing_ = false;
    foreign_before_ = foreign_legs_.counters().messages + foreign_arm_.counters().messages;
    if (args_.passive) return true;
    std::printf("driver-check: sending damping-only commands for 0.5 s, then stopping\n");
    commanding_ = true;
    if (!Pump(5.0, [this] { return legs_.Done() && arm_.Done(); })) return false;
    // The heartbeat turns DEGRADED while in damping (heartbeats come at 1-10 Hz).
    if (!Pump(1.5, [this] { return degraded_seen_; })) return false;
    std::printf("driver-check: E-stop: commanding, ENGAGE, RESET\n");
    estop_phase_ = EstopPhase::kCommanding;
    if (!Pump(5.0, [this] { return estop_phase_ == EstopPhase::kDone; })) return false;
    if (estop_bus_.engaged() || (estop_.engaged_seen() && !estop_.released_seen()))
      std::printf("driver-check: the driver may still be E-stopped: tools/sag estop --reset\n");
    estop_phase_ = EstopPhase::kDone;
    return true;
  }

  std::vector<CheckResult> Results() const {
    std::vector<CheckResult> out = observer_.Results();
    out.push_back({"no other commander", foreign_before_ == 0,
                   foreign_before_ == 0
                       ? "no LEG_COMMAND/ARM_COMMAND from others while observing"
                       : std::to_string(foreign_before_) +
                             " commands from another process: stop the controllers"});
    if (state_.counters().decode_errors > 0) {
      out.push_back({"ROBOT_STATE decoding", false, state_.last_error()});
    }
    if (camera_.counters().decode_errors > 0) {
      out.push_back({"CAMERA decoding", false, camera_.last_error()});
    }
    if (!args_.passive) {
      out.push_back(legs_.Result());
      out.push_back(arm_.Result());
      out.push_back({"HEARTBEAT while damping", degraded_seen_,
                     degraded_seen_
                         ? "'" + args_.check.driver_name + "' DEGRADED: " + degraded_detail_
                         : "no DEGRADED heartbeat from '" + args_.check.driver_name +
                               "' after the commands stopped"});
      for (CheckResult& r : estop_.Results()) out.push_back(std::move(r));
    }
    return out;
  }

 private:
  static int64_t Now() { return bus::WallClockRate::NowMonotonicUs(); }

  template <class Done>
  bool Pump(double seconds, Done done) {
    const int64_t until = Now() + static_cast<int64_t>(seconds * 1e6);
    while (Now() < until && !done()) {
      if (bus_.Handle(10) < 0) return false;
    }
    return true;
  }

  void OnHeartbeat(const heartbeat_t& h) {
    observer_.OnHeartbeat(h, Now());
    if (damping_seen_ && !degraded_seen_ && h.process == args_.check.driver_name &&
        h.state == heartbeat_t::DEGRADED) {
      degraded_seen_ = true;  // the first: the watchdog's (a later one may be the E-stop's)
      degraded_detail_ = h.detail;
    }
  }

  // Damping only: no stiffness, no feed-forward; the least a command can ask of a robot.
  void SendDampingCommands(const robot_state_t& s, bool count) {
    if (s.utime % 4000 == 0 || !leg_sent_) {
      leg_command_t c{};
      c.utime = s.utime;
      for (int i = 0; i < 12; ++i) {
        c.q_des[i] = s.leg_q[i];
        c.kd[i] = 5.0;
      }
      if (leg_pub_.Publish(c) && count) legs_.OnCommandSent(s.utime);
      leg_sent_ = true;
    }
    arm_command_t a{};
    a.utime = s.utime;
    for (int i = 0; i < 7; ++i) {
      a.q_des[i] = s.arm_q[i];
      a.kd[i] = 1.0;
    }
    a.gripper_mode = arm_command_t::GRIPPER_HOLD;
    if (arm_pub_.Publish(a) && count) arm_.OnCommandSent(s.utime);
  }

  enum class EstopPhase { kIdle, kCommanding, kEngaged, kReset, kDone };
  // Sends ENGAGE or RESET at robot time `utime`, tells the observer, and moves to `next`.
  void SendEstop(int8_t command, int64_t utime, EstopPhase next) {
    estop_bus_.Send(command, "driver-check");
    if (command == estop_t::ENGAGE)
      estop_.OnEngageSent(utime);
    else
      estop_.OnResetSent(utime);
    phase_start_utime_ = utime;
    estop_phase_ = next;
  }

  // The E-stop phase, on robot time: 0.2 s commanded, ENGAGE, 0.3 s latched, RESET, RELEASED.
  void StepEstop(const robot_state_t& s) {
    if (phase_start_utime_ < 0) phase_start_utime_ = s.utime;
    estop_.OnMode(s.utime, s.leg_mode, s.arm_mode);
    const bool commanded =
        s.leg_mode == robot_state_t::MODE_COMMANDED && s.arm_mode == robot_state_t::MODE_COMMANDED;
    switch (estop_phase_) {
      case EstopPhase::kCommanding:
        if (commanded && s.utime - phase_start_utime_ >= 200'000)
          SendEstop(estop_t::ENGAGE, s.utime, EstopPhase::kEngaged);
        break;
      case EstopPhase::kEngaged:
        if (s.utime - phase_start_utime_ >= 300'000)
          SendEstop(estop_t::RESET, s.utime, EstopPhase::kReset);
        break;
      case EstopPhase::kReset:
        if (estop_.released_seen() || s.utime - phase_start_utime_ >= 1'000'000)
          estop_phase_ = EstopPhase::kDone;
        break;
      default:
        return;
    }
    if (estop_phase_ != EstopPhase::kDone) SendDampingCommands(s, /*count=*/false);
  }

  void OnState(const robot_state_t& s) {
    if (observing_) {
      observer_.OnState(s, Now());
      return;
    }
    if (estop_phase_ != EstopPhase::kIdle) {
      StepEstop(s);
      return;
    }
    if (!commanding_) return;
    if (start_utime_ < 0) start_utime_ = s.utime;
    legs_.OnMode(s.utime, s.leg_mode);
    arm_.OnMode(s.utime, s.arm_mode);
    damping_seen_ |= legs_.Done() && arm_.Done();
    if (stopped_) return;
    if (s.utime - start_utime_ >= 500'000) {
      stopped_ = true;
      legs_.OnStopped();
      arm_.OnStopped();
      return;
    }
    SendDampingCommands(s, /*count=*/true);
  }

  bus::Bus& bus_;
  const Args& args_;
  ContractObserver observer_;
  WatchdogObserver legs_, arm_;
  EstopObserver estop_;
  bus::Estop estop_bus_;  // sends ENGAGE / RESET as "driver-check"
  bus::Subscriber<estop_t> estop_seen_;
  EstopPhase estop_phase_ = EstopPhase::kIdle;
  int64_t phase_start_utime_ = -1;
  bus::Publisher<leg_command_t> leg_pub_;
  bus::Publisher<arm_command_t> arm_pub_;
  bus::Subscriber<leg_command_t> foreign_legs_;
  bus::Subscriber<arm_command_t> foreign_arm_;
  bus::Subscriber<camera_frame_t> camera_;
  bus::Subscriber<heartbeat_t> heartbeat_;
  bus::Subscriber<robot_state_t> state_;  // last: its callback uses the members above
  bool observing_ = true, commanding_ = false, stopped_ = false, leg_sent_ = false;
  bool damping_seen_ = false, degraded_seen_ = false;
  std::string degraded_detail_;
  int64_t start_utime_ = -1;
  uint64_t foreign_before_ = 0;
};

int Main(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--passive") {
      args.passive = true;
    } else if (a == "--lcm-url" || a == "--driver-name" || a == "--robot") {
      if (!value(&v)) return Usage(a + " needs a value");
      (a == "--lcm-url" ? args.url : a == "--robot" ? args.robot_path : args.check.driver_name) = v;
    } else if (a == "--duration" || a == "--rate-tolerance") {
      double x = 0;
      if (!value(&v) || !ParseNumber(v, &x) || x <= 0) return Usage(a + " needs a positive number");
      (a == "--duration" ? args.duration_s : args.check.rate_tolerance) = x;
    } else if (a == "--camera-fps") {
      if (!value(&v)) return Usage(a + " needs a value");
      args.check.camera_fps.clear();
      for (std::size_t at = 0; at <= v.size();) {
        const std::size_t comma = std::min(v.find(',', at), v.size());
        double x = 0;
        if (!ParseNumber(v.substr(at, comma - at), &x) || x <= 0) {
          return Usage("--camera-fps needs positive rates, e.g. 15,30");
        }
        args.check.camera_fps.push_back(x);
        at = comma + 1;
      }
    } else {
      return Usage("unknown argument '" + a + "'");
    }
  }
  std::string error;
  if (!args.check.IsValid(&error)) return Usage(error);
  model::RobotDescription robot;
  if (!model::LoadRobotDescription(args.robot_path, &robot, &error)) {
    std::fprintf(stderr, "quadsag_driver_check: %s\n", error.c_str());
    return 2;
  }
  auto bus = bus::Bus::Open(bus::ResolveLcmUrl(args.url), &error);
  if (!bus) {
    std::fprintf(stderr, "quadsag_driver_check: %s\n", error.c_str());
    return 2;
  }
  Checker checker(*bus, robot, args);
  if (!checker.Run()) {
    std::fprintf(stderr, "quadsag_driver_check: LCM error on %s\n", bus->url().c_str());
    return 2;
  }
  int failed = 0;
  const std::vector<CheckResult> results = checker.Results();
  for (const CheckResult& r : results) {
    std::printf("%s  %-30s %s\n", r.passed ? "PASS" : "FAIL", r.name.c_str(), r.detail.c_str());
    failed += r.passed ? 0 : 1;
  }
  std::printf("driver-check: %zu of %zu checks passed\n", results.size() - failed, results.size());
  return failed == 0 ? 0 : 1;
}

}  // namespace
}  // namespace quadsag::driver_check

int main(int argc, char** argv) {
  return quadsag::driver_check::Main(argc, argv);
}
