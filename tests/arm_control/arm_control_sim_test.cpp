// The arm controller closing the loop in the ODE simulator (in-process, 1 kHz lockstep by
// construction). The detector is replaced by a GROUND-TRUTH STAND-IN: the target's centre from
// SIM_TRUTH projected through the camera pose with the 424x240 intrinsics of camera.yaml, at
// 30 Hz. The legs hold a stand by joint PD plus the static weight share (as sim/world's
// HoldLegs) because the trunk controller (libs/locomotion) is not available yet; experiments
// that need the base to walk or turn are reported as skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "quadsag/arm_control/arm_controller.hpp"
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

class SimHarness {
 public:
  explicit SimHarness(const sim::SceneSpec& scene) {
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
    target_ = scene.target_name;
  }

  // One 1 ms tick: state -> legs stand, (30 Hz) ground-truth detection, controller -> step.
  const arm_control::ArmControllerOutput& Tick(sag_command_t sag) {
    world_->GetRobotState(&state_);
    world_->SetLegCommand(HoldLegs());
    if (!target_.empty() &&
        (last_detection_us_ < 0 || state_.utime - last_detection_us_ >= 33333)) {
      UpdateDetection();
      last_detection_us_ = state_.utime;
    }
    sag.utime = state_.utime;
    sag.sequence = 1;
    const auto& out =
        controller_->Step(state_, target_.empty() ? nullptr : &detection_, sag, state_.utime);
    world_->SetArmCommand(out.arm);
    world_->Step();
    CheckLimits();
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

  model::ArmVector q() const {
    model::ArmVector q;
    for (int i = 0; i < 7; ++i) q[i] = state_.arm_q[i];
    return q;
  }

  sim::World& world() { return *world_; }
  ArmController& controller() { return *controller_; }
  const robot_state_t& state() const { return state_; }
  double max_limit_violation() const { return max_limit_violation_; }

 private:
  leg_command_t HoldLegs() const {
    leg_command_t cmd{};
    cmd.utime = state_.utime;
    const model::LegJointVector home = world_->model().home_leg_q();
    const double weight = world_->model().total_mass() * 9.81 / 4.0;
    for (int leg = 0; leg < 4; ++leg) {
      const auto& lm = world_->model().leg(static_cast<model::LegId>(leg));
      const Vector3d q(state_.leg_q[3 * leg], state_.leg_q[3 * leg + 1], state_.leg_q[3 * leg + 2]);
      const Vector3d tau = -lm.FootJacobian(q).transpose() * Vector3d(0, 0, weight);
      for (int j = 0; j < 3; ++j) {
        const int i = 3 * leg + j;
        cmd.q_des[i] = home[i];
        cmd.kp[i] = 400;
        cmd.kd[i] = 26;
        cmd.tau_ff[i] = tau[j];
      }
    }
    return cmd;
  }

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

  model::RobotDescription desc_;
  std::unique_ptr<sim::World> world_;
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

// The search motions in order, no object: home, wrist circle to the left limit, look back left,
// wrist circle to the right limit, look back right, home with the pi base rotation commanded.
TEST(ArmControlSim, SearchMotionsRunInOrderWithinLimits) {
  sim::SceneSpec scene;
  scene.name = "arm_control_search";
  scene.X_WB = Isometry3d(Eigen::Translation3d(0, 0, kStandHeight));
  SimHarness h(scene);
  struct Phase {
    const char* name;
    int32_t arm_units, base_units;
    int8_t side;
    double max_seconds;
  };
  // The wrist circles with the camera kept level and looking outwards (Height and Roll Arm EE).
  const int32_t kCircle = int32_t{Cmd::ARM_WRIST_CIRCLE} | Cmd::ARM_EE_HEIGHT_ROLL;
  const Phase phases[] = {
      {"home", Cmd::ARM_HOME_POSTURE, 0, 0, 3},
      {"circle left", kCircle, 0, +1, 8},
      {"look back left", Cmd::ARM_EE_LOOK_BACK, 0, +1, 6},
      {"circle right", kCircle, 0, -1, 14},
      {"look back right", Cmd::ARM_EE_LOOK_BACK, 0, -1, 6},
      {"home + rotate pi", Cmd::ARM_HOME_POSTURE, Cmd::BASE_ROTATE_YAW_PI, 0, 3},
  };
  Series wrist{"wrist", cv::Scalar(200, 0, 0), {}}, ee{"end-effector", cv::Scalar(0, 150, 0), {}},
      base{"arm base", cv::Scalar(0, 0, 200), {}};
  base.points.emplace_back(0.40, 0.0);
  base.points.emplace_back(0.41, 0.0);
  double min_clearance = 1e9;
  double t = 0;
  for (const Phase& p : phases) {
    sag_command_t sag{};
    sag.arm_units = p.arm_units;
    sag.base_units = p.base_units;
    sag.side = p.side;
    bool done = false;
    double yaw_rate = 0;
    int k = 0;
    for (; k < static_cast<int>(p.max_seconds * 1000) && !done; ++k) {
      const auto& out = h.Tick(sag);
      const auto& s = out.status;
      if (p.arm_units == kCircle)
        done = p.side > 0 ? s.at_left_limit : s.at_right_limit;
      else
        done = (s.reached & p.arm_units) != 0 && k > 200;
      yaw_rate = out.base.w_B[2];
      // Clearance of wrist and EE from the trunk box (x +-0.5, y +-0.25, z +-0.1 in B).
      for (const double* pt : {s.p_B_wrist, s.p_B_ee}) {
        const double dx = std::max(std::abs(pt[0]) - 0.5, 0.0);
        const double dy = std::max(std::abs(pt[1]) - 0.25, 0.0);
        const double dz = std::max(std::abs(pt[2]) - 0.1, 0.0);
        min_clearance = std::min(min_clearance, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
      if (k % 20 == 0) {
        wrist.points.emplace_back(s.p_B_wrist[0], s.p_B_wrist[1]);
        ee.points.emplace_back(s.p_B_ee[0], s.p_B_ee[1]);
      }
    }
    t += k * 1e-3;
    std::printf("[search] %-16s %s after %.2f s (t = %.2f s)\n", p.name, done ? "done" : "NOT DONE",
                k * 1e-3, t);
    if (p.base_units == 0) {
      EXPECT_TRUE(done) << p.name;
    } else {
      // Without the trunk controller the base cannot turn; the command must ask for it.
      EXPECT_GT(yaw_rate, 0.1) << p.name;
    }
  }
  SavePlot(PlotDir() + "/search_positions_top_view.png",
           "Search: wrist, end-effector and arm base in B (top view)", "x_B [m]", "y_B [m]",
           {wrist, ee, base}, true);
  std::printf("[search] min clearance to the trunk %.3f m, max joint-limit violation %.4f rad\n",
              min_clearance, h.max_limit_violation());
  EXPECT_GT(min_clearance, 0.05);
  EXPECT_LT(h.max_limit_violation(), 0.0);
  EXPECT_FALSE(h.Fallen());
}

TEST(ArmControlSim, TrottingAlignmentAndApproachNeedTheTrunkController) {
  GTEST_SKIP() << "pending: libs/locomotion TrunkController::Step is not available yet "
                  "(servoing while trotting, base pi rotation, alignment inside/outside the "
                  "wrist limits, approach to a steady and a moving bottle)";
}

}  // namespace
}  // namespace quadsag
