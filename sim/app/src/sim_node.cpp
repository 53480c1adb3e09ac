#include "quadsag/simnode/sim_node.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/estop.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/camera_codec/codec.hpp"

namespace quadsag::simnode {
namespace {

using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

void PutPose(const Isometry3d& X, double* p, double* quat) {
  const Quaterniond q(X.linear());
  for (int i = 0; i < 3; ++i) p[i] = X.translation()[i];
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
}

sim::ShapeType ToWorldShape(scenario::Shape s) {
  switch (s) {
    case scenario::Shape::kCylinder: return sim::ShapeType::kCylinder;
    case scenario::Shape::kBox: return sim::ShapeType::kBox;
    case scenario::Shape::kSphere: return sim::ShapeType::kSphere;
    case scenario::Shape::kCapsule: return sim::ShapeType::kCapsule;
  }
  return sim::ShapeType::kBox;
}

}  // namespace

bool SimNodeOptions::IsValid(std::string* error) const {
  std::string why;
  if (!world.IsValid(&why)) {
    *error = "world: " + why;
    return false;
  }
  for (const auto& p : participants) {
    const bool command = p.channel == "ARM_COMMAND" || p.channel == "LEG_COMMAND" ||
                         p.channel == "SAG_COMMAND";
    if (command && p.on != "period") {
      *error = "participants: " + p.name + " answers " + p.channel + " on its period, not on '" +
               p.on + "'";
      return false;
    }
    if (p.channel == "DETECTIONS" && p.on != "frame") {
      *error = "participants: " + p.name + " answers DETECTIONS per frame (on: frame)";
      return false;
    }
    if (p.channel == "GRASP_CANDIDATES" && p.on != "request") {
      *error = "participants: " + p.name + " answers GRASP_CANDIDATES per request (on: request)";
      return false;
    }
  }
  return true;
}

bool LoadSimNodeOptions(const std::string& path, SimNodeOptions* options, std::string* error) {
  return config::LoadYamlFile(path, options, error);
}

sim::SceneSpec SceneFromScenario(const scenario::Scenario& s) {
  sim::SceneSpec scene;
  scene.name = s.name;
  scene.X_WB = Isometry3d::Identity();
  scene.X_WB.translation() = s.robot.base_xyz;
  scene.X_WB.linear() = Eigen::AngleAxisd(s.robot.base_yaw, Vector3d::UnitZ()).toRotationMatrix();
  if (s.robot.arm_q) {
    model::ArmVector q;
    for (int i = 0; i < 7; ++i) q[i] = (*s.robot.arm_q)[i];
    scene.arm_q = q;
  }
  for (const auto& o : s.objects) {
    sim::ObjectSpec spec;
    spec.name = o.name;
    spec.class_name = o.object_class;
    spec.shape = ToWorldShape(o.shape);
    spec.size = o.shape == scenario::Shape::kBox ? o.size.box
                                                  : Vector3d(o.size.radius, o.size.length, 0);
    spec.mass = o.mass;
    spec.friction = o.friction;
    spec.color = o.color;
    spec.X_WO.setIdentity();
    spec.X_WO.translation() = o.pose.xyz;
    spec.X_WO.linear() = o.pose.Rotation();
    spec.is_static = o.is_static;
    for (const auto& m : o.motion) spec.motion.push_back({m.t, m.duration, m.v_W});
    scene.objects.push_back(spec);
  }
  const int target = s.TargetIndex();
  if (target >= 0) scene.target_name = s.objects[target].name;
  scene.lift_height = s.success.lift_height;
  return scene;
}

struct ParticipantState {
  LockstepParticipant config;
  int64_t answered_utime = -1;   // latest command/detection utime received
  int64_t answered_request = -1;
  bool heard = false;            // heartbeat or message seen
  int consecutive_timeouts = 0;
  bool dropped = false;
};

struct SimNode::Impl {
  bus::Bus& bus;
  SimNodeOptions options;
  model::RobotDescription robot;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::Renderer> view_renderer;  // third-person and test views
  render::Images images{1, 1};
  WorldScene world_scene;  // what every camera of this node sees
  render::CameraModel camera_model;

