#include "quadsag/model/description.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

namespace quadsag::model {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
}

bool Fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

bool IsUnit(const Eigen::Vector3d& v) {
  return std::abs(v.norm() - 1.0) < 1e-6;
}

// Errors found across a file: same format as quadsag::config ("file: key: what (line N)").
class FileChecker {
 public:
  FileChecker(const YAML::Node& root, std::string file) : root_(root), file_(std::move(file)) {}

  // `keys` is a path such as {"joints", "2", "parent"}; numeric parts index sequences.
  bool Fail(const std::vector<std::string>& keys, const std::string& what,
            std::string* error) const {
    std::string path;
    YAML::Node node = root_;
    for (const auto& k : keys) {
      const bool is_index = !k.empty() && std::isdigit(static_cast<unsigned char>(k[0]));
      path += is_index ? "[" + k + "]" : (path.empty() ? k : "." + k);
      if (node.IsDefined()) node = is_index ? node[std::stoul(k)] : node[k];
    }
    std::string msg = file_ + ": " + path + ": " + what;
    if (node.IsDefined() && node.Mark().line >= 0)
      msg += " (line " + std::to_string(node.Mark().line + 1) + ")";
    if (error) *error = msg;
    return false;
  }

 private:
  YAML::Node root_;
  std::string file_;
};

const LinkDescription* FindLink(const std::vector<LinkDescription>& links,
                                const std::string& name) {
  for (const auto& l : links)
    if (l.name == name) return &l;
  return nullptr;
}

std::string LinkNames(const std::vector<LinkDescription>& links) {
  std::string s;
  for (const auto& l : links) s += (s.empty() ? "" : ", ") + l.name;
  return s;
}

bool CheckArmChain(const YAML::Node& root, const std::string& file, const ArmDescription& arm,
                   std::string* error) {
  const FileChecker check(root, file);
  if (arm.joints.size() != kArmDof)
    return check.Fail({"joints"},
                      "expected " + std::to_string(kArmDof) + " joints (a 7-DoF arm), got " +
                          std::to_string(arm.joints.size()),
                      error);
  std::set<std::string> names;
  for (std::size_t i = 0; i < arm.links.size(); ++i)
    if (!names.insert(arm.links[i].name).second)
      return check.Fail({"links", std::to_string(i), "name"},
                        "duplicate link name '" + arm.links[i].name + "'", error);
  if (!FindLink(arm.links, arm.base_link))
    return check.Fail({"base_link"},
                      "no link named '" + arm.base_link + "' (links: " + LinkNames(arm.links) + ")",
                      error);
  for (int i = 0; i < kArmDof; ++i) {
    const auto& j = arm.joints[i];
    const std::string idx = std::to_string(i);
    for (const char* key : {"parent", "child"}) {
      const std::string& link = key[0] == 'p' ? j.parent : j.child;
      if (!FindLink(arm.links, link))
        return check.Fail({"joints", idx, key},
                          "no link named '" + link + "' (links: " + LinkNames(arm.links) + ")",
                          error);
    }
    const std::string& expected_parent = i == 0 ? arm.base_link : arm.joints[i - 1].child;
    if (j.parent != expected_parent)
      return check.Fail(
          {"joints", idx, "parent"},
          "'" + j.parent + "' breaks the serial chain: expected '" + expected_parent + "'", error);
  }
  if (arm.links.size() != kArmDof + 1)
    return check.Fail({"links"},
                      "expected " + std::to_string(kArmDof + 1) +
                          " links (the base link and one child per joint), got " +
                          std::to_string(arm.links.size()),
                      error);
  const std::string& tip = arm.joints.back().child;
  if (arm.end_effector.parent != tip)
    return check.Fail(
        {"end_effector", "parent"},
        "must be the last link of the chain '" + tip + "', got '" + arm.end_effector.parent + "'",
        error);
  for (int i = 0; i < kArmDof; ++i) {
    const auto& lim = arm.joints[i].limit;
    if (lim && (arm.home_q(i) < lim->lower || arm.home_q(i) > lim->upper))
      return check.Fail({"home_q", std::to_string(i)},
                        Num(arm.home_q(i)) + " is outside " + arm.joints[i].name + "'s limits [" +
                            Num(lim->lower) + ", " + Num(lim->upper) + "]",
                        error);
  }
  return true;
}

