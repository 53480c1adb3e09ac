// The near search posture (ARM_LOOK_NEAR, issue 16 item 6) in rendered scenes: objects 0.8-1.2 m
// from the base centre are below the home posture's view (the camera looks 40 deg down and the
// gripper fills the image's bottom rows), and the near posture must show them to the real colour
// detector. Frames are rendered from the simulator's own scene (simnode::WorldScene, the
// renderer the wrist camera uses) and go through the detector pipeline with
// configs/perception/detector.yaml; the arm is driven by the real arm controller in the ODE world.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "hold_legs.hpp"
#include "quadsag/arm_control/arm_controller.hpp"
#include "quadsag/perception/pipeline.hpp"
#include "quadsag/render/renderer.hpp"
#include "quadsag/sim/world.hpp"
#include "quadsag/simnode/world_scene.hpp"

namespace quadsag {
namespace {

using Cmd = sag_command_t;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kStandHeight = 0.596;

std::string OutDir() {
  const std::string dir = QUADSAG_BINARY_DIR "/tests/arm_control/plots";
  std::filesystem::create_directories(dir);
  return dir;
}

sim::ObjectSpec Ball(const std::string& name, double distance, double bearing) {
  sim::ObjectSpec o;
  o.name = name;
  o.class_name = "ball";
  o.shape = sim::ShapeType::kSphere;
  o.size = Vector3d(0.03, 0, 0);  // the benchmark's smallest ball
  o.mass = 0.1;
  o.color = {40, 180, 60};
  o.X_WO = Isometry3d(
      Eigen::Translation3d(distance * std::cos(bearing), distance * std::sin(bearing), 0.03));
  return o;
}

// The world, the wrist camera's renderer and the detector, as the simulator and the detector
// process have them.
class NearScene {
 public:
  explicit NearScene(const std::vector<sim::ObjectSpec>& objects) {
    std::string error;
    EXPECT_TRUE(
        model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc_, &error))
        << error;
    EXPECT_TRUE(arm_control::LoadArmControlConfig(
        QUADSAG_SOURCE_DIR "/configs/controllers/arm_controller.yaml", &config_, &error))
        << error;
    sim::SceneSpec scene;
    scene.name = "near_search";
    scene.X_WB = Isometry3d(Eigen::Translation3d(0, 0, kStandHeight));
    scene.objects = objects;
    world_ = std::make_unique<sim::World>(desc_, sim::WorldOptions{});
    EXPECT_TRUE(world_->Load(scene, &error)) << error;
    world_scene_.Build(*world_);
    renderer_ = render::Renderer::Create(render::RendererOptions{}, &error);
    EXPECT_NE(renderer_, nullptr) << error;
    const model::CameraIntrinsics* mode = desc_.camera.FindMode(424, 240);
    EXPECT_NE(mode, nullptr);
    camera_.model.width = mode->width;
    camera_.model.height = mode->height;
    camera_.model.fx = mode->fx;
    camera_.model.fy = mode->fy;
    camera_.model.cx = mode->cx;
    camera_.model.cy = mode->cy;
    camera_.model.depth_min = desc_.camera.depth_range.min;
    camera_.model.depth_max = desc_.camera.depth_range.max;
    perception::DetectorConfig detector;
    EXPECT_TRUE(perception::LoadDetectorConfig(
        QUADSAG_SOURCE_DIR "/configs/perception/detector.yaml", &detector, &error))
        << error;
    pipeline_ = perception::DetectionPipeline::Create(detector, &error);
    EXPECT_NE(pipeline_, nullptr) << error;
    pipeline_->SetTargetClass("ball");
    controller_ = std::make_unique<arm_control::ArmController>(world_->model().arm(), config_);
  }

  // Puts the arm at q (no dynamics) for a still view.
  void Pose(const model::ArmVector& q) {
    world_->SetRobotConfiguration(Isometry3d(Eigen::Translation3d(0, 0, kStandHeight)),
                                  world_->model().home_leg_q(), q, 0.085);
  }