  bus::Publisher<robot_state_t> state_pub;
  bus::Publisher<camera_frame_t> camera_pub;
  bus::Publisher<sim_truth_t> truth_pub;
  std::unique_ptr<bus::Subscriber<leg_command_t>> leg_sub;
  std::unique_ptr<bus::Subscriber<arm_command_t>> arm_sub;
  std::unique_ptr<bus::Subscriber<sim_control_t>> control_sub;
  std::unique_ptr<bus::Subscriber<sag_command_t>> sag_sub;
  std::unique_ptr<bus::Subscriber<detections_t>> det_sub;
  std::unique_ptr<bus::Subscriber<grasp_request_t>> grasp_req_sub;
  std::unique_ptr<bus::Subscriber<grasp_candidates_t>> grasp_sub;
  std::unique_ptr<bus::Subscriber<heartbeat_t>> heartbeat_sub;
  bus::HeartbeatPublisher heartbeat;
  bus::Estop estop;  // this driver is the E-stop's authority (sim/DRIVER_CONTRACT.md, "E-stop")
  int64_t last_estop_repeat_us = 0;
  bus::LoopStats loop_stats{1000.0};

  robot_state_t state{};
  camera_frame_t frame{};
  // The frame as sent when the config compresses it (JPEG colour, PNG depth).
  camera_codec::EncodeOptions encode;
  bool compress = false;
  camera_frame_t wire_frame{};
  sim_truth_t truth{};
  SimCounters counters;
  std::vector<ParticipantState> participants;
  int64_t pending_grasp_request = -1;
  int64_t last_frame_utime = -1;
  // After a reload: states and frames of the new clock that no process can answer yet, and
  // whether the latest published one can be (NoteClockRestart).
  int unanswerable_states = 0;
  int unanswerable_frames = 0;
  bool state_answerable = true;
  bool frame_answerable = true;
  int64_t next_frame_us = 0;
  int64_t next_truth_us = 0;
  bool paused = false;
  bool started = false;  // lockstep: every participant heard from
  std::atomic<bool> stop{false};
  std::optional<scenario::Scenario> scenario;
  int64_t watchdog_state = 0;

  Impl(bus::Bus& b, const model::RobotDescription& r, const SimNodeOptions& o)
      : bus(b),
        options(o),
        robot(r),
        state_pub(b, bus::channels::kRobotState),
        camera_pub(b, bus::channels::kCamera, 640 * 480 * 5 + 4096),
        truth_pub(b, bus::channels::kSimTruth, 16384),
        heartbeat(b, "sim", o.heartbeat_rate_hz),
        estop(b, bus::EstopRole::kDriver, "sim") {}

  bool lockstep() const { return options.mode == "lockstep"; }

  void BuildRenderScene() { world_scene.Build(*world); }

