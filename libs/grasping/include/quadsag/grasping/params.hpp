#pragma once
// Parameters of the grasp generator (configs/perception/grasp_generator.yaml) and the gripper
// geometry it checks against (configs/robot/gripper.yaml through quadsag::model).
#include <Eigen/Core>
#include <map>
#include <string>

#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/model/description.hpp"

namespace quadsag::grasping {

// The parallel-jaw hand as axis-aligned boxes in the gripper frame G (origin at the tool centre
// point, x approach, y closing, z across the finger width). Built from the gripper description.
struct HandGeometry {
  double stroke = 0;             // max opening between the pads, m
  double finger_x_min = 0;       // finger base, along the approach (negative: behind the TCP)
  double finger_x_max = 0;       // finger tip
  double finger_thickness = 0;   // along y, outside the opening
  double finger_half_width = 0;  // along z
  double pad_x_min = 0, pad_x_max = 0;  // contact region along the approach
  double palm_x_min = 0, palm_x_max = 0;
  double palm_half_y = 0, palm_half_z = 0;
  Eigen::Vector3d p_EE_tcp = Eigen::Vector3d::Zero();

  // Requires the fingers to close along EE x and the tool centre point on EE z.
  static bool FromGripper(const model::GripperDescription& gripper, HandGeometry* hand,
                          std::string* error);
  bool IsValid(std::string* error) const;
};

struct CropParams {
  double core_fraction = 0.5;   // robust depth: median over this central part of the box
  double band_front = 0.10;     // m kept in front of the robust depth
  double band_back = 0.15;      // m kept behind it
  int obstacle_margin_px = 30;  // the box grown by this much is searched for obstacles
  // Points in the depth band this close outside the box are neither object nor obstacle: a
  // detector's box may cut the object's silhouette, which must not block the fingers.
  int box_tolerance_px = 4;
  double obstacle_reach = 0.25;  // m; obstacle points farther than this from the object are ignored
  int min_object_points = 30;
  template <class A>
  void Serialize(A* a) {
    a->Visit("core_fraction", &core_fraction, config::Bounds{0.05, 1.0});
    a->Visit("band_front", &band_front, config::Bounds{0.0, 2.0});
    a->Visit("band_back", &band_back, config::Bounds{0.0, 2.0});
    a->Visit("obstacle_margin_px", &obstacle_margin_px, config::Bounds{0, 1000});
    a->Visit("box_tolerance_px", &box_tolerance_px, config::Bounds{0, 1000});
    a->Visit("obstacle_reach", &obstacle_reach, config::Bounds{0.0, 2.0});
    a->Visit("min_object_points", &min_object_points, config::Bounds{3, 1000000});
  }
};

struct GroundParams {
  bool enabled = true;
  double height = 0.0;         // ground plane z in the world, m
  double point_margin = 0.01;  // points below height + this are the ground, not the object
  double hand_margin = 0.005;  // no part of the hand below height + this
  template <class A>
  void Serialize(A* a) {
    a->Visit("enabled", &enabled);
    a->Visit("height", &height, config::Bounds{-10.0, 10.0});
    a->Visit("point_margin", &point_margin, config::Bounds{0.0, 0.2});
    a->Visit("hand_margin", &hand_margin, config::Bounds{0.0, 0.2});
  }
};

struct FilterParams {
  double voxel_size = 0.004;                   // m; 0 disables the voxel grid
  double obstacle_voxel_size = 0.008;          // m, for the obstacle cloud
  std::string outlier_method = "statistical";  // none | statistical | radius
  int statistical_neighbours = 12;
  double statistical_std_ratio = 2.0;
  double radius = 0.012;  // m, radius outlier removal
  int radius_min_neighbours = 4;
  template <class A>
  void Serialize(A* a) {
    a->Visit("voxel_size", &voxel_size, config::Bounds{0.0, 0.1});
    a->Visit("obstacle_voxel_size", &obstacle_voxel_size, config::Bounds{0.0, 0.1});
    a->VisitEnum("outlier_method", &outlier_method, {"none", "statistical", "radius"});
    a->Visit("statistical_neighbours", &statistical_neighbours, config::Bounds{2, 200});
    a->Visit("statistical_std_ratio", &statistical_std_ratio, config::Bounds{0.1, 20.0});
    a->Visit("radius", &radius, config::Bounds{1e-4, 0.5});
    a->Visit("radius_min_neighbours", &radius_min_neighbours, config::Bounds{1, 1000});
  }
};

struct NormalParams {
  double radius = 0.012;       // m, neighbourhood of a normal
  double frame_radius = 0.02;  // m, neighbourhood of a local reference frame (normal covariance)
  int threads = 2;             // NormalEstimationOMP threads
  template <class A>
  void Serialize(A* a) {
    a->Visit("radius", &radius, config::Bounds{1e-3, 0.2});
    a->Visit("frame_radius", &frame_radius, config::Bounds{1e-3, 0.2});
    a->Visit("threads", &threads, config::Bounds{1, 64});
  }
};

struct CandidateParams {
  int num_samples = 60;
  unsigned seed = 1;
  // Family "normal" (GPD): approach against the normal, rotated about the local curvature axis.
  int normal_rotations = 5;
  double max_normal_rotation_deg = 60;
  // Family "face": closing along the normal, approaches spread in the plane normal to it.
  int face_approaches = 7;
  double max_face_approach_deg = 90;  // from the most downward approach in that plane
  // Slides of the hand along its approach, relative to the sample point.
  double slide_min = -0.08;
  double slide_max = 0.04;
  double slide_step = 0.01;
  template <class A>
  void Serialize(A* a) {
    a->Visit("num_samples", &num_samples, config::Bounds{1, 100000});
    a->Visit("seed", &seed);
    a->Visit("normal_rotations", &normal_rotations, config::Bounds{0, 64});
    a->Visit("max_normal_rotation_deg", &max_normal_rotation_deg, config::Bounds{0.0, 90.0});
    a->Visit("face_approaches", &face_approaches, config::Bounds{0, 64});
    a->Visit("max_face_approach_deg", &max_face_approach_deg, config::Bounds{0.0, 180.0});
    a->Visit("slide_min", &slide_min, config::Bounds{-0.5, 0.5});
    a->Visit("slide_max", &slide_max, config::Bounds{-0.5, 0.5});
    a->Visit("slide_step", &slide_step, config::Bounds{1e-4, 0.5});
  }
};

struct CheckParams {
  int min_points_between = 10;
  double palm_clearance = 0.005;   // m, the palm box is grown by this
  double width_clearance = 0.005;  // m, object width + 2 * this must fit in the stroke
  double friction_coefficient = 0.5;
  double contact_band = 0.006;         // m, points this close to the extreme along y are contacts
  double min_contact_fraction = 0.25;  // of a side's contacts inside the friction cone
  // A side whose surface faces away from the camera cannot be seen: its contact is assumed, and
  // such a grasp's antipodal quality is this times half the seen side's alignment (a grasp
  // with both contacts seen scores at least 0.5).
  double occluded_side_quality = 0.8;
  // ... when the side's last visible points face the camera at least this much (|n . ray|):
  // the visible surface ends at an edge. Below it ends at a silhouette: the width is unknown.
  double min_edge_facing = 0.25;
  // Reach: approach z (unit) at most this (no approach from below); and the horizontal
  // approach against the robot-to-object direction at least this (not towards the robot).
  double max_approach_up = 0.3;
  double min_approach_away = -0.2;
  // Refuse up front an object whose narrowest visible extent across the view is wider than the
  // stroke plus a margin (a box seen across its diagonal looks wider than its faces are apart).
  // false: let the hand search decide (e.g. for a plate seen face-on).
  bool refuse_wide_silhouette = true;
  double wide_silhouette_margin = 0.02;
  template <class A>
  void Serialize(A* a) {
    a->Visit("min_points_between", &min_points_between, config::Bounds{1, 100000});
    a->Visit("palm_clearance", &palm_clearance, config::Bounds{0.0, 0.1});
    a->Visit("width_clearance", &width_clearance, config::Bounds{0.0, 0.1});
    a->Visit("friction_coefficient", &friction_coefficient, config::Bounds{0.01, 5.0});
    a->Visit("contact_band", &contact_band, config::Bounds{1e-4, 0.05});
    a->Visit("min_contact_fraction", &min_contact_fraction, config::Bounds{0.0, 1.0});
    a->Visit("occluded_side_quality", &occluded_side_quality, config::Bounds{0.0, 1.0});
    a->Visit("min_edge_facing", &min_edge_facing, config::Bounds{0.0, 1.0});
    a->Visit("max_approach_up", &max_approach_up, config::Bounds{-1.0, 1.0});
    a->Visit("min_approach_away", &min_approach_away, config::Bounds{-1.0, 1.0});
    a->Visit("refuse_wide_silhouette", &refuse_wide_silhouette);
    a->Visit("wide_silhouette_margin", &wide_silhouette_margin, config::Bounds{0.0, 1.0});
  }
};

struct OutputParams {
  int max_grasps = 5;               // used when the request asks for 0
  double pregrasp_distance = 0.10;  // m back along the approach
  double nms_distance = 0.01;       // m; a grasp this close to a better one ...
  double nms_angle_deg = 20;        // ... and this similar in orientation is dropped
  bool refine = true;               // Ceres refinement of the best candidates
  int refine_count = 5;
  int refine_iterations = 20;
  template <class A>
  void Serialize(A* a) {
    a->Visit("max_grasps", &max_grasps, config::Bounds{1, 1000});
    a->Visit("pregrasp_distance", &pregrasp_distance, config::Bounds{0.0, 1.0});
    a->Visit("nms_distance", &nms_distance, config::Bounds{0.0, 1.0});
    a->Visit("nms_angle_deg", &nms_angle_deg, config::Bounds{0.0, 180.0});
    a->Visit("refine", &refine);
    a->Visit("refine_count", &refine_count, config::Bounds{0, 1000});
    a->Visit("refine_iterations", &refine_iterations, config::Bounds{1, 1000});
  }
};

// Primitive shapes the generator fits to a known class (shape_fit.hpp).
enum class ShapeKind { kSphere, kCylinder, kBox };
// "sphere", "cylinder", "box"; false for anything else.
bool ShapeKindFromString(const std::string& name, ShapeKind* kind);

// Model-based grasps: for a class with a known shape, the shape is fitted to the view and the
// grasps are placed on the whole shape (closing through its centre, along a box's face normals,
// the hand's path checked against the hidden half too). They rank above the view-only
// candidates; a class without a shape, or a fit that fails, gets the view-only ones alone.
struct ShapeParams {
  std::map<std::string, std::string> class_shapes;  // class name -> sphere | cylinder | box
  double max_rms = 0.006;        // m, fit residual above which the fit is refused
  double min_size = 0.01;        // m, smallest radius or half extent accepted
  double max_size = 0.20;        // m, largest
  double support_layer = 0.02;   // m: two upward layers this far apart: the lower one is a table
  double grip_depth = 0.03;      // m below a top face to the tool centre for top-down grasps
  double side_height = 0.6;      // side grasps of a standing cylinder, fraction of its height
  double tip_clearance = 0.012;  // m, finger tips above the support at the grasp
  double path_clearance =
      0.008;  // m, the hand's path (pre-grasp to grasp) clears the shape by this
  // m each side between the shape and the open fingers (the fitted shape's width is known,
  // so less than the view-only checks.width_clearance); a sphere wider than the stroke minus
  // this is closed on the chord that fits, just above its centre.
  double width_clearance = 0.0025;
  int yaw_steps = 3;  // approach azimuths per family, spread over +-max_yaw_offset_deg
  double max_yaw_offset_deg = 35;
  int tilt_steps = 3;  // tilts from vertical (top-down) towards the robot, 0..max_tilt
  double max_tilt_deg = 40;
  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("class_shapes", &class_shapes);
    a->VisitOptional("max_rms", &max_rms, config::Bounds{1e-4, 0.1});
    a->VisitOptional("min_size", &min_size, config::Bounds{1e-3, 1.0});
    a->VisitOptional("max_size", &max_size, config::Bounds{1e-3, 2.0});
    a->VisitOptional("support_layer", &support_layer, config::Bounds{1e-3, 0.5});
    a->VisitOptional("grip_depth", &grip_depth, config::Bounds{0.0, 0.2});
    a->VisitOptional("side_height", &side_height, config::Bounds{0.1, 0.9});
    a->VisitOptional("tip_clearance", &tip_clearance, config::Bounds{0.0, 0.1});
    a->VisitOptional("path_clearance", &path_clearance, config::Bounds{0.0, 0.1});
    a->VisitOptional("width_clearance", &width_clearance, config::Bounds{0.0, 0.05});
    a->VisitOptional("yaw_steps", &yaw_steps, config::Bounds{1, 32});
    a->VisitOptional("max_yaw_offset_deg", &max_yaw_offset_deg, config::Bounds{0.0, 90.0});
    a->VisitOptional("tilt_steps", &tilt_steps, config::Bounds{1, 32});
    a->VisitOptional("max_tilt_deg", &max_tilt_deg, config::Bounds{0.0, 80.0});
  }
};

