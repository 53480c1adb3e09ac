#pragma once
// The robot description (configs/robot/*.yaml) as plain structs, and its loader.
//
// One file per robot part; robot.yaml names the part files. Every struct lists its keys in
// Serialize() for quadsag::config, which reports missing, unknown and mistyped keys with file,
// key path and line. IsValid() adds the physics checks (positive mass, positive-definite
// inertia, unit axes, ordered limits, ...); the loader adds the checks across a file (the arm
// is one serial chain whose links all exist, ...).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::model {

// A rigid transform written as URDF does: translation xyz, then rotation
// R = Rz(rpy[2]) Ry(rpy[1]) Rx(rpy[0]).
struct PoseDescription {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Visit("xyz", &xyz);
    a->Visit("rpy", &rpy, config::Bounds{-10.0, 10.0});
  }
  Eigen::Isometry3d ToIsometry() const;
};

// Rotational inertia about the centre of mass (kg m^2).
struct InertiaDescription {
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, ixz = 0, iyz = 0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("ixx", &ixx);
    a->Visit("iyy", &iyy);
    a->Visit("izz", &izz);
    a->Visit("ixy", &ixy);
    a->Visit("ixz", &ixz);
    a->Visit("iyz", &iyz);
  }
  Eigen::Matrix3d ToMatrix() const;
};

struct InertialDescription {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // in the link frame
  InertiaDescription inertia;                     // about the CoM, in the link frame
  template <class A>
  void Serialize(A* a) {
    a->Visit("mass", &mass);
    a->Visit("com", &com);
    a->Visit("inertia", &inertia);
  }
  // Mass positive; inertia symmetric positive definite and physically realisable (each
  // principal moment at most the sum of the other two).
  bool IsValid(std::string* error) const;
};

// A collision/visual primitive in its link's frame. Cylinders and capsules lie along the
// shape frame's z; a capsule's length excludes its two hemispherical caps.
struct ShapeDescription {
  std::string type;                     // box | cylinder | sphere | capsule
  std::optional<Eigen::Vector3d> size;  // box edge lengths
  std::optional<double> radius;         // cylinder, sphere, capsule
  std::optional<double> length;         // cylinder, capsule
  PoseDescription pose;
  Eigen::Vector4d color{0.5, 0.5, 0.5, 1.0};  // RGBA in [0, 1]
  bool collision = true;                      // false: visual only
  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("type", &type, {"box", "cylinder", "sphere", "capsule"});
    a->Visit("size", &size);
    a->Visit("radius", &radius);
    a->Visit("length", &length);
    a->Visit("pose", &pose);
    a->Visit("color", &color, config::Bounds{0.0, 1.0});
    a->VisitOptional("collision", &collision);
  }
  bool IsValid(std::string* error) const;
};

struct LinkDescription {
  std::string name;
  InertialDescription inertial;
  std::vector<ShapeDescription> shapes;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("inertial", &inertial);
    a->Visit("shapes", &shapes);
  }
  bool IsValid(std::string* error) const;
};

struct JointLimitDescription {
  double lower = 0, upper = 0;  // rad
  template <class A>
  void Serialize(A* a) {
    a->Visit("lower", &lower);
    a->Visit("upper", &upper);
  }
  bool IsValid(std::string* error) const;
};

// ---------------------------------------------------------------- trunk.yaml
struct TrunkDescription {
  LinkDescription link;
  PoseDescription arm_mount;  // X_BA
  double nominal_height = 0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("link", &link);
    a->Visit("arm_mount", &arm_mount);
    a->Visit("nominal_height", &nominal_height, config::Bounds{0.0, 5.0});
  }
};

// ---------------------------------------------------------------- legs.yaml
struct LegDescription {
  std::string name;
  Eigen::Vector3d haa_position = Eigen::Vector3d::Zero();  // in B
  Eigen::Vector3d haa_axis = Eigen::Vector3d::UnitX();     // +-x
  Eigen::Vector3d hfe_axis = Eigen::Vector3d::UnitY();     // +-y
  Eigen::Vector3d kfe_axis = Eigen::Vector3d::UnitY();     // +-y
  JointLimitDescription haa_limit, hfe_limit, kfe_limit;
  Eigen::Vector3d home_q = Eigen::Vector3d::Zero();  // HAA, HFE, KFE
  LinkDescription hip, upper, lower;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("haa_position", &haa_position);
    a->Visit("haa_axis", &haa_axis);
    a->Visit("hfe_axis", &hfe_axis);
    a->Visit("kfe_axis", &kfe_axis);
    a->Visit("haa_limit", &haa_limit);
    a->Visit("hfe_limit", &hfe_limit);
    a->Visit("kfe_limit", &kfe_limit);
    a->Visit("home_q", &home_q);
    a->Visit("hip", &hip);
    a->Visit("upper", &upper);
    a->Visit("lower", &lower);
  }
  // Axes are the HyQ topology (HAA about +-x, HFE and KFE about +-y) that the analytic IK
  // needs; home_q inside the limits.
  bool IsValid(std::string* error) const;
};

