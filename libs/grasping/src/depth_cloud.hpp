#pragma once
// Depth image to world points, as ROS' depth_image_proc back-projects (pixel (u, v) with depth z
// gives x = (u - cx) z / fx, y = (v - cy) z / fy in the optical frame), cropped to the target box
// and to a depth band around the target's robust depth.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "quadsag/camera_frame_t.hpp"
#include "quadsag/grasping/params.hpp"
#include "quadsag/grasping/types.hpp"

namespace quadsag::grasping::internal {

struct FrameCloud {
  std::vector<Eigen::Vector3f> object_W;     // in the box and the depth band, above the ground
  std::vector<Eigen::Vector3f> obstacles_W;  // valid points near the box that are not the object
  Eigen::Vector3d p_W_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_robot = Eigen::Vector3d::Zero();  // base origin, from p_BC and quat_BC
};

class DepthCropper {
 public:
  // Fills *out from `frame`; returns false with *why ("no valid depth in the box", ...) when the
  // frame or box cannot give an object cloud. Reuses its buffers across calls.
  bool Extract(const camera_frame_t& frame, const Box& box, const CropParams& crop,
               const GroundParams& ground, FrameCloud* out, GraspStats* stats, std::string* why);

 private:
  std::vector<uint16_t> core_depths_;
};

// Checks the parts of a frame the cropper relies on (the bus validates most of them already,
// but the library is also called directly).
bool CheckFrame(const camera_frame_t& frame, std::string* why);

}  // namespace quadsag::grasping::internal
