#include "quadsag/grasping/params.hpp"

#include <cmath>
#include <filesystem>

#include "quadsag/grasping/types.hpp"

namespace quadsag::grasping {
namespace {

bool Fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

}  // namespace

Eigen::Matrix3d RotationEndEffectorGripper() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitZ();  // G x (approach) = EE z
  r.col(1) = Eigen::Vector3d::UnitX();  // G y (closing) = EE x
  r.col(2) = Eigen::Vector3d::UnitY();  // G z = EE y
  return r;
}

Eigen::Isometry3d EndEffectorPose(const Grasp& grasp, const Eigen::Vector3d& p_EE_Tcp) {
  const Eigen::Matrix3d R_W_EE =
      grasp.quat_WG.toRotationMatrix() * RotationEndEffectorGripper().transpose();
  Eigen::Isometry3d X_W_EE = Eigen::Isometry3d::Identity();
  X_W_EE.linear() = R_W_EE;
  X_W_EE.translation() = grasp.p_W_tcp - R_W_EE * p_EE_Tcp;
  return X_W_EE;
}

bool HandGeometry::FromGripper(const model::GripperDescription& g, HandGeometry* hand,
                               std::string* error) {
  if ((g.opening_axis - Eigen::Vector3d::UnitX()).norm() > 1e-6)
    return Fail(error,
                "gripper opening_axis must be [1, 0, 0] (EE x); the generator's G y is EE x");
  const Eigen::Vector3d& tcp = g.tool_centre_offset;
  if (std::abs(tcp.x()) > 1e-6 || std::abs(tcp.y()) > 1e-6 || tcp.z() <= 0)
    return Fail(error, "gripper tool_centre_offset must lie on +EE z");
  HandGeometry h;
  h.stroke = g.stroke;
  h.finger_x_min = g.finger.base_z - tcp.z();
  h.finger_x_max = g.finger.base_z + g.finger.length - tcp.z();
  h.finger_thickness = g.finger.depth;
  h.finger_half_width = 0.5 * g.finger.width;
  h.pad_x_min = -0.5 * g.finger_pad.length;
  h.pad_x_max = 0.5 * g.finger_pad.length;
  h.palm_x_min = -tcp.z();
  h.palm_x_max = g.finger.base_z - tcp.z();
  h.palm_half_y = 0.5 * g.palm.size.x();  // EE x = G y
  h.palm_half_z = 0.5 * g.palm.size.y();  // EE y = G z
  h.p_EE_tcp = tcp;
  if (!h.IsValid(error)) return false;
  *hand = h;
  return true;
}

bool HandGeometry::IsValid(std::string* error) const {
  if (!(stroke > 0)) return Fail(error, "hand stroke must be positive");
  if (!(finger_x_min < finger_x_max)) return Fail(error, "finger base must be behind its tip");
  if (!(finger_x_max > 0)) return Fail(error, "the fingertips must reach past the tool centre");
  if (!(finger_thickness > 0 && finger_half_width > 0))
    return Fail(error, "finger depth and width must be positive");
  if (!(pad_x_min < pad_x_max)) return Fail(error, "finger pad length must be positive");
  if (!(palm_x_min < palm_x_max && palm_x_max <= finger_x_min + 1e-9))
    return Fail(error, "the palm must lie behind the finger bases");
  if (!(palm_half_y > 0 && palm_half_z > 0)) return Fail(error, "palm size must be positive");
  return true;
}

bool ShapeKindFromString(const std::string& name, ShapeKind* kind) {
  if (name == "sphere")
    *kind = ShapeKind::kSphere;
  else if (name == "cylinder")
    *kind = ShapeKind::kCylinder;
  else if (name == "box")
    *kind = ShapeKind::kBox;
  else
    return false;
  return true;
}

bool GraspParams::IsValid(std::string* error) const {
  for (const auto& [cls, shape] : shapes.class_shapes) {
    ShapeKind k;
    if (!ShapeKindFromString(shape, &k))
      return Fail(error, "shapes.class_shapes." + cls + ": '" + shape +
                             "' is not one of sphere, cylinder, box");
  }
  if (shapes.min_size >= shapes.max_size)
    return Fail(error, "shapes.min_size must be below shapes.max_size");
  if (!(candidates.slide_min <= candidates.slide_max))
    return Fail(error, "candidates.slide_min must not exceed slide_max");
  const double slides = (candidates.slide_max - candidates.slide_min) / candidates.slide_step + 1.0;
  if (slides > 256) return Fail(error, "candidates: more than 256 slide steps");
  if (candidates.normal_rotations == 0 && candidates.face_approaches == 0)
    return Fail(error, "candidates: normal_rotations and face_approaches are both 0");
  if (normals.frame_radius < normals.radius * 0.5)
    return Fail(error, "normals.frame_radius is much smaller than normals.radius");
  if (!std::isfinite(p_W_robot.x()) || !std::isfinite(p_W_robot.y()) ||
      !std::isfinite(p_W_robot.z()))
    return Fail(error, "p_W_robot is not finite");
  if (max_grasps_override < 0 || max_grasps_override > 1000)
    return Fail(error, "max_grasps_override is outside 0..1000");
  return true;
}

bool GraspGeneratorConfig::IsValid(std::string* error) const {
  if (robot_description.empty()) return Fail(error, "robot_description is empty");
  return params.IsValid(error);
}

bool LoadGraspGeneratorConfig(const std::string& path, GraspGeneratorConfig* config,
                              HandGeometry* hand, std::string* error) {
  if (!config::LoadYamlFile(path, config, error)) return false;
  std::filesystem::path robot = config->robot_description;
  if (robot.is_relative()) robot = std::filesystem::path(path).parent_path() / robot;
  config->robot_description = robot.lexically_normal().string();
  model::RobotDescription desc;
  std::string why;
  if (!model::LoadRobotDescription(config->robot_description, &desc, &why))
    return Fail(error, path + ": robot_description: " + why);
  if (!HandGeometry::FromGripper(desc.gripper, hand, &why))
    return Fail(error, path + ": robot_description: " + why);
  return true;
}

}  // namespace quadsag::grasping