  void OnLeg(const leg_command_t& c) {
    world->SetLegCommand(c);
    Answer("LEG_COMMAND", c.utime);
  }
  void OnArm(const arm_command_t& c) {
    world->SetArmCommand(c);
    Answer("ARM_COMMAND", c.utime);
  }
  void Answer(const std::string& channel, int64_t utime) {
    for (auto& p : participants)
      if (p.config.channel == channel) {
        p.answered_utime = std::max(p.answered_utime, utime);
        p.heard = true;
        p.consecutive_timeouts = 0;
        Rejoin(&p);
      }
  }
  // A dropped participant that answers again (restarted, or resumed after a stall) is waited
  // for again from its next period, frame or request on.
  void Rejoin(ParticipantState* p) {
    if (!p->dropped) return;
    p->dropped = false;
    p->consecutive_timeouts = 0;
    ++counters.lockstep_rejoins;
    std::fprintf(stderr, "sim: lockstep: %s answers %s again; waiting for it again\n",
                 p->config.name.c_str(), p->config.channel.c_str());
  }
  void OnGraspRequest(const grasp_request_t& r) { pending_grasp_request = r.request_id; }
  void OnGraspCandidates(const grasp_candidates_t& c) {
    for (auto& p : participants)
      if (p.config.channel == "GRASP_CANDIDATES") {
        p.answered_request = std::max(p.answered_request, c.request_id);
        p.heard = true;
        p.consecutive_timeouts = 0;
        Rejoin(&p);
      }
    if (c.request_id == pending_grasp_request) pending_grasp_request = -1;
  }
  void OnHeartbeat(const heartbeat_t& h) {
    for (auto& p : participants)
      if (p.config.name == h.process) p.heard = true;
  }

  void OnControl(const sim_control_t& c) {
    std::string error;
    bool ok = true;
    const Isometry3d X = [&] {
      Isometry3d x = Isometry3d::Identity();
      x.translation() = Vector3d(c.p_W[0], c.p_W[1], c.p_W[2]);
      x.linear() = Quaterniond(c.quat_W[0], c.quat_W[1], c.quat_W[2], c.quat_W[3])
                       .normalized()
                       .toRotationMatrix();
      return x;
    }();
    switch (c.command) {
      case sim_control_t::RESET:
        if (scenario) ok = Load(*scenario, &error);
        break;
      case sim_control_t::LOAD_SCENARIO: {
        scenario::Scenario s;
        ok = scenario::LoadScenario(c.scenario_path, &s, &error) && Load(s, &error);
        break;
      }
      case sim_control_t::PAUSE: paused = true; break;
      case sim_control_t::RESUME: paused = false; break;
      case sim_control_t::SET_OBJECT_POSE: ok = world->SetObjectPose(c.body, X, &error); break;
      case sim_control_t::SET_OBJECT_VELOCITY:
        ok = world->SetObjectVelocity(c.body, Vector3d(c.v_W[0], c.v_W[1], c.v_W[2]),
                                      Vector3d(c.w_W[0], c.w_W[1], c.w_W[2]), &error);
        break;
      case sim_control_t::APPLY_FORCE:
        ok = world->ApplyForce(c.body, Vector3d(c.force_W[0], c.force_W[1], c.force_W[2]),
                               c.duration, &error);
        break;
      default: ok = false; error = "unknown command";
    }
    if (!ok) {
      ++counters.control_errors;
      std::fprintf(stderr, "sim: SIM_CONTROL command %d refused: %s\n", c.command, error.c_str());
    }
  }

  bool Load(const scenario::Scenario& s, std::string* error) {
    const sim::SceneSpec spec = SceneFromScenario(s);
    const int64_t old_time_us = world->time_us();
    if (!world->Load(spec, error)) return false;
    if (counters.scenario_loads > 0) NoteClockRestart(old_time_us);
    scenario = s;
    BuildRenderScene();
    next_frame_us = 0;
    next_truth_us = 0;
    last_frame_utime = -1;
    pending_grasp_request = -1;
    for (auto& p : participants) {
      p.answered_utime = -1;
      p.answered_request = -1;
      p.consecutive_timeouts = 0;
      p.dropped = false;
    }
    ++counters.scenario_loads;
    return true;
  }

