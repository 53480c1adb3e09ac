#pragma once
// The simulator process: the ODE world behind the driver contract on the bus.
//
// Publishes ROBOT_STATE every physics step (1 kHz), CAMERA at the configured rate (rendered
// with libs/render from the wrist camera), SIM_TRUTH for evaluation and HEARTBEAT; takes
// LEG_COMMAND, ARM_COMMAND and SIM_CONTROL. Two modes:
//   realtime: physics paced to the wall clock; never waits for anyone.
//   lockstep: before each step the node waits until every participant has answered the current
//             state (a command stamped with its utime, on the participant's period), the
//             current frame (DETECTIONS stamped with the frame's utime) or a pending grasp
//             request (GRASP_CANDIDATES with its id), or until a wall-clock timeout, which is
//             counted. Same scenario + seed + deterministic participants = same run.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/bus/bus.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/render/renderer.hpp"
#include "quadsag/scenario/scenario.hpp"
#include "quadsag/sim/world.hpp"
#include "quadsag/simnode/world_scene.hpp"

namespace quadsag::simnode {

struct LockstepParticipant {
  std::string name;     // process name (its HEARTBEAT `process`)
  std::string channel;  // ARM_COMMAND, LEG_COMMAND, SAG_COMMAND, DETECTIONS, GRASP_CANDIDATES
  std::string on = "period";  // period | frame | request
  int period_ms = 1;          // for on: period; states at utime % period == 0 are answered
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->VisitEnum("channel", &channel,
                 {"ARM_COMMAND", "LEG_COMMAND", "SAG_COMMAND", "DETECTIONS", "GRASP_CANDIDATES"});
    a->VisitEnum("on", &on, {"period", "frame", "request"}, false);
    a->VisitOptional("period_ms", &period_ms, config::Bounds{1, 10000});
  }
};

struct SimNodeOptions {
  std::string mode = "lockstep";  // lockstep | realtime
  sim::WorldOptions world;
  struct CameraOptions {
    bool enabled = true;
    double fps = 15;
    int width = 424;
    int height = 240;
    double noise_std_per_z2 = 0.0;
    double dropout = 0.0;
    // On the wire (sim/DRIVER_CONTRACT.md "Camera"): raw, or JPEG colour and PNG depth.
    std::string color_encoding = "raw";  // raw | jpeg
    int jpeg_quality = 90;
    std::string depth_encoding = "raw";  // raw | png
    template <class A>
    void Serialize(A* a) {
      a->Visit("enabled", &enabled);
      a->Visit("fps", &fps, config::Bounds{1.0, 120.0});
      a->Visit("width", &width, config::Bounds{16, 4096});
      a->Visit("height", &height, config::Bounds{16, 4096});
      a->VisitOptional("noise_std_per_z2", &noise_std_per_z2, config::Bounds{0.0, 0.1});
      a->VisitOptional("dropout", &dropout, config::Bounds{0.0, 1.0});
      a->VisitEnum("color_encoding", &color_encoding, {"raw", "jpeg"}, false);
      a->VisitOptional("jpeg_quality", &jpeg_quality, config::Bounds{1, 100});
      a->VisitEnum("depth_encoding", &depth_encoding, {"raw", "png"}, false);
    }
  } camera;
  double truth_rate_hz = 100;
  double heartbeat_rate_hz = 2;
  double lockstep_timeout_s = 0.5;     // per wait; a timeout is counted and the step goes on
  double lockstep_start_timeout_s = 30;  // wait for every participant's first heartbeat
  int lockstep_drop_after = 5;         // consecutive timeouts before a participant is not waited
                                       // for; waited for again once it answers again
  std::vector<LockstepParticipant> participants;
  // Driver faults on purpose, for the conformance check (tools/sag driver-check) to catch.
  int state_decimation = 1;            // publish every Nth state only
  bool watchdog_enabled = true;
  bool estop_enabled = true;           // false: ESTOP ignored (a driver without an E-stop)

  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("mode", &mode, {"lockstep", "realtime"});
    a->Visit("world", &world);
    a->Visit("camera", &camera);
    a->Visit("truth_rate_hz", &truth_rate_hz, config::Bounds{1.0, 1000.0});
    a->VisitOptional("heartbeat_rate_hz", &heartbeat_rate_hz, config::Bounds{0.1, 100.0});
    a->Visit("lockstep_timeout_s", &lockstep_timeout_s, config::Bounds{0.001, 60.0});
    a->VisitOptional("lockstep_start_timeout_s", &lockstep_start_timeout_s,
                     config::Bounds{0.0, 600.0});
    a->VisitOptional("lockstep_drop_after", &lockstep_drop_after, config::Bounds{1, 1000000});
    a->Visit("participants", &participants);
    a->VisitOptional("state_decimation", &state_decimation, config::Bounds{1, 1000});
    a->VisitOptional("watchdog_enabled", &watchdog_enabled);
    a->VisitOptional("estop_enabled", &estop_enabled);
  }
  bool IsValid(std::string* error) const;
};

// Converts a loaded (randomised) scenario into what the world builds.
sim::SceneSpec SceneFromScenario(const scenario::Scenario& s);

struct SimCounters {
  int64_t steps = 0;
  int64_t frames = 0;
  int64_t lockstep_waits = 0;
  int64_t lockstep_timeouts = 0;
  int64_t lockstep_rejoins = 0;  // dropped participants that answered again
  int64_t render_errors = 0;
  int64_t control_errors = 0;
  int64_t scenario_loads = 0;
};

class SimNode {
 public:
  // Returns nullptr and sets *error on a bad configuration or robot description.
  static std::unique_ptr<SimNode> Create(bus::Bus& bus, const model::RobotDescription& robot,
                                         const SimNodeOptions& options, std::string* error);
  ~SimNode();

  bool LoadScenario(const scenario::Scenario& scenario, std::string* error);
  bool LoadScenarioFile(const std::string& path, std::optional<uint64_t> seed,
                        std::string* error);

  // Runs until `sim_seconds` of sim time have passed (or forever if <= 0) or Stop().
  void Run(double sim_seconds);
  void Stop();
  // One iteration of the lockstep loop: publish, wait for answers, step. For tests.
  void StepLockstep();

  // Renders the current scene from any camera (a third-person view for videos, or a test's
  // viewpoint) with the same scene the wrist camera sees. The images must be large enough.
  bool RenderView(const render::Camera& camera, render::Images* images, std::string* error);

  const sim::World& world() const;
  sim::World& mutable_world();
  const SimCounters& counters() const;
  bool paused() const;

 private:
  struct Impl;
  explicit SimNode(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

bool LoadSimNodeOptions(const std::string& path, SimNodeOptions* options, std::string* error);

}  // namespace quadsag::simnode
