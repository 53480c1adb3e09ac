#pragma once
// Third-person view of a logged run: the robot configuration (ROBOT_STATE) and the objects
// (SIM_TRUTH) are put into an ODE world of sim/world built from the scenario, and drawn through
// the simulator's own render scene (simnode::WorldScene) with libs/render, so the view shows
// exactly the bodies and shapes the simulator had. Without a scenario only the robot is drawn.
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "quadsag/model/description.hpp"
#include "quadsag/render/renderer.hpp"
#include "quadsag/scenario/scenario.hpp"
#include "quadsag/sim/world.hpp"
#include "quadsag/simnode/world_scene.hpp"
#include "quadsag/viz/run_log.hpp"

namespace quadsag::viz {

// A chase camera that follows the trunk's x-y at a fixed oblique offset. The offsets are in a
// reference frame turned by a fixed yaw (MakeVideo takes the direction from the trunk to the
// target at the start of the clip, or the base's heading when there is no target), so the view
// does not swing round when the robot turns. From behind and to the right of the trunk-target
// line, the robot shows left of the centre and the target right of it, neither hiding the other.
struct ChaseCameraOptions {
  int width = 424;
  int height = 240;
  double horizontal_fov = 1.25;                 // rad
  double look_height = 0.35;                    // m, height of the point looked at
  Eigen::Vector3d look_ahead{0.9, 0.0, 0.0};    // look-at point from the trunk (reference frame)
  Eigen::Vector3d eye_offset{-1.5, -2.4, 1.4};  // eye from the look-at point (reference frame)
};

class ThirdPersonView {
 public:
  // `scenario` may be null (robot only). Returns nullptr with *error set on a bad description,
  // scenario or camera.
  static std::unique_ptr<ThirdPersonView> Create(const model::RobotDescription& robot,
                                                 const scenario::Scenario* scenario,
                                                 const ChaseCameraOptions& camera,
                                                 std::string* error);
  ~ThirdPersonView();

  void set_reference_yaw(double yaw) { reference_yaw_ = yaw; }
  // Poses the robot (and the objects, when truth is given) and renders into *bgr (CV_8UC3,
  // camera width x height).
  bool Render(const RobotSample& robot, const TruthSample* truth, cv::Mat* bgr, std::string* error);
  // SIM_TRUTH objects with no body of that name in the scenario (seen so far).
  int unknown_objects() const { return unknown_objects_; }
  const ChaseCameraOptions& camera() const { return options_; }

 private:
  ThirdPersonView() = default;
  ChaseCameraOptions options_;
  std::unique_ptr<sim::World> world_;
  simnode::WorldScene scene_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<render::Images> images_;
  render::CameraModel model_;
  double reference_yaw_ = 0;
  int unknown_objects_ = 0;
  std::vector<std::string> unknown_names_;
};

// Heading (yaw about world z) of a base orientation.
double YawOf(const Eigen::Quaterniond& q_WB);

}  // namespace quadsag::viz
