#include "quadsag/render/scene.hpp"

#include <cmath>
#include <limits>

#include "errors.hpp"

namespace quadsag::render {

using internal::Fail;
using internal::Num;

namespace {

bool PositiveFinite(double value) {
  return std::isfinite(value) && value > 0.0;
}

}  // namespace

Shape Shape::Sphere(double radius) {
  Shape shape;
  shape.type = ShapeType::kSphere;
  shape.radius = radius;
  return shape;
}

Shape Shape::Box(const Eigen::Vector3d& half_sizes) {
  Shape shape;
  shape.type = ShapeType::kBox;
  shape.half_sizes = half_sizes;
  return shape;
}

Shape Shape::Cylinder(double radius, double length) {
  Shape shape;
  shape.type = ShapeType::kCylinder;
  shape.radius = radius;
  shape.length = length;
  return shape;
}

Shape Shape::Capsule(double radius, double length) {
  Shape shape;
  shape.type = ShapeType::kCapsule;
  shape.radius = radius;
  shape.length = length;
  return shape;
}

Shape Shape::GroundPlane(double checker_size, Rgb checker_color) {
  Shape shape;
  shape.type = ShapeType::kGroundPlane;
  shape.checker_size = checker_size;
  shape.checker_color = checker_color;
  return shape;
}

bool Shape::IsValid(std::string* error) const {
  switch (type) {
    case ShapeType::kSphere:
      if (!PositiveFinite(radius)) {
        return Fail(error, "sphere radius must be positive and finite, got " + Num(radius));
      }
      return true;
    case ShapeType::kBox:
      for (int i = 0; i < 3; ++i) {
        if (!PositiveFinite(half_sizes[i])) {
          return Fail(error, "box half size " + std::string(1, "xyz"[i]) +
                                 " must be positive and finite, got " + Num(half_sizes[i]));
        }
      }
      return true;
    case ShapeType::kCylinder:
    case ShapeType::kCapsule: {
      const char* name = type == ShapeType::kCylinder ? "cylinder" : "capsule";
      if (!PositiveFinite(radius)) {
        return Fail(error,
                    std::string(name) + " radius must be positive and finite, got " + Num(radius));
      }
      // A capsule of length 0 is a sphere; a cylinder of length 0 would be invisible.
      const bool length_ok = type == ShapeType::kCylinder ? PositiveFinite(length)
                                                          : std::isfinite(length) && length >= 0.0;
      if (!length_ok) {
        return Fail(error, std::string(name) + " length must be " +
                               (type == ShapeType::kCylinder ? "positive" : "non-negative") +
                               " and finite, got " + Num(length));
      }
      return true;
    }
    case ShapeType::kGroundPlane:
      if (!std::isfinite(checker_size) || checker_size < 0.0) {
        return Fail(error, "ground plane checker size must be non-negative and finite, got " +
                               Num(checker_size));
      }
      return true;
  }
  return Fail(error, "unknown shape type");
}

double Shape::BoundingRadius() const {
  switch (type) {
    case ShapeType::kSphere:
      return radius;
    case ShapeType::kBox:
      return half_sizes.norm();
    case ShapeType::kCylinder:
      return std::hypot(radius, 0.5 * length);
    case ShapeType::kCapsule:
      return radius + 0.5 * length;
    case ShapeType::kGroundPlane:
      break;
  }
  return std::numeric_limits<double>::infinity();
}

bool IsValidPose(const Eigen::Isometry3d& X, std::string* error) {
  if (!X.matrix().allFinite()) return Fail(error, "pose has a non-finite entry");
  const Eigen::Matrix3d R = X.linear();
  const double orthonormality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthonormality_error > 1e-6) {
    return Fail(error, "pose rotation is not orthonormal (|R^T R - I| = " +
                           Num(orthonormality_error) + ")");
  }
  if (R.determinant() < 0.0) return Fail(error, "pose rotation is a reflection (det R < 0)");
  const Eigen::RowVector4d last_row = X.matrix().row(3);
  if (last_row != Eigen::RowVector4d(0, 0, 0, 1)) {
    return Fail(error, "pose last row must be [0 0 0 1]");
  }
  return true;
}

int Scene::Add(const Primitive& primitive, std::string* error) {
  const std::string where = "primitive " + std::to_string(primitives_.size()) + ": ";
  std::string why;
  if (!primitive.shape.IsValid(&why) || !IsValidPose(primitive.X_WP, &why)) {
    Fail(error, where + why);
    return -1;
  }
  if (primitive.id < 0) {
    Fail(error, where + "id must be non-negative, got " + std::to_string(primitive.id));
    return -1;
  }
  primitives_.push_back(primitive);
  return size() - 1;
}

bool Scene::CheckIndex(int index, std::string* error) const {
  if (index >= 0 && index < size()) return true;
  return Fail(error, "primitive index " + std::to_string(index) + " out of range [0, " +
                         std::to_string(size()) + ")");
}

bool Scene::SetPose(int index, const Eigen::Isometry3d& X_WP, std::string* error) {
  if (!CheckIndex(index, error)) return false;
  std::string why;
  if (!IsValidPose(X_WP, error != nullptr ? &why : nullptr)) {
    return Fail(error, "primitive " + std::to_string(index) + ": " + why);
  }
  primitives_[static_cast<size_t>(index)].X_WP = X_WP;
  return true;
}

bool Scene::SetPose(int index, const Eigen::Vector3d& p_WP, const Eigen::Quaterniond& quat_WP,
                    std::string* error) {
  if (!CheckIndex(index, error)) return false;
  const double norm = quat_WP.norm();
  if (!std::isfinite(norm) || norm < 1e-9) {
    return Fail(error, "primitive " + std::to_string(index) +
                           ": quaternion must be finite and non-zero, norm " + Num(norm));
  }
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = quat_WP.normalized().toRotationMatrix();
  X_WP.translation() = p_WP;
  return SetPose(index, X_WP, error);
}

bool Scene::SetColor(int index, Rgb color, std::string* error) {
  if (!CheckIndex(index, error)) return false;
  primitives_[static_cast<size_t>(index)].color = color;
  return true;
}

bool Scene::SetVisible(int index, bool visible, std::string* error) {
  if (!CheckIndex(index, error)) return false;
  primitives_[static_cast<size_t>(index)].visible = visible;
  return true;
}

}  // namespace quadsag::render
