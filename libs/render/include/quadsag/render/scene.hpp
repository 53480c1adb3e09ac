#pragma once
// Scene description for the CPU renderer: analytic primitives with poses in the world.
//
// The simulator builds a Scene once (Add) and moves the primitives every frame (SetPose), which
// never allocates: primitives live in a vector with stable indices.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace quadsag::render {

struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

enum class ShapeType { kSphere, kBox, kCylinder, kCapsule, kGroundPlane };

// Shape in its own frame P. Cylinders and capsules run along P's z axis, centred on P's origin;
// the ground plane is P's z = 0 plane (seen from both sides). Build shapes with the factories.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  double radius = 0.0;  // sphere, cylinder, capsule
  double length = 0.0;  // cylinder, capsule: along z, caps excluded
  Eigen::Vector3d half_sizes = Eigen::Vector3d::Zero();  // box
  double checker_size = 0.0;                             // ground plane: square size, 0 = plain
  Rgb checker_color;  // ground plane: colour of every other square

  static Shape Sphere(double radius);
  static Shape Box(const Eigen::Vector3d& half_sizes);
  static Shape Cylinder(double radius, double length);
  // Cylinder of `length` between the centres of its two hemispherical ends.
  static Shape Capsule(double radius, double length);
  // checker_size > 0 draws squares of that size alternating `color` and `checker_color`.
  static Shape GroundPlane(double checker_size = 0.0, Rgb checker_color = {});

  // Positive, finite sizes (capsule length may be 0; checker size >= 0).
  bool IsValid(std::string* error) const;
  // Radius of the smallest sphere about P's origin that holds the shape (infinite for planes).
  double BoundingRadius() const;
};

struct Primitive {
  Shape shape;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Rgb color{200, 200, 200};
  // Written to the instance image; 0 is also the background value, so give objects that tests or
  // the detector's ground truth must find a positive id.
  int32_t id = 0;
  bool visible = true;
};

// True when every entry is finite and the rotation is orthonormal with determinant +1.
bool IsValidPose(const Eigen::Isometry3d& X, std::string* error);

class Scene {
 public:
  Scene() = default;
  void Reserve(int capacity) { primitives_.reserve(static_cast<size_t>(capacity)); }

  // Returns the new primitive's index (stable for the scene's life), or -1 with *error set.
  int Add(const Primitive& primitive, std::string* error = nullptr);

  // Pose updates for the simulator's per-frame loop: no allocation. On a bad index or pose they
  // return false with *error set and leave the scene unchanged.
  bool SetPose(int index, const Eigen::Isometry3d& X_WP, std::string* error = nullptr);
  // Position and quaternion (w-x-y-z; normalised here, must not be zero).
  bool SetPose(int index, const Eigen::Vector3d& p_WP, const Eigen::Quaterniond& quat_WP,
               std::string* error = nullptr);
  bool SetColor(int index, Rgb color, std::string* error = nullptr);
  bool SetVisible(int index, bool visible, std::string* error = nullptr);

  int size() const { return static_cast<int>(primitives_.size()); }
  const Primitive& primitive(int index) const { return primitives_[static_cast<size_t>(index)]; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  void Clear() { primitives_.clear(); }

 private:
  bool CheckIndex(int index, std::string* error) const;
  std::vector<Primitive> primitives_;
};

}  // namespace quadsag::render