  // Renders the wrist camera now and runs the detector on it.
  const perception::FrameResult& See(const std::string& png = "") {
    std::string error;
    world_scene_.Update(*world_);
    camera_.X_WC = world_->X_WC();
    EXPECT_TRUE(renderer_->Render(world_scene_.scene(), camera_, &images_, &error)) << error;
    depth_bytes_.resize(2 * images_.pixel_count());
    images_.CopyDepthBytesLittleEndian(depth_bytes_.data());
    const perception::PinholeIntrinsics k{camera_.model.width, camera_.model.height,
                                          camera_.model.fx,    camera_.model.fy,
                                          camera_.model.cx,    camera_.model.cy};
    perception::FrameInput in;
    in.color = {images_.rgb().data(), images_.width(), images_.height(),
                perception::ColorEncoding::kRgb8};
    in.color_intrinsics = k;
    in.depth = {depth_bytes_.data(), images_.width(), images_.height()};
    in.depth_intrinsics = k;
    in.depth_min = camera_.model.depth_min;
    in.depth_max = camera_.model.depth_max;
    in.p_WC = camera_.X_WC.translation();
    in.quat_WC = Eigen::Quaterniond(camera_.X_WC.linear());
    const Isometry3d X_BC = world_->X_BC();
    in.has_base_pose = true;
    in.p_BC = X_BC.translation();
    in.quat_BC = Eigen::Quaterniond(X_BC.linear());
    EXPECT_TRUE(pipeline_->Process(in, &result_, &error)) << error;
    if (!png.empty()) {
      cv::Mat rgb(images_.height(), images_.width(), CV_8UC3,
                  const_cast<uint8_t*>(images_.rgb().data()));
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      cv::imwrite(OutDir() + "/" + png, bgr);
    }
    return result_;
  }

  // One 1 ms tick of the arm controller on `units` with the legs held in their stance.
  void Tick(int32_t arm_units) {
    world_->GetRobotState(&state_);
    sag_command_t sag{};
    sag.utime = state_.utime;
    sag.sequence = 1;
    sag.arm_units = arm_units;
    reached_ = controller_->Step(state_, nullptr, sag, state_.utime).status.reached;
    world_->SetLegCommand(HoldLegs());
    world_->SetArmCommand(controller_->output().arm);
    world_->Step();
  }

  int32_t reached() const { return reached_; }
  double time() const { return world_->time_us() * 1e-6; }
  const arm_control::ArmControlConfig& config() const { return config_; }
  sim::World& world() { return *world_; }

 private:
  leg_command_t HoldLegs() const { return testing::HoldLegs(*world_, state_); }

