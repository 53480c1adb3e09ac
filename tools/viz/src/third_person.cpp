#include "quadsag/viz/third_person.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "quadsag/simnode/sim_node.hpp"

namespace quadsag::viz {

double YawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

ThirdPersonView::~ThirdPersonView() = default;

std::unique_ptr<ThirdPersonView> ThirdPersonView::Create(const model::RobotDescription& robot,
                                                         const scenario::Scenario* scenario,
                                                         const ChaseCameraOptions& camera,
                                                         std::string* error) {
  std::unique_ptr<ThirdPersonView> v(new ThirdPersonView());
  v->options_ = camera;
  v->model_ = render::ModelFromHorizontalFov(camera.width, camera.height, camera.horizontal_fov);
  v->model_.far_clip = 200;
  std::string why;
  if (!v->model_.IsValid(&why)) {
    *error = "third-person camera: " + why;
    return nullptr;
  }
  v->world_ = std::make_unique<sim::World>(robot, sim::WorldOptions{});
  // The scene conversion is the simulator's own (SceneFromScenario), so shapes, sizes and colours
  // are what the simulator built.
  const sim::SceneSpec spec = scenario ? simnode::SceneFromScenario(*scenario) : sim::SceneSpec{};
  if (!v->world_->Load(spec, &why)) {
    *error = "scenario: " + why;
    return nullptr;
  }
  v->scene_.Build(*v->world_);
  render::RendererOptions ro;
  ro.max_width = camera.width;
  ro.max_height = camera.height;
  v->renderer_ = render::Renderer::Create(ro, &why);
  if (!v->renderer_) {
    *error = "third-person renderer: " + why;
    return nullptr;
  }
  v->images_ = std::make_unique<render::Images>(v->renderer_->MakeImages());
  return v;
}

bool ThirdPersonView::Render(const RobotSample& robot, const TruthSample* truth, cv::Mat* bgr,
                             std::string* error) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = robot.p_WB;
  X_WB.linear() = robot.quat_WB.toRotationMatrix();
  model::LegJointVector q_legs;
  for (int i = 0; i < 12; ++i) q_legs[i] = robot.leg_q[static_cast<size_t>(i)];
  model::ArmVector q_arm;
  for (int i = 0; i < 7; ++i) q_arm[i] = robot.arm_q[static_cast<size_t>(i)];
  world_->SetRobotConfiguration(X_WB, q_legs, q_arm, robot.gripper_opening);
  if (truth) {
    for (const auto& o : truth->objects) {
      if (o.is_static) continue;  // obstacles never move; the scenario placed them
      Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
      X_WO.translation() = o.p_W;
      X_WO.linear() = o.quat_W.toRotationMatrix();
      if (!world_->SetObjectPose(o.name, X_WO, nullptr) &&
          std::find(unknown_names_.begin(), unknown_names_.end(), o.name) == unknown_names_.end()) {
        unknown_names_.push_back(o.name);
        ++unknown_objects_;
      }
    }
  }
  scene_.Update(*world_);

  const Eigen::Matrix3d R_ref =
      Eigen::AngleAxisd(reference_yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d target =
      Eigen::Vector3d(robot.p_WB.x(), robot.p_WB.y(), options_.look_height) +
      R_ref * options_.look_ahead;
  const Eigen::Vector3d eye = target + R_ref * options_.eye_offset;
  std::string why;
  const auto X_WC = render::LookAt(eye, target, Eigen::Vector3d::UnitZ(), &why);
  if (!X_WC) {
    *error = "third-person camera: " + why;
    return false;
  }
  render::Camera camera;
  camera.model = model_;
  camera.X_WC = *X_WC;
  if (!renderer_->Render(scene_.scene(), camera, images_.get(), &why)) {
    *error = "third-person render: " + why;
    return false;
  }
  const cv::Mat rgb(images_->height(), images_->width(), CV_8UC3,
                    const_cast<uint8_t*>(images_->rgb().data()));
  cv::cvtColor(rgb, *bgr, cv::COLOR_RGB2BGR);
  return true;
}

}  // namespace quadsag::viz
