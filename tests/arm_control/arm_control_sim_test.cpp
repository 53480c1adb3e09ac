// The arm controller closing the loop in the ODE simulator (in-process, 1 kHz lockstep by
// construction). The detector is replaced by a GROUND-TRUTH STAND-IN: the target's centre from
// SIM_TRUTH projected through the camera pose with the 424x240 intrinsics of camera.yaml, only
// when it is in front of the camera and inside the image, published at 15 Hz with the frame's
// utime. The SAG_COMMAND unit sets are scripted by each test (the supervisor is not in the loop).
// The legs either hold a stand by joint PD plus the static weight share (as sim/world's HoldLegs:
// the experiments with the base standing still), or are driven by the real trunk controller
// (libs/locomotion) at 250 Hz fed with the arm controller's BASE_COMMAND, as the processes do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "hold_legs.hpp"
#include "quadsag/arm_control/arm_controller.hpp"
#include "quadsag/locomotion/trunk_controller.hpp"
#include "quadsag/sim/world.hpp"

namespace quadsag {
namespace {

using arm_control::ArmController;
using Cmd = sag_command_t;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kFx = 314.625, kFy = 314.625, kCx = 212.26, kCy = 120.86;
constexpr int kWidth = 424, kHeight = 240;
constexpr double kStandHeight = 0.596;

std::string PlotDir() {
  const std::string dir = QUADSAG_BINARY_DIR "/tests/arm_control/plots";
  std::filesystem::create_directories(dir);
  return dir;
}

struct Series {
  std::string name;
  cv::Scalar color;
  std::vector<cv::Point2d> points;
};

// Line plot of several series into a PNG (axes with min/max labels).
void SavePlot(const std::string& file, const std::string& title, const std::string& x_label,
              const std::string& y_label, const std::vector<Series>& series, bool equal_axes) {
  const int W = 900, H = 560, L = 80, R = 20, T = 40, B = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  const double mx = 0.05 * (x1 - x0), my = 0.05 * (y1 - y0);
  x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  if (equal_axes) {
    const double sx = (x1 - x0) / (W - L - R), sy = (y1 - y0) / (H - T - B), s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * (W - L - R), x1 = cx + 0.5 * s * (W - L - R);
    y0 = cy - 0.5 * s * (H - T - B), y1 = cy + 0.5 * s * (H - T - B);
  }
  auto px = [&](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(L + (p.x - x0) / (x1 - x0) * (W - L - R)),
                     static_cast<int>(H - B - (p.y - y0) / (y1 - y0) * (H - T - B)));
  };
  cv::rectangle(img, cv::Point(L, T), cv::Point(W - R, H - B), cv::Scalar(0, 0, 0), 1);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", x0);
  cv::putText(img, buf, cv::Point(L, H - B + 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
  std::snprintf(buf, sizeof buf, "%.2f", x1);
  cv::putText(img, buf, cv::Point(W - R - 50, H - B + 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0});
  std::snprintf(buf, sizeof buf, "%.2f", y0);
  cv::putText(img, buf, cv::Point(5, H - B), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
  std::snprintf(buf, sizeof buf, "%.2f", y1);
  cv::putText(img, buf, cv::Point(5, T + 10), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
  cv::putText(img, title, cv::Point(L, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0});
  cv::putText(img, x_label, cv::Point(W / 2, H - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  cv::putText(img, y_label, cv::Point(5, T - 10), cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  int legend_y = T + 20;
  for (const auto& s : series) {
    for (std::size_t i = 1; i < s.points.size(); ++i)
      cv::line(img, px(s.points[i - 1]), px(s.points[i]), s.color, 2, cv::LINE_AA);
    cv::putText(img, s.name, cv::Point(W - R - 200, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                s.color);
    legend_y += 20;
  }
  cv::imwrite(file, img);
}

enum class Legs { kHold, kTrunkController };

class SimHarness {
 public:
  explicit SimHarness(const sim::SceneSpec& scene, Legs legs = Legs::kHold) : legs_(legs) {
    std::string error;
    EXPECT_TRUE(
        model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_, &error))
        << error;
    world_ = std::make_unique<sim::World>(desc_, sim::WorldOptions{});
    EXPECT_TRUE(world_->Load(scene, &error)) << error;
    EXPECT_TRUE(arm_control::LoadArmControlConfig(
        QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml", &config_, &error))
        << error;
    controller_ = std::make_unique<ArmController>(world_->model().arm(), config_);
    if (legs_ == Legs::kTrunkController) {
      locomotion::TrunkControllerConfig trunk_config;
      EXPECT_TRUE(locomotion::LoadTrunkControllerConfig(
          QUADSAG_SOURCE_DIR "/configs/controllers/trunk_controller.yaml", &trunk_config, &error))
          << error;
      trunk_ = std::make_unique<locomotion::TrunkController>(desc_, trunk_config);
    }
    target_ = scene.target_name;
    last_yaw_ = TruthYaw();
  }

  // One 1 ms tick: state -> (15 Hz) ground-truth detection -> arm controller -> legs (stand hold,
  // or the trunk controller every 4th tick on the arm controller's BASE_COMMAND) -> step.
  const arm_control::ArmControllerOutput& Tick(sag_command_t sag) {
    world_->GetRobotState(&state_);
    if (!target_.empty() &&
        (last_detection_us_ < 0 || state_.utime - last_detection_us_ >= kDetectionPeriodUs)) {
      UpdateDetection();
      last_detection_us_ = state_.utime;
    }
    sag.utime = state_.utime;
    sag.sequence = 1;
    const auto& out =
        controller_->Step(state_, target_.empty() ? nullptr : &detection_, sag, state_.utime);
    if (legs_ == Legs::kTrunkController) {
      if (state_.utime % 4000 == 0) {
        leg_command_ = trunk_->Step(state_, out.base, state_.utime);
        leg_command_.utime = state_.utime;
        world_->SetLegCommand(leg_command_);
      }
    } else {
      world_->SetLegCommand(HoldLegs());
    }
    world_->SetArmCommand(out.arm);
    world_->Step();
    CheckLimits();
    const double yaw = TruthYaw();
    turned_ += std::remainder(yaw - last_yaw_, 2 * M_PI);
    last_yaw_ = yaw;
    fallen_ = fallen_ || Fallen();
    return out;
  }

  // True pixel error of the target now (from SIM_TRUTH), or -1 if it is behind the camera.
  double PixelError() const {
    const Vector3d p_C = world_->X_WC().inverse() * TargetPosition();
    if (p_C.z() < 0.05) return -1;
    return std::hypot(kFx * p_C.x() / p_C.z() + kCx - 0.5 * kWidth,
                      kFy * p_C.y() / p_C.z() + kCy - 0.5 * kHeight);
  }

  Vector3d TargetPosition() const {
    sim_truth_t truth;
    world_->GetTruth(&truth);
    for (const auto& o : truth.objects)
      if (o.name == target_) return Vector3d(o.p_W[0], o.p_W[1], o.p_W[2]);
    return Vector3d::Zero();
  }

  bool Fallen() const {
    sim_truth_t truth;
    world_->GetTruth(&truth);
    return truth.robot_fallen;
  }

  // Truth: trunk yaw, end-effector in W (simulated trunk pose and the measured joints), and the
  // end-effector -> target geometry in the base xy plane (distance, bearing from B's x axis).
  double TruthYaw() const {
    const Eigen::Matrix3d R = world_->X_WB().linear();
    return std::atan2(R(1, 0), R(0, 0));
  }
  Vector3d TruthEe() const {
    model::ArmKinematics kin;
    world_->model().arm().ForwardKinematics(q(), &kin);
    return world_->X_WB() *
           world_->model().arm().X_BF(kin, model::ArmFrame::kEndEffector).translation();
  }
  arm_control::EeObjectGeometry TruthEeObject() const {
    const Isometry3d X_BW = world_->X_WB().inverse();
    return arm_control::ComputeEeObject(X_BW * TruthEe(), X_BW * TargetPosition());
  }

  model::ArmVector q() const {
    model::ArmVector q;
    for (int i = 0; i < 7; ++i) q[i] = state_.arm_q[i];
    return q;
  }

  sim::World& world() { return *world_; }
  ArmController& controller() { return *controller_; }
  locomotion::TrunkController* trunk() { return trunk_.get(); }
  const robot_state_t& state() const { return state_; }
  double max_limit_violation() const { return max_limit_violation_; }
  double turned() const { return turned_; }  // unwrapped truth yaw change since the start
  bool ever_fallen() const { return fallen_; }
  double time() const { return world_->time_us() * 1e-6; }

 private:
  leg_command_t HoldLegs() const { return testing::HoldLegs(*world_, state_); }

  // GROUND-TRUTH STAND-IN for the detector.
  void UpdateDetection() {
    detections_t& d = detection_;
    d.utime = state_.utime;
    d.frame_id++;
    d.image_width = kWidth;
    d.image_height = kHeight;
    d.target_class = "bottle";
    const Isometry3d X_WC = world_->X_WC();
    const Vector3d p_W = TargetPosition();
    const Vector3d p_C = X_WC.inverse() * p_W;
    const double u = kCx + kFx * p_C.x() / p_C.z(), v = kCy + kFy * p_C.y() / p_C.z();
    const bool visible = p_C.z() > 0.1 && u >= 0 && u < kWidth && v >= 0 && v < kHeight;
    d.num_detections = visible ? 1 : 0;
    d.detections.resize(visible ? 1 : 0);
    d.has_target = visible;
    d.target_index = visible ? 0 : -1;
    d.frames_since_seen = visible ? 0 : d.frames_since_seen + 1;
    if (!visible) return;
    d.detections[0].class_name = "bottle";
    d.detections[0].confidence = 1;
    d.detections[0].center_px[0] = u;
    d.detections[0].center_px[1] = v;
    d.detections[0].box[0] = u - 5, d.detections[0].box[1] = v - 10;
    d.detections[0].box[2] = u + 5, d.detections[0].box[3] = v + 10;
    d.target_center_norm[0] = p_C.x() / p_C.z();
    d.target_center_norm[1] = p_C.y() / p_C.z();
    d.target_3d_valid = true;
    d.target_depth = p_C.z();
    for (int i = 0; i < 3; ++i) {
      d.p_C_target[i] = p_C[i];
      d.p_W_target[i] = p_W[i];
    }
  }

  void CheckLimits() {
    const auto& arm = world_->model().arm();
    for (int i = 0; i < 7; ++i) {
      const double q = state_.arm_q[i];
      if (std::isfinite(arm.lower_limits()[i]))
        max_limit_violation_ = std::max(max_limit_violation_, arm.lower_limits()[i] - q);
      if (std::isfinite(arm.upper_limits()[i]))
        max_limit_violation_ = std::max(max_limit_violation_, q - arm.upper_limits()[i]);
    }
  }

  static constexpr int64_t kDetectionPeriodUs = 66667;  // 15 Hz

  Legs legs_;
  model::RobotDescription desc_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<locomotion::TrunkController> trunk_;
  leg_command_t leg_command_{};
  double turned_ = 0, last_yaw_ = 0;
  bool fallen_ = false;
  arm_control::ArmControlConfig config_;
  std::unique_ptr<ArmController> controller_;
  std::string target_;
  robot_state_t state_{};
  detections_t detection_{};
  int64_t last_detection_us_ = -1;
  double max_limit_violation_ = -1e9;
};

sim::SceneSpec BottleScene(const Vector3d& p_W_bottle) {
  sim::SceneSpec scene;
  scene.name = "arm_control_bottle";
  scene.X_WB = Isometry3d(Eigen::Translation3d(0, 0, kStandHeight));
  sim::ObjectSpec bottle;
  bottle.name = "bottle";
  bottle.class_name = "bottle";
  bottle.shape = sim::ShapeType::kCylinder;
  bottle.size = Vector3d(0.035, 0.22, 0);
  bottle.mass = 0.4;
  bottle.color = {200, 30, 30};
  bottle.X_WO = Isometry3d(Eigen::Translation3d(p_W_bottle));
  scene.objects.push_back(bottle);
  scene.target_name = "bottle";
  return scene;
}

// A start posture with the wrist at the search posture's position and the camera turned so the
// bottle is in view about `pixels` from the centre (joints 5 and 6 only).
model::ArmVector StartPostureSeeing(const model::ArmModel& arm, const model::ArmVector& home,
                                    const Vector3d& p_W, double pixels) {
  Isometry3d X_WB(Eigen::Translation3d(0, 0, kStandHeight));
  model::ArmVector best = home;
  double best_cost = 1e9;
  model::ArmKinematics kin;
  for (int a = 0; a <= 60; ++a) {
    for (int b = 0; b <= 40; ++b) {
      model::ArmVector q = home;
      q[4] = -1.5 + 3.0 * a / 60;
      q[5] = home[5] - 0.5 + 1.5 * b / 40;
      arm.ForwardKinematics(q, &kin);
      const Vector3d p_C = arm.X_WF(kin, model::ArmFrame::kCamera, X_WB).inverse() * p_W;
      if (p_C.z() < 0.3) continue;
      const double u = kCx + kFx * p_C.x() / p_C.z(), v = kCy + kFy * p_C.y() / p_C.z();
      if (u < 30 || u > kWidth - 30 || v < 30 || v > kHeight - 30) continue;
      const double e = std::hypot(u - 0.5 * kWidth, v - 0.5 * kHeight);
      const double cost = std::abs(e - pixels);
      if (cost < best_cost) best_cost = cost, best = q;
    }
  }
  return best;
}

// The thesis' decoupled experiment: bottle on the ground to the front-left, the wrist held at
// its position by joints 1, 2, 4, joints 5, 6, 7 servo the bottle to the image centre.
TEST(ArmControlSim, DecoupledServoingCentresTheBottleWithTheBaseStanding) {
  const Vector3d p_W_bottle(1.6, 0.8, 0.11);
  sim::SceneSpec scene = BottleScene(p_W_bottle);
  SimHarness probe(scene);  // only for the model and config
  const model::ArmVector start = StartPostureSeeing(
      probe.world().model().arm(), probe.controller().config().home_q, p_W_bottle, 110);
  scene.arm_q = start;
  SimHarness h(scene);
  sag_command_t sag{};
  sag.arm_units = Cmd::ARM_VISUAL_SERVOING;
  Series error{"pixel error", cv::Scalar(200, 0, 0), {}};
  Series ex{"u - u0", cv::Scalar(0, 150, 0), {}}, ey{"v - v0", cv::Scalar(0, 0, 200), {}};
  const Vector3d p_A_wrist0 = h.controller().circle().Point(0);  // reference only
  (void)p_A_wrist0;
  double e0 = -1, e_at_3s = -1, max_late = 0, max_wrist_drift = 0;
  Vector3d wrist_start = Vector3d::Zero();
  for (int k = 0; k < 4000; ++k) {
    const auto& out = h.Tick(sag);
    const Vector3d p_B_wrist(out.status.p_B_wrist[0], out.status.p_B_wrist[1],
                             out.status.p_B_wrist[2]);
    if (k == 0) wrist_start = p_B_wrist;
    max_wrist_drift = std::max(max_wrist_drift, (p_B_wrist - wrist_start).norm());
    if (k % 10 == 0) {
      const double e = h.PixelError();
      if (e0 < 0) e0 = e;
      error.points.emplace_back(k * 1e-3, e);
      ex.points.emplace_back(k * 1e-3, out.status.image_error_px[0]);
      ey.points.emplace_back(k * 1e-3, out.status.image_error_px[1]);
      if (k == 3000) e_at_3s = e;
      if (k >= 3000) max_late = std::max(max_late, e);
    }
  }
  SavePlot(PlotDir() + "/servoing_standing_image_error.png",
           "Decoupled IBVS, base standing: image error", "t [s]", "px", {error, ex, ey}, false);
  std::printf(
      "[servo standing] e0 = %.1f px, e(3 s) = %.2f px, max e(3..4 s) = %.2f px, "
      "wrist drift %.4f m, limit violation %.4f rad\n",
      e0, e_at_3s, max_late, max_wrist_drift, h.max_limit_violation());
  EXPECT_GT(e0, 60.0);
  EXPECT_GE(e_at_3s, 0.0);
  EXPECT_LT(e_at_3s, 10.0);
  EXPECT_LT(max_late, 10.0);
  EXPECT_LT(max_wrist_drift, 0.03);  // joints 1, 2, 4 keep the wrist in place
  EXPECT_LT(h.max_limit_violation(), 0.0);
  EXPECT_FALSE(h.Fallen());
}

constexpr double kDeg = M_PI / 180;
constexpr int kBaseShift = 16;  // ARM_STATUS.reached carries the base bits shifted by 16
const int32_t kCircle = int32_t{Cmd::ARM_WRIST_CIRCLE} | Cmd::ARM_EE_HEIGHT_ROLL;
const int32_t kAlignArm = int32_t{Cmd::ARM_WRIST_POSITION} | Cmd::ARM_VISUAL_SERVOING;

sag_command_t Units(int32_t arm, int32_t base, int8_t gait, int8_t side = 0) {
  sag_command_t sag{};
  sag.arm_units = arm;
  sag.base_units = base;
  sag.gait = gait;
  sag.side = side;
  return sag;
}

// Clearance of a point in B from the trunk box (x +-0.5, y +-0.25, z +-0.1).
double TrunkClearance(const double* pt) {
  const double dx = std::max(std::abs(pt[0]) - 0.5, 0.0);
  const double dy = std::max(std::abs(pt[1]) - 0.25, 0.0);
  const double dz = std::max(std::abs(pt[2]) - 0.1, 0.0);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Experiment 1: decoupled servoing with the real trunk controller standing and trotting in place
// (SAG gait trot, no base unit: zero twist). The trunk's motion reaches the servo through the
// base-twist term and the 15 Hz detections.
TEST(ArmControlSim, DecoupledServoingWhileTrottingInPlace) {
  const Vector3d p_W_bottle(1.6, 0.8, 0.11);
  sim::SceneSpec scene = BottleScene(p_W_bottle);
  SimHarness probe(scene);  // only for the model and config
  scene.arm_q = StartPostureSeeing(probe.world().model().arm(), probe.controller().config().home_q,
                                   p_W_bottle, 110);
  std::vector<Series> plot;
  double max_late_trot = -1;
  for (const bool trot : {false, true}) {
    SimHarness h(scene, Legs::kTrunkController);
    const sag_command_t sag = Units(Cmd::ARM_VISUAL_SERVOING, 0,
                                    trot ? base_command_t::GAIT_TROT : base_command_t::GAIT_STAND);
    Series error{trot ? "trotting (trunk controller)" : "standing (trunk controller)",
                 trot ? cv::Scalar(0, 0, 200) : cv::Scalar(200, 0, 0),
                 {}};
    double e0 = -1, max_late = 0, sum_late = 0;
    int n_late = 0;
    bool always_visible = true;
    for (int k = 0; k < 8000; ++k) {
      const auto& out = h.Tick(sag);
      if (k > 100 && !out.status.target_visible) always_visible = false;
      if (k % 10 == 0) {
        const double e = h.PixelError();
        if (e0 < 0) e0 = e;
        error.points.emplace_back(k * 1e-3, e);
        if (k >= 3000) {
          max_late = std::max(max_late, e < 0 ? 1e9 : e);
          sum_late += e, ++n_late;
        }
      }
    }
    const Vector3d p_WB = h.world().X_WB().translation();
    std::printf(
        "[servo %s] e0 = %.1f px, max e(3..8 s) = %.2f px, mean %.2f px, bottle always visible "
        "%d, base moved %.3f m, trunk mode %s, limit violation %.4f rad, fallen %d\n",
        trot ? "trotting" : "standing", e0, max_late, sum_late / n_late, always_visible,
        std::hypot(p_WB.x(), p_WB.y()), locomotion::ControllerModeName(h.trunk()->status().mode),
        h.max_limit_violation(), h.ever_fallen());
    plot.push_back(error);
    EXPECT_FALSE(h.ever_fallen());
    EXPECT_LT(h.max_limit_violation(), 0.0);
    EXPECT_GT(e0, 60.0);
    if (trot) {
      EXPECT_TRUE(h.trunk()->status().trotting);
      max_late_trot = max_late;
    } else {
      EXPECT_LT(max_late, 10.0);  // as with the legs held
    }
  }
  SavePlot(PlotDir() + "/servoing_standing_vs_trotting_image_error.png",
           "Decoupled IBVS, image error: standing vs trotting in place", "t [s]", "px", plot,
           false);
  EXPECT_LT(max_late_trot, 25.0);
}

// Experiment 2: the search motions in order, no object: home, wrist circle to the left limit,
// look back left, wrist circle to the right limit, look back right, then home with the pi base
// rotation, the trunk controller turning the base (trot while BASE_ROTATE_YAW_PI runs, then
// stand).
TEST(ArmControlSim, SearchMotionsInOrderWithThePiBaseRotation) {
  sim::SceneSpec scene;
  scene.name = "arm_control_search";
  scene.X_WB = Isometry3d(Eigen::Translation3d(0, 0, kStandHeight));
  SimHarness h(scene, Legs::kTrunkController);
  struct Phase {
    const char* name;
    int32_t arm_units, base_units;
    int8_t side, gait;
    double max_seconds;
    bool timed = false;
  };
  constexpr int8_t kStand = base_command_t::GAIT_STAND, kTrot = base_command_t::GAIT_TROT;
  // The wrist circles with the camera kept level and looking outwards (Height and Roll Arm EE).
  const Phase phases[] = {
      {"home", Cmd::ARM_HOME_POSTURE, 0, 0, kStand, 3},
      {"circle left", kCircle, 0, +1, kStand, 8},
      {"look back left", Cmd::ARM_EE_LOOK_BACK, 0, +1, kStand, 6},
      {"circle right", kCircle, 0, -1, kStand, 14},
      {"look back right", Cmd::ARM_EE_LOOK_BACK, 0, -1, kStand, 6},
      {"home + rotate pi", Cmd::ARM_HOME_POSTURE, Cmd::BASE_ROTATE_YAW_PI, 0, kTrot, 15},
      {"home, stand", Cmd::ARM_HOME_POSTURE, 0, 0, kStand, 2, true},
  };
  Series wrist{"wrist", cv::Scalar(200, 0, 0), {}}, ee{"end-effector", cv::Scalar(0, 150, 0), {}},
      base{"arm base", cv::Scalar(0, 0, 200), {}};
  base.points.emplace_back(0.40, 0.0);
  base.points.emplace_back(0.41, 0.0);
  Series yaw{"base yaw (truth)", cv::Scalar(0, 0, 200), {}};
  double min_clearance = 1e9, t = 0, turned_before = 0;
  for (const Phase& p : phases) {
    const sag_command_t sag = Units(p.arm_units, p.base_units, p.gait, p.side);
    if (p.base_units != 0) turned_before = h.turned();
    bool done = false;
    int k = 0;
    for (; k < static_cast<int>(p.max_seconds * 1000) && !done; ++k) {
      const auto& out = h.Tick(sag);
      const auto& s = out.status;
      if (p.timed) {
        done = false;  // runs its full time
      } else if (p.base_units != 0) {
        done = (s.reached & (p.base_units << kBaseShift)) != 0;
      } else if (p.arm_units == kCircle) {
        done = p.side > 0 ? s.at_left_limit : s.at_right_limit;
      } else {
        done = (s.reached & p.arm_units) != 0 && k > 200;
      }
      for (const double* pt : {s.p_B_wrist, s.p_B_ee})
        min_clearance = std::min(min_clearance, TrunkClearance(pt));
      if (k % 20 == 0) {
        wrist.points.emplace_back(s.p_B_wrist[0], s.p_B_wrist[1]);
        ee.points.emplace_back(s.p_B_ee[0], s.p_B_ee[1]);
        yaw.points.emplace_back(t + k * 1e-3, h.turned());
      }
    }
    t += k * 1e-3;
    std::printf("[search] %-16s %s after %.2f s (t = %.2f s)\n", p.name,
                done || p.timed ? "done" : "NOT DONE", k * 1e-3, t);
    if (!p.timed) {
      EXPECT_TRUE(done) << p.name;
    }
  }
  const double rotation = h.turned() - turned_before;
  SavePlot(PlotDir() + "/search_positions_top_view.png",
           "Search: wrist, end-effector and arm base in B (top view)", "x_B [m]", "y_B [m]",
           {wrist, ee, base}, true);
  SavePlot(PlotDir() + "/search_base_yaw.png", "Search: base yaw change (truth)", "t [s]", "rad",
           {yaw}, false);
  std::printf(
      "[search] pi rotation: turned %.4f rad (error %.2f deg), yaw drift before it %.2f deg, min "
      "clearance to the trunk %.3f m, max joint-limit violation %.4f rad, fallen %d\n",
      rotation, (rotation - M_PI) / kDeg, turned_before / kDeg, min_clearance,
      h.max_limit_violation(), h.ever_fallen());
  EXPECT_NEAR(rotation, M_PI, 5 * kDeg);
  EXPECT_GT(min_clearance, 0.05);
  EXPECT_LT(h.max_limit_violation(), 0.0);
  EXPECT_FALSE(h.ever_fallen());
}

// Search phase used before alignment and approach: the wrist circles towards `side` with the
// camera level until the bottle is seen (gait stand). Returns false if never seen.
bool FindTarget(SimHarness* h, int8_t side, double max_seconds) {
  const sag_command_t sag = Units(kCircle, 0, base_command_t::GAIT_STAND, side);
  for (int k = 0; k < static_cast<int>(max_seconds * 1000); ++k)
    if (h->Tick(sag).status.target_visible && k > 100) return true;
  return false;
}

struct AlignResult {
  bool found = false;
  double azimuth_A = 0;      // bearing of the object in A at the start, rad
  double yaw_error = 1e9;    // ARM_STATUS.yaw_error at the end, rad
  double max_late = 1e9;     // max |ARM_STATUS.yaw_error| over the last 0.5 s
  double truth_late = 1e9;   // the same from the truth
  double wrist_azimuth = 0;  // final wrist azimuth in A
  double turned = 0;
};

// Experiment 3: align (wrist to its circle on the object's bearing, clamped to the limits; the
// camera servoing; base yaw from the EE's yaw error; trot) for a fixed time.
AlignResult Align(const Vector3d& p_W_bottle, int8_t side, const std::string& tag) {
  SimHarness h(BottleScene(p_W_bottle), Legs::kTrunkController);
  AlignResult r;
  const Vector3d p_A = (h.world().X_WB() * h.world().model().arm().X_BA()).inverse() * p_W_bottle;
  r.azimuth_A = std::atan2(p_A.y(), p_A.x());
  r.found = FindTarget(&h, side, 10);
  if (!r.found) return r;
  const double turned0 = h.turned();
  const sag_command_t sag = Units(kAlignArm, Cmd::BASE_ROTATE_YAW_AS_EE, base_command_t::GAIT_TROT);
  Series yaw{"ARM_STATUS.yaw_error [deg]", cv::Scalar(200, 0, 0), {}};
  Series truth{"truth yaw error [deg]", cv::Scalar(0, 150, 0), {}};
  Series wrist{"wrist azimuth in A [deg]", cv::Scalar(0, 0, 200), {}};
  r.max_late = r.truth_late = 0;
  const Isometry3d X_AB = h.world().model().arm().X_BA().inverse();
  // 12 s of alignment; the last 0.5 s is judged. While trotting the yaw error swings by about
  // +-1.6 deg at the gait frequency (the EE, 0.7 m ahead of B, sways with the trunk), so the
  // check takes the largest |yaw error| of that window, not one sample.
  const int n = 12000;
  for (int k = 0; k < n; ++k) {
    const auto& s = h.Tick(sag).status;
    const double truth_error = h.TruthEeObject().yaw_error;
    const Vector3d p_A_wrist = X_AB * Vector3d(s.p_B_wrist[0], s.p_B_wrist[1], s.p_B_wrist[2]);
    const double az = std::atan2(p_A_wrist.y(), p_A_wrist.x());
    if (k % 20 == 0) {
      yaw.points.emplace_back(k * 1e-3, s.yaw_error / kDeg);
      truth.points.emplace_back(k * 1e-3, truth_error / kDeg);
      wrist.points.emplace_back(k * 1e-3, az / kDeg);
    }
    if (k >= n - 500) {
      r.max_late = std::max(r.max_late, s.target_visible ? std::abs(s.yaw_error) : 1e9);
      r.truth_late = std::max(r.truth_late, std::abs(truth_error));
    }
    r.yaw_error = s.yaw_error;
    r.wrist_azimuth = az;
  }
  r.turned = h.turned() - turned0;
  SavePlot(PlotDir() + "/align_" + tag + ".png", "Alignment (" + tag + "), trotting", "t [s]",
           "deg", {yaw, truth, wrist}, false);
  std::printf(
      "[align %s] object at %.1f deg in A (wrist limits +-%.1f deg): final yaw error %.2f deg, "
      "max |yaw error| last 0.5 s %.2f deg (truth %.2f deg), wrist azimuth %.1f deg, base turned "
      "%.1f deg, limit violation %.4f rad, fallen %d\n",
      tag.c_str(), r.azimuth_A / kDeg, h.controller().config().wrist_left_limit / kDeg,
      r.yaw_error / kDeg, r.max_late / kDeg, r.truth_late / kDeg, r.wrist_azimuth / kDeg,
      r.turned / kDeg, h.max_limit_violation(), h.ever_fallen());
  EXPECT_FALSE(h.ever_fallen()) << tag;
  EXPECT_LT(h.max_limit_violation(), 0.0) << tag;
  return r;
}

TEST(ArmControlSim, AlignsWithAnObjectInsideAndOutsideTheWristLimits) {
  const AlignResult inside = Align(Vector3d(1.5, 0.6, 0.11), +1, "inside");
  const AlignResult outside = Align(Vector3d(-0.25, 1.6, 0.11), +1, "outside");
  const double limit = 1.75;
  ASSERT_TRUE(inside.found);
  ASSERT_TRUE(outside.found);
  EXPECT_LT(std::abs(inside.azimuth_A), limit);
  EXPECT_GT(std::abs(outside.azimuth_A), limit);  // the base must turn for the wrist to reach it
  EXPECT_LT(inside.max_late, 3 * kDeg);
  EXPECT_LT(outside.max_late, 3 * kDeg);
  EXPECT_LT(inside.truth_late, 3 * kDeg);  // the same from the truth
  EXPECT_LT(outside.truth_late, 3 * kDeg);
  EXPECT_GT(outside.turned, 30 * kDeg);
}

struct ApproachResult {
  double distance_reached = -1;  // truth EE-object distance when the base unit reported reached
  double distance_final = -1;    // after standing
  struct YawCheck {
    double t = 0;     // s since the approach began
    double late = 0;  // max |yaw error| in the 0.5 s before t
    double peak = 0;  // max |yaw error| since the previous check (after the first 2 s)
  };
  std::vector<YawCheck> yaw_checks;
  double approach_start = 0;  // sim time, s
  double reached_after = -1;  // s of approach until BASE_MOVE_FORWARD_DISTANCE first reached
  Vector3d object_start = Vector3d::Zero(), object_end = Vector3d::Zero();
  double object_max_y = -1e9, object_min_y = 1e9;
};

// Experiments 4 and 5: align, then approach (BASE_MOVE_FORWARD_DISTANCE + BASE_ROTATE_YAW_AS_EE,
// trot) until the EE is 0.60 m from the object in the base xy plane, then stand. Distances are
// measured from the truth (simulated trunk pose, the arm's joints, the object's pose).
// `checks`: approach times (s) at which the yaw error must be back under 3 degrees.
ApproachResult Approach(const sim::SceneSpec& scene, const std::string& tag, double approach_s,
                        const std::vector<double>& checks) {
  SimHarness h(scene, Legs::kTrunkController);
  ApproachResult r;
  EXPECT_TRUE(FindTarget(&h, +1, 8)) << tag;
  Series base{"base (truth)", cv::Scalar(0, 0, 200), {}};
  Series ee{"end-effector (truth)", cv::Scalar(0, 150, 0), {}};
  Series object{"object (truth)", cv::Scalar(200, 0, 0), {}};
  Series dist{"EE-object distance, truth [m]", cv::Scalar(0, 150, 0), {}};
  Series yaw{"yaw error [rad]", cv::Scalar(200, 0, 0), {}};
  auto record = [&](double t, const arm_status_t& s) {
    const Vector3d p_B = h.world().X_WB().translation(), p_E = h.TruthEe(),
                   p_O = h.TargetPosition();
    base.points.emplace_back(p_B.x(), p_B.y());
    ee.points.emplace_back(p_E.x(), p_E.y());
    object.points.emplace_back(p_O.x(), p_O.y());
    dist.points.emplace_back(t, h.TruthEeObject().distance);
    yaw.points.emplace_back(t, s.yaw_error);
  };
  const double t0 = h.time();
  std::printf("[approach %s] approach starts at t = %.2f s\n", tag.c_str(), t0);
  const sag_command_t sag =
      Units(kAlignArm, int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} | Cmd::BASE_ROTATE_YAW_AS_EE,
            base_command_t::GAIT_TROT);
  std::size_t next_check = 0;
  double window_max = 0, peak = 0;
  r.approach_start = t0;
  r.object_start = h.TargetPosition();
  bool lost = false;
  for (int k = 0; k < static_cast<int>(approach_s * 1000); ++k) {
    const auto& s = h.Tick(sag).status;
    const double t = k * 1e-3;
    if (k > 200 && !s.target_visible) lost = true;
    if (k % 20 == 0) record(t, s);
    const double abs_yaw = s.target_visible ? std::abs(s.yaw_error) : 1e9;
    if (t > 2) peak = std::max(peak, abs_yaw);
    if (r.reached_after < 0 &&
        (s.reached & (int32_t{Cmd::BASE_MOVE_FORWARD_DISTANCE} << kBaseShift)) != 0)
      r.reached_after = t;
    const Vector3d p_O = h.TargetPosition();
    r.object_max_y = std::max(r.object_max_y, p_O.y());
    r.object_min_y = std::min(r.object_min_y, p_O.y());
    if (next_check < checks.size()) {
      if (t >= checks[next_check] - 0.5) window_max = std::max(window_max, abs_yaw);
      if (t + 1e-3 >= checks[next_check] - 1e-9) {
        r.yaw_checks.push_back({checks[next_check], window_max, peak});
        window_max = peak = 0;
        ++next_check;
      }
    }
  }
  r.object_end = h.TargetPosition();
  r.distance_reached = h.TruthEeObject().distance;
  const double status_distance = h.controller().output().status.ee_object_distance;
  // The SAG stops the base: stand, keep servoing.
  const sag_command_t stand = Units(kAlignArm, 0, base_command_t::GAIT_STAND);
  for (int k = 0; k < 1500; ++k) {
    const auto& s = h.Tick(stand).status;
    if (k % 20 == 0) record(approach_s + k * 1e-3, s);
  }
  r.distance_final = h.TruthEeObject().distance;
  SavePlot(PlotDir() + "/approach_" + tag + "_top_view.png",
           "Approach (" + tag + "): base, EE and object in W (top view)", "x_W [m]", "y_W [m]",
           {base, ee, object}, true);
  SavePlot(PlotDir() + "/approach_" + tag + "_distance_yaw.png",
           "Approach (" + tag + "): EE-object distance (truth) and yaw error", "t [s]", "",
           {dist, yaw}, false);
  std::printf(
      "[approach %s] after %.1f s of approach: EE-object distance %.3f m (truth; controller %.3f "
      "m); after 1.5 s standing: %.3f m; target lost %d; limit violation %.4f rad; fallen %d\n",
      tag.c_str(), approach_s, r.distance_reached, status_distance, r.distance_final, lost,
      h.max_limit_violation(), h.ever_fallen());
  std::printf(
      "[approach %s] distance unit first reached after %.2f s; object moved from (%.2f, %.2f, "
      "%.2f) to (%.2f, %.2f, %.2f), y range %.2f..%.2f m\n",
      tag.c_str(), r.reached_after, r.object_start.x(), r.object_start.y(), r.object_start.z(),
      r.object_end.x(), r.object_end.y(), r.object_end.z(), r.object_min_y, r.object_max_y);
  for (const auto& c : r.yaw_checks)
    std::printf(
        "[approach %s] up to %.1f s of the approach: peak |yaw error| %.2f deg, max |yaw error| "
        "in the last 0.5 s %.2f deg\n",
        tag.c_str(), c.t, c.peak / kDeg, c.late / kDeg);
  EXPECT_FALSE(lost) << tag;
  EXPECT_FALSE(h.ever_fallen()) << tag;
  EXPECT_LT(h.max_limit_violation(), 0.0) << tag;
  return r;
}

TEST(ArmControlSim, ApproachesASteadyObject) {
  const ApproachResult r = Approach(BottleScene(Vector3d(2.6, 0.5, 0.11)), "steady", 14, {14});
  EXPECT_NEAR(r.distance_final, 0.60, 0.03);
  ASSERT_EQ(r.yaw_checks.size(), 1u);
  EXPECT_LT(r.yaw_checks[0].late, 3 * kDeg);
  EXPECT_GT(r.reached_after, 0.0);
}

// The bottle slides left (+y) then right at 0.2 m/s, 2 s each, from 2 s after the approach
// begins, with 4 s between the moves; the controller re-aligns after each move. Its friction is
// low (0.2) so that the scripted velocity slides it instead of tipping it over (a standing
// cylinder of radius 0.035 m with its centre at 0.11 m tips above mu ~ 0.3).
TEST(ArmControlSim, ApproachesAnObjectThatMovesLeftThenRight) {
  sim::SceneSpec scene = BottleScene(Vector3d(3.0, 0.0, 0.11));
  scene.objects[0].friction = 0.2;
  // The approach starts when the search has seen the bottle: straight ahead, at once (~0.1 s).
  const double left_at = 2.1, right_at = 8.1;  // sim time, s
  scene.objects[0].motion.push_back({left_at, 2, Vector3d(0, 0.2, 0)});
  scene.objects[0].motion.push_back({right_at, 2, Vector3d(0, -0.2, 0)});
  // Checks (approach time): just before the move right, and at the end.
  const ApproachResult r = Approach(scene, "moving", 16, {7.9, 16});
  // The bottle starts moving after the approach began, and the first check is before the second
  // move starts.
  ASSERT_LT(r.approach_start, 0.2);
  EXPECT_LT(r.object_start.z() - r.object_end.z(), 0.03);  // still standing
  EXPECT_GT(r.object_max_y - r.object_start.y(), 0.3);     // it really moved left ...
  EXPECT_LT(r.object_end.y() - r.object_max_y, -0.3);      // ... and back right
  ASSERT_EQ(r.yaw_checks.size(), 2u);
  EXPECT_LT(r.yaw_checks[0].late, 3 * kDeg);  // re-aligned after the move left
  EXPECT_LT(r.yaw_checks[1].late, 3 * kDeg);  // re-aligned after the move right
  EXPECT_NEAR(r.distance_final, 0.60, 0.05);
}

}  // namespace
}  // namespace quadsag