struct LegsDescription {
  double hfe_offset = 0, upper_leg_length = 0, lower_leg_length = 0, foot_radius = 0;
  double effort_limit = 0, velocity_limit = 0;
  std::map<std::string, LinkDescription> shared_links;  // anchors only; checked, not used
  std::vector<LegDescription> legs;                     // lf, rf, lh, rh
  template <class A>
  void Serialize(A* a) {
    a->Visit("hfe_offset", &hfe_offset, config::Bounds{0.0, 1.0});
    a->Visit("upper_leg_length", &upper_leg_length, config::Bounds{1e-3, 2.0});
    a->Visit("lower_leg_length", &lower_leg_length, config::Bounds{1e-3, 2.0});
    a->Visit("foot_radius", &foot_radius, config::Bounds{0.0, 0.5});
    a->Visit("effort_limit", &effort_limit, config::Bounds{0.0, 1e4});
    a->Visit("velocity_limit", &velocity_limit, config::Bounds{0.0, 1e3});
    a->VisitOptional("shared_links", &shared_links);
    a->Visit("legs", &legs);
  }
  bool IsValid(std::string* error) const;
};

// ---------------------------------------------------------------- arm.yaml
struct ArmJointDescription {
  std::string name, parent, child;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // in the joint frame, unit
  PoseDescription origin;                           // joint frame in the parent link frame
  std::optional<JointLimitDescription> limit;       // empty: continuous
  double velocity_limit = 0, effort_limit = 0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("parent", &parent);
    a->Visit("child", &child);
    a->Visit("axis", &axis);
    a->Visit("origin", &origin);
    a->Visit("limit", &limit);
    a->Visit("velocity_limit", &velocity_limit, config::Bounds{0.0, 1e3});
    a->Visit("effort_limit", &effort_limit, config::Bounds{0.0, 1e4});
  }
  bool IsValid(std::string* error) const;
};

struct FixedFrameDescription {
  std::string parent;
  PoseDescription origin;
  template <class A>
  void Serialize(A* a) {
    a->Visit("parent", &parent);
    a->Visit("origin", &origin);
  }
};

inline constexpr int kArmDof = 7;

struct ArmDescription {
  std::string base_link;
  std::vector<ArmJointDescription> joints;  // base to tip, exactly kArmDof
  std::vector<LinkDescription> links;       // base link first, then joint i's child
  FixedFrameDescription end_effector;
  Eigen::Matrix<double, kArmDof, 1> home_q = Eigen::Matrix<double, kArmDof, 1>::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Visit("base_link", &base_link);
    a->Visit("joints", &joints);
    a->Visit("links", &links);
    a->Visit("end_effector", &end_effector);
    a->Visit("home_q", &home_q);
  }
};

// ---------------------------------------------------------------- gripper.yaml
struct GripperDescription {
  struct Range {
    double min = 0, max = 0;
    template <class A>
    void Serialize(A* a) {
      a->Visit("min", &min, config::Bounds{0.0, 1e4});
      a->Visit("max", &max, config::Bounds{0.0, 1e4});
    }
    bool IsValid(std::string* error) const;
  };
  struct Finger {
    double length = 0, width = 0, depth = 0, base_z = 0;
    template <class A>
    void Serialize(A* a) {
      a->Visit("length", &length, config::Bounds{1e-4, 1.0});
      a->Visit("width", &width, config::Bounds{1e-4, 1.0});
      a->Visit("depth", &depth, config::Bounds{1e-4, 1.0});
      a->Visit("base_z", &base_z, config::Bounds{0.0, 1.0});
    }
  };
  struct Pad {
    double length = 0, width = 0;
    template <class A>
    void Serialize(A* a) {
      a->Visit("length", &length, config::Bounds{1e-4, 1.0});
      a->Visit("width", &width, config::Bounds{1e-4, 1.0});
    }
  };
  struct Palm {
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    std::vector<ShapeDescription> shapes;
    template <class A>
    void Serialize(A* a) {
      a->Visit("size", &size, config::Bounds{1e-4, 1.0});
      a->Visit("shapes", &shapes);
    }
  };
  InertialDescription inertial;                                  // whole gripper, in EE
  Eigen::Vector3d tool_centre_offset = Eigen::Vector3d::Zero();  // p_EE_Tcp
  double stroke = 0;
  Eigen::Vector3d opening_axis = Eigen::Vector3d::UnitX();
  Range grip_force;
  double finger_mass = 0;
  Finger finger;
  Pad finger_pad;
  Palm palm;
  Eigen::Vector4d finger_color{0.2, 0.2, 0.2, 1.0};
  template <class A>
  void Serialize(A* a) {
    a->Visit("inertial", &inertial);
    a->Visit("tool_centre_offset", &tool_centre_offset);
    a->Visit("stroke", &stroke, config::Bounds{1e-3, 1.0});
    a->Visit("opening_axis", &opening_axis);
    a->Visit("grip_force", &grip_force);
    a->Visit("finger_mass", &finger_mass, config::Bounds{0.0, 10.0});
    a->Visit("finger", &finger);
    a->Visit("finger_pad", &finger_pad);
    a->Visit("palm", &palm);
    a->Visit("finger_color", &finger_color, config::Bounds{0.0, 1.0});
  }
  bool IsValid(std::string* error) const;
};