  // A reload restarts the robot clock at 0 (sim/DRIVER_CONTRACT.md, "Clock"). Commands stamped
  // before it are still in flight, and every process refuses the first kClockRestartStamps - 1
  // states and frames of the new clock (quadsag/bus/clock.hpp), so it cannot answer them:
  // lockstep does not wait for those (it timed out on each, about 4 per reset in a soak), and
  // the old commands are restart_drops, not rejects.
  void NoteClockRestart(int64_t old_time_us) {
    const int64_t t = world->time_us();
    const int64_t tolerance = bus::kDefaultClockToleranceUs;
    if (leg_sub) leg_sub->NoteClockRestart(old_time_us, t, tolerance);
    if (arm_sub) arm_sub->NoteClockRestart(old_time_us, t, tolerance);
    if (sag_sub) sag_sub->NoteClockRestart(old_time_us, t, tolerance);
    if (det_sub) det_sub->NoteClockRestart(old_time_us, t, tolerance);
    unanswerable_states = unanswerable_frames = bus::kClockRestartStamps - 1;
    state_answerable = frame_answerable = false;  // the last published ones were of the old clock
  }

  // Renders the wrist camera into `frame` (stamped with the current state time).
  void RenderFrame() {
    world_scene.Update(*world);
    render::Camera camera;
    camera.model = camera_model;
    camera.X_WC = world->X_WC();
    std::string error;
    if (!renderer->Render(world_scene.scene(), camera, &images, &error)) {
      ++counters.render_errors;
      std::fprintf(stderr, "sim: render failed: %s\n", error.c_str());
      return;
    }
    frame.utime = world->time_us();
    ++frame.frame_id;
    const auto rgb = images.rgb();
    std::copy(rgb.begin(), rgb.end(), frame.color.begin());
    images.CopyDepthBytesLittleEndian(frame.depth.data());
    PutPose(world->X_BC(), frame.p_BC, frame.quat_BC);
    PutPose(world->X_WC(), frame.p_WC, frame.quat_WC);
    if (compress && !camera_codec::EncodeFrame(frame, encode, &wire_frame, &error)) {
      ++counters.render_errors;
      std::fprintf(stderr, "sim: encoding the frame failed: %s\n", error.c_str());
      return;
    }
    if (camera_pub.Publish(compress ? wire_frame : frame)) {
      ++counters.frames;
      last_frame_utime = frame.utime;
      frame_answerable = unanswerable_frames == 0;
      if (unanswerable_frames > 0) --unanswerable_frames;
    }
  }

  // Publishes what a driver publishes at the current time.
  void PublishOutputs() {
    const int64_t t = world->time_us();
    world->GetRobotState(&state);
    if (counters.steps % options.state_decimation == 0 && state_pub.Publish(state)) {
      state_answerable = unanswerable_states == 0;
      if (unanswerable_states > 0) --unanswerable_states;
    }
    if (options.camera.enabled && t >= next_frame_us) {
      RenderFrame();
      next_frame_us += std::llround(1e6 / options.camera.fps);
    }
    if (t >= next_truth_us) {
      world->GetTruth(&truth);
      truth.paused = paused;
      truth_pub.Publish(truth);
      next_truth_us += std::llround(1e6 / options.truth_rate_hz);
    }
  }

  // Lockstep: which participants still owe an answer for the current time.
  bool Waiting(int64_t t) const {
    for (const auto& p : participants) {
      if (p.dropped || !p.heard) continue;
      if (p.config.on == "period") {
        const int64_t period = int64_t{p.config.period_ms} * 1000;
        if (state_answerable && t % period == 0 && p.answered_utime < t) return true;
      } else if (p.config.on == "frame") {
        if (frame_answerable && last_frame_utime == t && p.answered_utime < t) return true;
      } else if (p.config.on == "request") {
        if (pending_grasp_request >= 0 && p.answered_request < pending_grasp_request) return true;
      }
    }
    return false;
  }