  model::RobotDescription desc_;
  arm_control::ArmControlConfig config_;
  std::unique_ptr<sim::World> world_;
  simnode::WorldScene world_scene_;
  std::unique_ptr<render::Renderer> renderer_;
  render::Images images_{640, 480};
  render::Camera camera_;
  std::vector<uint8_t> depth_bytes_;
  std::unique_ptr<perception::DetectionPipeline> pipeline_;
  perception::FrameResult result_;
  std::unique_ptr<arm_control::ArmController> controller_;
  robot_state_t state_{};
  int32_t reached_ = 0;
};

// Coverage of the benchmark's near band (0.8-1.2 m from the base centre, bearing within
// +-0.6 rad; here to +-0.45 rad where the view is complete) by a 3 cm ball on the ground, one at a
// time: the home posture sees none of them, the near posture every one, each located by the
// detector within 4 cm.
TEST(NearSearch, TheNearPostureSeesTheGroundThatHomeDoesNot) {
  const std::vector<double> distances = {0.8, 0.9, 1.0, 1.1, 1.2};
  const std::vector<double> bearings = {-0.45, -0.3, -0.15, 0.0, 0.15, 0.3, 0.45};
  int home_seen = 0, near_seen = 0, cells = 0;
  double worst_error = 0;
  std::printf(
      "[near] detected from home / near posture (ball, 3 cm), world error of the near one\n");
  for (double d : distances) {
    std::printf("[near] %.1f m:", d);
    for (double b : bearings) {
      NearScene scene({Ball("ball", d, b)});
      ++cells;
      scene.Pose(scene.config().home_q);
      const bool home = scene.See().track.seen;
      scene.Pose(scene.config().near_q);
      const perception::FrameResult& r = scene.See();
      home_seen += home ? 1 : 0;
      near_seen += r.track.seen ? 1 : 0;
      double error = -1;
      if (r.track.seen && r.target_3d_valid) {
        sim_truth_t truth;
        scene.world().GetTruth(&truth);
        const Vector3d p(truth.objects[0].p_W[0], truth.objects[0].p_W[1], truth.objects[0].p_W[2]);
        error = (r.p_W_target - p).norm();
        worst_error = std::max(worst_error, error);
      } else {
        worst_error = 1e9;
      }
      std::printf("  %+.2f:%c%c %.3f", b, home ? 'H' : '-', r.track.seen ? 'N' : '-', error);
    }
    std::printf("\n");
  }
  std::printf("[near] home %d/%d, near %d/%d, worst world error %.3f m\n", home_seen, cells,
              near_seen, cells, worst_error);
  EXPECT_EQ(home_seen, 0);
  EXPECT_EQ(near_seen, cells);
  EXPECT_LT(worst_error, 0.04);
}

// The arm controller drives the arm from home to the near posture in the ODE world: a ball 1.0 m
// ahead and 0.3 rad to the left is not seen from home, is seen within the first second of
// ARM_LOOK_NEAR and stays seen until the posture is reached, at its true range from the base.
TEST(NearSearch, ABallOneMetreAheadIsFoundWhenTheArmLooksNear) {
  NearScene scene({Ball("ball", 1.0, 0.3)});
  // Home first, as the search does.
  double t_home = -1;
  for (int k = 0; k < 3000 && t_home < 0; ++k) {
    scene.Tick(Cmd::ARM_HOME_POSTURE);
    if ((scene.reached() & Cmd::ARM_HOME_POSTURE) && k > 100) t_home = scene.time();
  }
  ASSERT_GT(t_home, 0) << "home posture not reached";
  EXPECT_FALSE(scene.See("near_search_home.png").track.seen);
  // Then the near posture: frames at 15 Hz as the camera turns down.
  double t_seen = -1, t_reached = -1, range = -1;
  int frames_after_seen = 0, seen_after_seen = 0;
  for (int k = 0; k < 4000 && t_reached < 0; ++k) {
    scene.Tick(Cmd::ARM_LOOK_NEAR);
    if ((scene.reached() & Cmd::ARM_LOOK_NEAR) && k > 100) t_reached = scene.time();
    if (k % 67 != 0) continue;
    const bool seen = scene.See().track.seen;
    if (seen && t_seen < 0) t_seen = scene.time();
    if (t_seen >= 0) {
      ++frames_after_seen;
      seen_after_seen += seen ? 1 : 0;
    }
  }
  const perception::FrameResult& last = scene.See("near_search_near.png");
  if (last.track.seen) range = last.track.range;
  std::printf(
      "[near] home reached at %.2f s; near posture: ball first seen %.2f s after the start, "
      "posture reached after %.2f s, seen in %d of %d frames since, range %.3f m\n",
      t_home, t_seen - t_home, t_reached - t_home, seen_after_seen, frames_after_seen, range);
  ASSERT_GT(t_seen, 0) << "never seen from the near posture";
  EXPECT_LT(t_seen - t_home, 1.0);
  ASSERT_GT(t_reached, 0) << "near posture not reached";
  EXPECT_LT(t_reached - t_home, 3.0);
  EXPECT_EQ(seen_after_seen, frames_after_seen);
  ASSERT_TRUE(last.track.seen);
  // The ball's centre is 1.0 m from the base centre; the detector's point is the centre too.
  EXPECT_NEAR(range, 1.0, 0.04);
}

}  // namespace
}  // namespace quadsag