// ---------------------------------------------------------------- camera.yaml
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  template <class A>
  void Serialize(A* a) {
    a->Visit("width", &width, config::Bounds{1, 16384});
    a->Visit("height", &height, config::Bounds{1, 16384});
    a->Visit("fx", &fx, config::Bounds{1e-3, 1e6});
    a->Visit("fy", &fy, config::Bounds{1e-3, 1e6});
    a->Visit("cx", &cx);
    a->Visit("cy", &cy);
  }
  bool IsValid(std::string* error) const;
};

struct CameraDescription {
  struct Resolution {
    int width = 0, height = 0;
    template <class A>
    void Serialize(A* a) {
      a->Visit("width", &width, config::Bounds{1, 16384});
      a->Visit("height", &height, config::Bounds{1, 16384});
    }
  };
  struct DepthRange {
    double min = 0, max = 0;
    template <class A>
    void Serialize(A* a) {
      a->Visit("min", &min, config::Bounds{0.0, 100.0});
      a->Visit("max", &max, config::Bounds{0.0, 100.0});
    }
    bool IsValid(std::string* error) const;
  };
  std::string parent = "end_effector";
  PoseDescription optical_frame;        // X_EE_C: z forward, x right, y down
  PoseDescription depth_optical_frame;  // the depth sensor's own optical frame in EE
  std::vector<CameraIntrinsics> modes;
  Resolution default_mode;
  std::vector<int> fps;
  DepthRange depth_range;
  double depth_scale = 0.001;  // metres per depth unit
  double stereo_baseline = 0;
  std::vector<ShapeDescription> shapes;
  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("parent", &parent, {"end_effector"});
    a->Visit("optical_frame", &optical_frame);
    a->Visit("depth_optical_frame", &depth_optical_frame);
    a->Visit("modes", &modes);
    a->Visit("default_mode", &default_mode);
    a->Visit("fps", &fps, config::Bounds{1, 1000});
    a->Visit("depth_range", &depth_range);
    a->Visit("depth_scale", &depth_scale, config::Bounds{1e-6, 1.0});
    a->Visit("stereo_baseline", &stereo_baseline, config::Bounds{0.0, 1.0});
    a->Visit("shapes", &shapes);
  }
  bool IsValid(std::string* error) const;
  // Intrinsics for a resolution, or nullptr when the camera has no such mode.
  const CameraIntrinsics* FindMode(int width, int height) const;
};

// ---------------------------------------------------------------- robot.yaml
struct RobotFileDescription {
  struct Parts {
    std::string trunk, legs, arm, gripper, camera;  // relative to robot.yaml
    template <class A>
    void Serialize(A* a) {
      a->Visit("trunk", &trunk);
      a->Visit("legs", &legs);
      a->Visit("arm", &arm);
      a->Visit("gripper", &gripper);
      a->Visit("camera", &camera);
    }
  };
  std::string name;
  Parts parts;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("parts", &parts);
  }
};

struct RobotDescription {
  std::string name;
  std::string source_path;  // robot.yaml as given to the loader
  TrunkDescription trunk;
  LegsDescription legs;
  ArmDescription arm;
  GripperDescription gripper;
  CameraDescription camera;
};

// Loads robot.yaml and every part file it names. On failure returns false and sets *error to
// "<file>: <key path>: <what is wrong> (line N)"; *desc may then be partially filled.
bool LoadRobotDescription(const std::string& path, RobotDescription* desc, std::string* error);

// Loaders for one part file each (used by LoadRobotDescription; handy for tests and tools).
bool LoadArmDescription(const std::string& path, ArmDescription* arm, std::string* error);
bool LoadArmDescriptionString(const std::string& text, const std::string& name, ArmDescription* arm,
                              std::string* error);
bool LoadLegsDescription(const std::string& path, LegsDescription* legs, std::string* error);

}  // namespace quadsag::model