struct GraspParams {
  CropParams crop;
  GroundParams ground;
  FilterParams filter;
  NormalParams normals;
  CandidateParams candidates;
  CheckParams checks;
  OutputParams output;
  // Per request: robot base position in the world for the reach check. When not set, the
  // generator derives it from the frame (p_WC, quat_WC, p_BC, quat_BC).
  bool has_robot_position = false;
  Eigen::Vector3d p_W_robot = Eigen::Vector3d::Zero();
  int max_grasps_override = 0;  // > 0: replaces output.max_grasps for this request
  std::string target_class;     // per request: selects the shape of shapes.class_shapes
  ShapeParams shapes;

  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("shapes", &shapes);
    a->Visit("crop", &crop);
    a->Visit("ground", &ground);
    a->Visit("filter", &filter);
    a->Visit("normals", &normals);
    a->Visit("candidates", &candidates);
    a->Visit("checks", &checks);
    a->Visit("output", &output);
  }
  bool IsValid(std::string* error) const;
};

// The node's configuration file: the generator parameters plus where the gripper comes from.
struct GraspGeneratorConfig {
  std::string robot_description = "../robot/robot.yaml";  // relative to the config file
  int frame_ring_size = 8;
  double max_frame_age_s = 2.0;  // a "latest frame" older than this (robot clock) is refused
  double heartbeat_hz = 2.0;
  GraspParams params;
  template <class A>
  void Serialize(A* a) {
    a->Visit("robot_description", &robot_description);
    a->Visit("frame_ring_size", &frame_ring_size, config::Bounds{1, 256});
    a->Visit("max_frame_age_s", &max_frame_age_s, config::Bounds{0.0, 3600.0});
    a->Visit("heartbeat_hz", &heartbeat_hz, config::Bounds{0.1, 100.0});
    a->Visit("generator", &params);
  }
  bool IsValid(std::string* error) const;
};

// Loads the config and the robot description it names (path relative to the config file) and
// builds the hand. On failure returns false with *error naming the file and the problem.
bool LoadGraspGeneratorConfig(const std::string& path, GraspGeneratorConfig* config,
                              HandGeometry* hand, std::string* error);

}  // namespace quadsag::grasping
