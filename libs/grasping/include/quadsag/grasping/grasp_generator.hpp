#pragma once
// GPD-style grasp-pose generator for a parallel-jaw gripper, from one depth frame:
//   1. back-project the depth in the target box, keep a band around the target's robust depth,
//      transform to the world; points near the box that are not the target become obstacles;
//      points on the ground plane are dropped (the plane itself is checked analytically);
//   2. voxel grid, outlier removal, normals towards the camera (PCL);
//   3. sample points; local frames (normal, curvature axis); hand orientations of two families:
//      approach against the normal rotated about the curvature axis (GPD), and closing along the
//      normal with approaches spread around it (fingers on parallel faces);
//   4. per orientation, re-centre the fingers on the object and slide the hand along the
//      approach: reject collisions (fingers, palm) with the cloud, the obstacles and the ground,
//      too few points between the fingers, objects wider than the stroke, contacts outside the
//      friction cone, approaches from below or towards the robot; score the rest;
//   5. refine the best with Ceres (closing axis onto the contact normals), suppress
//      near-duplicates, return the top K with a pre-grasp along the approach.
// Frames and the mapping to the arm's EE frame: see types.hpp. Not thread-safe (reuses buffers);
// one generator per thread.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/camera_frame_t.hpp"
#include "quadsag/grasping/params.hpp"
#include "quadsag/grasping/types.hpp"

namespace quadsag::grasping {

class GraspGenerator {
 public:
  // Returns nullptr with *error set when the hand geometry is invalid.
  static std::unique_ptr<GraspGenerator> Create(const HandGeometry& hand,
                                                std::string* error = nullptr);
  ~GraspGenerator();
  GraspGenerator(const GraspGenerator&) = delete;
  GraspGenerator& operator=(const GraspGenerator&) = delete;

  // Grasps of the object inside `box` (colour-image pixels) of `frame`. Never throws; every
  // failure has a reason ("no valid depth in the box", "object wider than the stroke (...)",
  // "no collision-free candidate (...)", ...).
  GraspResult Generate(const camera_frame_t& frame, const Box& box, const GraspParams& params);
  // The same into a result the caller keeps (its vectors keep their capacity).
  void Generate(const camera_frame_t& frame, const Box& box, const GraspParams& params,
                GraspResult* result);

  // Grasps of a cloud already in the world, all of it the object (no obstacles). Non-finite
  // points are dropped and counted. The reach check uses params.p_W_robot when set, else the
  // camera position.
  void GenerateFromCloud(const std::vector<Eigen::Vector3f>& points_W,
                         const Eigen::Vector3d& p_W_camera, const GraspParams& params,
                         GraspResult* result);

  const HandGeometry& hand() const { return hand_; }

 private:
  struct Impl;
  explicit GraspGenerator(const HandGeometry& hand);
  void Run(const std::vector<Eigen::Vector3f>& object_W,
           const std::vector<Eigen::Vector3f>& obstacles_W, const Eigen::Vector3d& p_W_camera,
           const Eigen::Vector3d& p_W_robot, const GraspParams& params, GraspResult* result);
  HandGeometry hand_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsag::grasping