template <class T>
bool LoadPart(const std::string& file, T* out, YAML::Node* node, std::string* error) {
  if (!config::ParseYamlFile(file, node, error)) return false;
  return config::LoadYamlNode(*node, file, out, error);
}

}  // namespace

Eigen::Isometry3d PoseDescription::ToIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

Eigen::Matrix3d InertiaDescription::ToMatrix() const {
  Eigen::Matrix3d I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return I;
}

bool InertialDescription::IsValid(std::string* error) const {
  if (!(mass > 0)) return Fail(error, "mass must be positive, got " + Num(mass));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia.ToMatrix());
  const Eigen::Vector3d m = eig.eigenvalues();  // ascending
  if (!(m(0) > 0))
    return Fail(error, "inertia is not positive definite (principal moments " + Vec(m) + ")");
  if (m(2) > m(0) + m(1) + 1e-9)
    return Fail(error, "inertia is not physically realisable: principal moment " + Num(m(2)) +
                           " exceeds the sum of the other two (" + Vec(m) + ")");
  return true;
}

bool ShapeDescription::IsValid(std::string* error) const {
  const bool box = type == "box", sphere = type == "sphere";
  const bool wants_size = box, wants_radius = !box, wants_length = !box && !sphere;
  if (wants_size != size.has_value())
    return Fail(error, wants_size ? "a box needs size [x, y, z]"
                                  : "a " + type + " takes no size (use radius/length)");
  if (wants_radius != radius.has_value())
    return Fail(error, wants_radius ? "a " + type + " needs a radius" : "a box takes no radius");
  if (wants_length != length.has_value())
    return Fail(error,
                wants_length ? "a " + type + " needs a length" : "a " + type + " takes no length");
  if (size && !(size->minCoeff() > 0))
    return Fail(error, "size must be positive, got " + Vec(*size));
  if (radius && !(*radius > 0)) return Fail(error, "radius must be positive, got " + Num(*radius));
  if (length && !(*length > 0)) return Fail(error, "length must be positive, got " + Num(*length));
  return true;
}

bool LinkDescription::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "link name is empty");
  if (shapes.empty())
    return Fail(error, "link '" + name + "' has no shapes (the simulator needs at least one)");
  return true;
}

bool JointLimitDescription::IsValid(std::string* error) const {
  if (!(lower < upper))
    return Fail(error, "lower limit " + Num(lower) + " is not below upper limit " + Num(upper));
  return true;
}

bool ArmJointDescription::IsValid(std::string* error) const {
  if (!IsUnit(axis))
    return Fail(error,
                "axis " + Vec(axis) + " is not a unit vector (norm " + Num(axis.norm()) + ")");
  return true;
}

bool LegDescription::IsValid(std::string* error) const {
  auto along = [](const Eigen::Vector3d& v, const Eigen::Vector3d& u) {
    return (v - u).norm() < 1e-9 || (v + u).norm() < 1e-9;
  };
  if (!along(haa_axis, Eigen::Vector3d::UnitX()))
    return Fail(error, "haa_axis must be [1, 0, 0] or [-1, 0, 0], got " + Vec(haa_axis));
  if (!along(hfe_axis, Eigen::Vector3d::UnitY()))
    return Fail(error, "hfe_axis must be [0, 1, 0] or [0, -1, 0], got " + Vec(hfe_axis));
  if (!along(kfe_axis, Eigen::Vector3d::UnitY()))
    return Fail(error, "kfe_axis must be [0, 1, 0] or [0, -1, 0], got " + Vec(kfe_axis));
  const JointLimitDescription* lims[3] = {&haa_limit, &hfe_limit, &kfe_limit};
  const char* joint_names[3] = {"HAA", "HFE", "KFE"};
  for (int i = 0; i < 3; ++i)
    if (home_q(i) < lims[i]->lower || home_q(i) > lims[i]->upper)
      return Fail(error, std::string("home_q ") + joint_names[i] + " " + Num(home_q(i)) +
                             " is outside its limits [" + Num(lims[i]->lower) + ", " +
                             Num(lims[i]->upper) + "]");
  // The knee must not be able to straighten: the analytic IK picks the knee side from the sign.
  if (kfe_limit.lower < 0 && kfe_limit.upper > 0)
    return Fail(error, "kfe_limit must not contain 0 (the knee side has to be unambiguous)");
  return true;
}