  void OnTimeout(int64_t t) {
    ++counters.lockstep_timeouts;
    for (auto& p : participants) {
      if (p.dropped || !p.heard) continue;
      bool late = false;
      if (p.config.on == "period") {
        late = state_answerable && t % (int64_t{p.config.period_ms} * 1000) == 0 &&
               p.answered_utime < t;
      } else if (p.config.on == "frame") {
        late = frame_answerable && last_frame_utime == t && p.answered_utime < t;
      } else {
        late = pending_grasp_request >= 0 && p.answered_request < pending_grasp_request;
      }
      if (!late) continue;
      if (++p.consecutive_timeouts >= options.lockstep_drop_after) {
        p.dropped = true;
        p.heard = false;  // waited for again once it answers again (Rejoin)
        std::fprintf(stderr, "sim: lockstep: %s stopped answering %s; not waiting for it\n",
                     p.config.name.c_str(), p.config.channel.c_str());
      }
    }
    if (pending_grasp_request >= 0) pending_grasp_request = -1;  // do not wait for it twice
  }

  void WaitForAnswers() {
    const int64_t t = world->time_us();
    if (!Waiting(t)) return;
    ++counters.lockstep_waits;
    const int64_t deadline =
        bus::WallClockRate::NowMonotonicUs() + std::llround(options.lockstep_timeout_s * 1e6);
    while (Waiting(t) && !stop) {
      const int64_t left = deadline - bus::WallClockRate::NowMonotonicUs();
      if (left <= 0) {
        OnTimeout(t);
        return;
      }
      bus.Handle(static_cast<int>(std::min<int64_t>(left / 1000 + 1, 50)));
    }
    // Timeouts in a row are counted per participant and cleared by its own answers only: a
    // silent trunk controller (every 4th step) is dropped although the arm answers in between.
  }

  // Lockstep start: hold the first state until every participant has been heard from.
  void WaitForParticipants() {
    const int64_t deadline = bus::WallClockRate::NowMonotonicUs() +
                             std::llround(options.lockstep_start_timeout_s * 1e6);
    auto all_heard = [&] {
      for (const auto& p : participants)
        if (!p.heard) return false;
      return true;
    };
    while (!all_heard() && !stop && bus::WallClockRate::NowMonotonicUs() < deadline) {
      world->GetRobotState(&state);
      state_pub.Publish(state);
      UpdateHeartbeat();
      bus.Handle(100);
    }
    for (const auto& p : participants)
      if (!p.heard)
        std::fprintf(stderr, "sim: lockstep: no sign of %s; starting without waiting for it\n",
                     p.config.name.c_str());
    started = true;
  }

  // Before every step: an ENGAGE received by now damps the robot from this step on (within
  // 1 ms of robot time); each RESET is answered with RELEASED (three times: datagrams get lost),
  // released before or not, so the operator's tool always hears an answer; while latched, the
  // ENGAGE is repeated at 10 Hz of wall time for processes that start meanwhile.
  void ServiceEstop() {
    if (!options.estop_enabled) return;  // a faulty driver on purpose (driver-check's test)
    if (estop.engaged() != world->estop()) {
      world->SetEstop(estop.engaged());
      std::fprintf(stderr, "sim: %s at %.3f s\n",
                   estop.engaged() ? estop.latch().Describe().c_str() : "E-stop released",
                   1e-6 * static_cast<double>(world->time_us()));
    }
    estop.TakeEngaged();
    estop.TakeReleased();
    // RELEASED only when released: an ENGAGE handled after the RESET holds the robot stopped.
    if (estop.TakeResetRequest() && !estop.engaged())
      for (int i = 0; i < 3; ++i) estop.Send(estop_t::RELEASED);
    if (!estop.engaged()) return;
    const int64_t now = bus::WallClockRate::NowMonotonicUs();
    if (now - last_estop_repeat_us >= 100'000) {
      last_estop_repeat_us = now;
      estop.Send(estop_t::ENGAGE, estop.latch().reason());
    }
  }

  void UpdateHeartbeat() {
    const bool degraded = world->leg_damping() || world->arm_damping();
    std::string detail;
    if (world->estop()) {
      detail += estop.latch().Describe() + ": damping, latched until reset ";
    } else {
      if (world->leg_damping()) detail += "legs damping (no fresh LEG_COMMAND) ";
      if (world->arm_damping()) detail += "arm damping (no fresh ARM_COMMAND) ";
    }
    if (paused) detail += "paused";
    watchdog_state = (world->leg_damping() ? 1 : 0) + (world->arm_damping() ? 2 : 0);
    heartbeat.SetState(degraded || paused ? heartbeat_t::DEGRADED : heartbeat_t::RUNNING, detail);
    heartbeat.Update(world->time_us());
  }

  void StepOnce() {
    const bus::ComputeTimer timer;
    ServiceEstop();
    if (!paused) {
      world->Step();
      ++counters.steps;
      if (!world->failure().empty() && !stop) {  // an ODE error: the physics state is gone
        std::fprintf(stderr, "sim: physics engine failed: %s\n", world->failure().c_str());
        heartbeat.SetState(heartbeat_t::FAULT, "physics engine failed: " + world->failure());
        heartbeat.Update(world->time_us());
        stop = true;
      }
    }
    loop_stats.Record(world->time_us(), timer.ElapsedUs());
  }
};

SimNode::SimNode(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimNode::~SimNode() = default;

std::unique_ptr<SimNode> SimNode::Create(bus::Bus& bus, const model::RobotDescription& robot,
                                         const SimNodeOptions& options, std::string* error) {
  std::string why;
  if (!options.IsValid(&why)) {
    if (error) *error = "sim options: " + why;
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(bus, robot, options);
  Impl& s = *impl;
  sim::WorldOptions world_options = options.world;
  if (!options.watchdog_enabled) world_options.watchdog_timeout = 1e9;  // faulty driver on purpose
  s.world = std::make_unique<sim::World>(robot, world_options);

  const model::CameraIntrinsics* mode =
      robot.camera.FindMode(options.camera.width, options.camera.height);
  if (mode == nullptr) {
    if (error)
      *error = "camera: the wrist camera has no " + std::to_string(options.camera.width) + "x" +
               std::to_string(options.camera.height) + " mode in " + robot.source_path;
    return nullptr;
  }
  s.camera_model.width = mode->width;
  s.camera_model.height = mode->height;
  s.camera_model.fx = mode->fx;
  s.camera_model.fy = mode->fy;
  s.camera_model.cx = mode->cx;
  s.camera_model.cy = mode->cy;
  s.camera_model.depth_min = robot.camera.depth_range.min;
  s.camera_model.depth_max = robot.camera.depth_range.max;
  render::RendererOptions ro;
  ro.max_width = mode->width;
  ro.max_height = mode->height;
  if (options.camera.noise_std_per_z2 > 0 || options.camera.dropout > 0) {
    ro.noise.enabled = true;
    ro.noise.std_per_z2 = options.camera.noise_std_per_z2;
    ro.noise.random_dropout = options.camera.dropout;
  }
  s.renderer = render::Renderer::Create(ro, &why);
  if (!s.renderer) {
    if (error) *error = "camera: " + why;
    return nullptr;
  }
  s.images = s.renderer->MakeImages();
  camera_intrinsics_t k{};
  k.width = mode->width;
  k.height = mode->height;
  k.fx = mode->fx, k.fy = mode->fy, k.cx = mode->cx, k.cy = mode->cy;
  s.frame.color_intrinsics = k;
  s.frame.depth_intrinsics = k;  // depth registered to colour
  s.frame.color_encoding = camera_frame_t::COLOR_RGB8;
  s.frame.depth_encoding = camera_frame_t::DEPTH_U16_MM;
  s.frame.color_size = k.width * k.height * 3;
  s.frame.color.resize(s.frame.color_size);
  s.frame.depth_size = k.width * k.height * 2;
  s.frame.depth.resize(s.frame.depth_size);
  s.frame.depth_min = robot.camera.depth_range.min;
  s.frame.depth_max = robot.camera.depth_range.max;
  s.encode.color = options.camera.color_encoding;
  s.encode.jpeg_quality = options.camera.jpeg_quality;
  s.encode.depth = options.camera.depth_encoding;
  s.compress = s.encode.color != "raw" || s.encode.depth != "raw";

  for (const auto& p : options.participants) s.participants.push_back({p});
  Impl* self = impl.get();
  s.leg_sub = std::make_unique<bus::Subscriber<leg_command_t>>(
      bus, bus::channels::kLegCommand, 200, [self](const leg_command_t& c) { self->OnLeg(c); });
  s.arm_sub = std::make_unique<bus::Subscriber<arm_command_t>>(
      bus, bus::channels::kArmCommand, 200, [self](const arm_command_t& c) { self->OnArm(c); });
  s.control_sub = std::make_unique<bus::Subscriber<sim_control_t>>(
      bus, bus::channels::kSimControl, 50, [self](const sim_control_t& c) { self->OnControl(c); });
  s.sag_sub = std::make_unique<bus::Subscriber<sag_command_t>>(
      bus, bus::channels::kSagCommand, 50,
      [self](const sag_command_t& c) { self->Answer("SAG_COMMAND", c.utime); });
  s.det_sub = std::make_unique<bus::Subscriber<detections_t>>(
      bus, bus::channels::kDetections, 50,
      [self](const detections_t& d) { self->Answer("DETECTIONS", d.utime); });
  s.grasp_req_sub = std::make_unique<bus::Subscriber<grasp_request_t>>(
      bus, bus::channels::kGraspRequest, 50,
      [self](const grasp_request_t& r) { self->OnGraspRequest(r); });
  s.grasp_sub = std::make_unique<bus::Subscriber<grasp_candidates_t>>(
      bus, bus::channels::kGraspCandidates, 50,
      [self](const grasp_candidates_t& c) { self->OnGraspCandidates(c); });
  s.heartbeat_sub = std::make_unique<bus::Subscriber<heartbeat_t>>(
      bus, bus::channels::kHeartbeat, 200, [self](const heartbeat_t& h) { self->OnHeartbeat(h); });

  // Answers are stamped with a state this simulator published: never ahead of its time, at most
  // the clock tolerance behind. Issue 17: one LEG_COMMAND stamped INT64_MAX stopped lockstep
  // waiting for the trunk for good. Refused stamps are counted as rejected.
  const auto sim_now = [self] { return self->world->time_us(); };
  s.leg_sub->RejectStampsOutside(sim_now, bus::kDefaultClockToleranceUs, 0);
  s.arm_sub->RejectStampsOutside(sim_now, bus::kDefaultClockToleranceUs, 0);
  s.sag_sub->RejectStampsOutside(sim_now, bus::kDefaultClockToleranceUs, 0);
  s.det_sub->RejectStampsOutside(sim_now, bus::kDefaultClockToleranceUs, 0);

  s.heartbeat.Track(*s.leg_sub);
  s.heartbeat.Track(*s.arm_sub);
  s.heartbeat.Track(*s.control_sub);
  // The lockstep answers and the heartbeats it listens to: their drops too.
  s.heartbeat.Track(*s.sag_sub);
  s.heartbeat.Track(*s.det_sub);
  s.heartbeat.Track(*s.grasp_req_sub);
  s.heartbeat.Track(*s.grasp_sub);
  s.heartbeat.Track(*s.heartbeat_sub);
  s.heartbeat.Track(s.state_pub);
  s.heartbeat.Track(s.camera_pub);
  s.heartbeat.TrackCounter("lockstep_timeouts", &s.counters.lockstep_timeouts);
  s.heartbeat.TrackCounter("lockstep_rejoins", &s.counters.lockstep_rejoins);
  s.heartbeat.TrackCounter("render_errors", &s.counters.render_errors);
  s.heartbeat.TrackCounter("control_errors", &s.counters.control_errors);
  s.heartbeat.TrackCounter("leg_watchdog_trips", &s.world->leg_watchdog_trips_ref());
  s.heartbeat.TrackCounter("arm_watchdog_trips", &s.world->arm_watchdog_trips_ref());
  s.heartbeat.TrackCounter("watchdog_damping", &s.watchdog_state);
  s.estop.Track(&s.heartbeat);
  s.heartbeat.TrackCounter("estop_ignored_commands", &s.world->estop_ignored_commands_ref());
  s.heartbeat.TrackLoop(&s.loop_stats);
  s.BuildRenderScene();
  return std::unique_ptr<SimNode>(new SimNode(std::move(impl)));
}

bool SimNode::LoadScenario(const scenario::Scenario& scenario, std::string* error) {
  return impl_->Load(scenario, error);
}

bool SimNode::LoadScenarioFile(const std::string& path, std::optional<uint64_t> seed,
                               std::string* error) {
  scenario::Scenario s;
  if (!scenario::LoadScenario(path, &s, error, seed)) return false;
  return impl_->Load(s, error);
}

void SimNode::StepLockstep() {
  Impl& s = *impl_;
  if (!s.started) s.WaitForParticipants();
  s.PublishOutputs();
  s.bus.HandleAvailable();
  if (!s.paused) s.WaitForAnswers();
  s.UpdateHeartbeat();
  s.StepOnce();
}

void SimNode::Run(double sim_seconds) {
  Impl& s = *impl_;
  const int64_t end_us = sim_seconds > 0 ? std::llround(sim_seconds * 1e6) : INT64_MAX;
  if (s.lockstep()) {
    while (!s.stop && s.world->time_us() < end_us) {
      StepLockstep();
      if (s.paused) s.bus.Handle(10);
    }
    return;
  }
  // Realtime: keep sim time on the wall clock; catch up at most 20 steps at once, so a slow
  // machine slows the simulation instead of spiralling.
  const int64_t start_wall = bus::WallClockRate::NowMonotonicUs();
  int64_t wall_offset = 0;  // sim time lost to pauses and overload
  bus::WallClockRate rate(1000.0);
  while (!s.stop && s.world->time_us() < end_us) {
    s.bus.HandleAvailable();
    if (s.paused) s.ServiceEstop();  // each step services it (StepOnce); a paused sim here
    const int64_t target = bus::WallClockRate::NowMonotonicUs() - start_wall - wall_offset;
    int steps = 0;
    while (!s.paused && s.world->time_us() < target && steps < 20) {
      s.PublishOutputs();
      s.StepOnce();
      ++steps;
      s.bus.HandleAvailable();
    }
    if (s.paused || target - s.world->time_us() > 20000)
      wall_offset = bus::WallClockRate::NowMonotonicUs() - start_wall - s.world->time_us();
    s.UpdateHeartbeat();
    rate.Wait();
  }
}

bool SimNode::RenderView(const render::Camera& camera, render::Images* images,
                         std::string* error) {
  Impl& s = *impl_;
  s.world_scene.Update(*s.world);
  if (!s.view_renderer || s.view_renderer->options().max_width < camera.model.width ||
      s.view_renderer->options().max_height < camera.model.height) {
    render::RendererOptions ro;
    ro.max_width = std::max(camera.model.width, images->max_width());
    ro.max_height = std::max(camera.model.height, images->max_height());
    s.view_renderer = render::Renderer::Create(ro, error);
    if (!s.view_renderer) return false;
  }
  return s.view_renderer->Render(s.world_scene.scene(), camera, images, error);
}

void SimNode::Stop() { impl_->stop = true; }
const sim::World& SimNode::world() const { return *impl_->world; }
sim::World& SimNode::mutable_world() { return *impl_->world; }
const SimCounters& SimNode::counters() const { return impl_->counters; }
bool SimNode::paused() const { return impl_->paused; }

}  // namespace quadsag::simnode