bool LegsDescription::IsValid(std::string* error) const {
  static const char* kNames[4] = {"lf", "rf", "lh", "rh"};
  if (legs.size() != 4)
    return Fail(error, "expected 4 legs (lf, rf, lh, rh), got " + std::to_string(legs.size()));
  for (int i = 0; i < 4; ++i)
    if (legs[i].name != kNames[i])
      return Fail(error, "legs[" + std::to_string(i) + "] must be '" + kNames[i] + "', got '" +
                             legs[i].name + "'");
  return true;
}

bool GripperDescription::Range::IsValid(std::string* error) const {
  if (!(min <= max)) return Fail(error, "min " + Num(min) + " is above max " + Num(max));
  return true;
}

bool GripperDescription::IsValid(std::string* error) const {
  if (!IsUnit(opening_axis))
    return Fail(error, "opening_axis " + Vec(opening_axis) + " is not a unit vector");
  if (2 * finger_mass >= inertial.mass)
    return Fail(error, "two fingers of " + Num(finger_mass) + " kg outweigh the whole gripper (" +
                           Num(inertial.mass) + " kg)");
  return true;
}

bool CameraIntrinsics::IsValid(std::string* error) const {
  if (cx < 0 || cx > width || cy < 0 || cy > height)
    return Fail(error, "principal point (" + Num(cx) + ", " + Num(cy) + ") is outside the " +
                           std::to_string(width) + "x" + std::to_string(height) + " image");
  return true;
}

bool CameraDescription::DepthRange::IsValid(std::string* error) const {
  if (!(0 < min && min < max))
    return Fail(error, "need 0 < min < max, got min " + Num(min) + ", max " + Num(max));
  return true;
}

bool CameraDescription::IsValid(std::string* error) const {
  if (modes.empty()) return Fail(error, "modes is empty");
  if (!FindMode(default_mode.width, default_mode.height))
    return Fail(error, "default_mode " + std::to_string(default_mode.width) + "x" +
                           std::to_string(default_mode.height) + " is not one of the modes");
  if (fps.empty()) return Fail(error, "fps is empty");
  return true;
}

const CameraIntrinsics* CameraDescription::FindMode(int width, int height) const {
  for (const auto& m : modes)
    if (m.width == width && m.height == height) return &m;
  return nullptr;
}

bool LoadArmDescriptionString(const std::string& text, const std::string& name, ArmDescription* arm,
                              std::string* error) {
  YAML::Node node;
  if (!config::ParseYamlString(text, name, &node, error)) return false;
  if (!config::LoadYamlNode(node, name, arm, error)) return false;
  return CheckArmChain(node, name, *arm, error);
}

bool LoadArmDescription(const std::string& path, ArmDescription* arm, std::string* error) {
  YAML::Node node;
  if (!LoadPart(path, arm, &node, error)) return false;
  return CheckArmChain(node, path, *arm, error);
}

bool LoadLegsDescription(const std::string& path, LegsDescription* legs, std::string* error) {
  YAML::Node node;
  return LoadPart(path, legs, &node, error);
}

bool LoadRobotDescription(const std::string& path, RobotDescription* desc, std::string* error) {
  RobotFileDescription file;
  if (!config::LoadYamlFile(path, &file, error)) return false;
  desc->name = file.name;
  desc->source_path = path;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto resolve = [&](const std::string& part) {
    const std::filesystem::path p(part);
    return (p.is_absolute() ? p : dir / p).string();
  };
  YAML::Node node;
  if (!LoadPart(resolve(file.parts.trunk), &desc->trunk, &node, error)) return false;
  if (!LoadLegsDescription(resolve(file.parts.legs), &desc->legs, error)) return false;
  if (!LoadArmDescription(resolve(file.parts.arm), &desc->arm, error)) return false;
  if (!LoadPart(resolve(file.parts.gripper), &desc->gripper, &node, error)) return false;
  if (!LoadPart(resolve(file.parts.camera), &desc->camera, &node, error)) return false;
  return true;
}

}  // namespace quadsag::model
