#include "depth_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace quadsag::grasping::internal {
namespace {

bool Fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return false;
}

bool Finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

bool UnitQuaternion(const double* q) {
  if (!Finite(q, 4)) return false;
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  return std::abs(norm2 - 1.0) < 1e-2;
}

bool ValidIntrinsics(const camera_intrinsics_t& k) {
  return k.width > 0 && k.height > 0 && k.width <= 16384 && k.height <= 16384 &&
         std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy) &&
         k.fx > 0 && k.fy > 0;
}

Eigen::Quaterniond Quat(const double* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

// Little-endian uint16 millimetres, whatever the host's byte order.
inline uint16_t DepthAt(const std::vector<uint8_t>& bytes, int64_t index) {
  return static_cast<uint16_t>(bytes[2 * index] | (bytes[2 * index + 1] << 8));
}

}  // namespace

bool CheckFrame(const camera_frame_t& f, std::string* why) {
  if (f.depth_encoding != camera_frame_t::DEPTH_U16_MM)
    return Fail(why, "unknown depth encoding " + std::to_string(f.depth_encoding));
  if (!ValidIntrinsics(f.depth_intrinsics)) return Fail(why, "invalid depth intrinsics");
  if (!ValidIntrinsics(f.color_intrinsics)) return Fail(why, "invalid colour intrinsics");
  const int64_t expected = int64_t{f.depth_intrinsics.width} * f.depth_intrinsics.height * 2;
  if (f.depth.empty() || f.depth_size == 0) return Fail(why, "empty depth image");
  if (static_cast<int64_t>(f.depth.size()) != expected || f.depth_size != expected)
    return Fail(why, "depth buffer size does not match the depth intrinsics");
  if (!std::isfinite(f.depth_min) || !std::isfinite(f.depth_max) || f.depth_min < 0 ||
      f.depth_min >= f.depth_max)
    return Fail(why, "invalid depth range");
  if (!Finite(f.p_WC, 3) || !UnitQuaternion(f.quat_WC))
    return Fail(why, "camera pose p_WC/quat_WC is not finite or not a unit quaternion");
  if (!Finite(f.p_BC, 3) || !UnitQuaternion(f.quat_BC))
    return Fail(why, "camera pose p_BC/quat_BC is not finite or not a unit quaternion");
  return true;
}

bool DepthCropper::Extract(const camera_frame_t& f, const Box& box_color, const CropParams& crop,
                           const GroundParams& ground, FrameCloud* out, GraspStats* stats,
                           std::string* why) {
  out->object_W.clear();
  out->obstacles_W.clear();
  if (!CheckFrame(f, why)) return false;
  if (!std::isfinite(box_color.x_min) || !std::isfinite(box_color.y_min) ||
      !std::isfinite(box_color.x_max) || !std::isfinite(box_color.y_max))
    return Fail(why, "box is not finite");
  if (!(box_color.x_min < box_color.x_max && box_color.y_min < box_color.y_max))
    return Fail(why, "box is empty");

  // The box is in colour pixels; map it to the depth image through normalised coordinates
  // (identity when the depth is registered to the colour image).
  const camera_intrinsics_t& kc = f.color_intrinsics;
  const camera_intrinsics_t& kd = f.depth_intrinsics;
  auto to_u = [&](double u) { return (u - kc.cx) / kc.fx * kd.fx + kd.cx; };
  auto to_v = [&](double v) { return (v - kc.cy) / kc.fy * kd.fy + kd.cy; };
  const int w = kd.width, h = kd.height;
  const int u0 = std::max(0, static_cast<int>(std::floor(to_u(box_color.x_min))));
  const int v0 = std::max(0, static_cast<int>(std::floor(to_v(box_color.y_min))));
  const int u1 = std::min(w - 1, static_cast<int>(std::ceil(to_u(box_color.x_max))));
  const int v1 = std::min(h - 1, static_cast<int>(std::ceil(to_v(box_color.y_max))));
  if (u0 > u1 || v0 > v1) {
    char text[160];
    std::snprintf(text, sizeof(text), "box [%.0f, %.0f, %.0f, %.0f] is outside the %dx%d image",
                  box_color.x_min, box_color.y_min, box_color.x_max, box_color.y_max, w, h);
    return Fail(why, text);
  }
  stats->pixels_in_box = (u1 - u0 + 1) * (v1 - v0 + 1);

  const uint16_t d_lo =
      static_cast<uint16_t>(std::clamp(std::ceil(f.depth_min * 1000.0), 1.0, 65535.0));
  const uint16_t d_hi =
      static_cast<uint16_t>(std::clamp(std::floor(f.depth_max * 1000.0), 1.0, 65535.0));
  auto valid = [&](uint16_t d) { return d != 0 && d >= d_lo && d <= d_hi; };

  // Robust depth: median of the valid depths in the central part of the box.
  const double shrink = 0.5 * (1.0 - crop.core_fraction);
  const int cu0 = u0 + static_cast<int>(shrink * (u1 - u0));
  const int cu1 = u1 - static_cast<int>(shrink * (u1 - u0));
  const int cv0 = v0 + static_cast<int>(shrink * (v1 - v0));
  const int cv1 = v1 - static_cast<int>(shrink * (v1 - v0));
  core_depths_.clear();
  int valid_in_box = 0;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const uint16_t d = DepthAt(f.depth, int64_t{v} * w + u);
      if (!valid(d)) continue;
      ++valid_in_box;
      if (u >= cu0 && u <= cu1 && v >= cv0 && v <= cv1) core_depths_.push_back(d);
    }
  }
  stats->valid_depth_pixels = valid_in_box;
  if (valid_in_box == 0) return Fail(why, "no valid depth in the box");
  if (core_depths_.empty()) return Fail(why, "no valid depth in the centre of the box");
  auto mid = core_depths_.begin() + core_depths_.size() / 2;
  std::nth_element(core_depths_.begin(), mid, core_depths_.end());
  const double robust = *mid * 1e-3;
  stats->robust_depth = robust;
  const double band_lo = robust - crop.band_front, band_hi = robust + crop.band_back;

  const Eigen::Quaterniond q_WC = Quat(f.quat_WC);
  const Eigen::Matrix3f R_WC = q_WC.toRotationMatrix().cast<float>();
  const Eigen::Vector3d p_WC(f.p_WC[0], f.p_WC[1], f.p_WC[2]);
  const Eigen::Vector3f p_WC_f = p_WC.cast<float>();
  out->p_W_camera = p_WC;
  // X_WB = X_WC X_BC^-1: the robot base position for the reach check.
  const Eigen::Quaterniond q_BC = Quat(f.quat_BC);
  const Eigen::Matrix3d R_WB = q_WC.toRotationMatrix() * q_BC.toRotationMatrix().transpose();
  out->p_W_robot = p_WC - R_WB * Eigen::Vector3d(f.p_BC[0], f.p_BC[1], f.p_BC[2]);

  const float ground_z = static_cast<float>(ground.height + ground.point_margin);
  const float inv_fx = static_cast<float>(1.0 / kd.fx), inv_fy = static_cast<float>(1.0 / kd.fy);
  const float cx = static_cast<float>(kd.cx), cy = static_cast<float>(kd.cy);
  const int m = crop.obstacle_margin_px;
  const int ou0 = std::max(0, u0 - m), ou1 = std::min(w - 1, u1 + m);
  const int ov0 = std::max(0, v0 - m), ov1 = std::min(h - 1, v1 + m);
  const double reach_lo = band_lo - crop.obstacle_reach, reach_hi = band_hi + crop.obstacle_reach;
  for (int v = ov0; v <= ov1; ++v) {
    for (int u = ou0; u <= ou1; ++u) {
      const uint16_t d = DepthAt(f.depth, int64_t{v} * w + u);
      if (!valid(d)) continue;
      const double z = d * 1e-3;
      const bool in_box = u >= u0 && u <= u1 && v >= v0 && v <= v1;
      const bool in_band = z >= band_lo && z <= band_hi;
      if (!in_band && (z < reach_lo || z > reach_hi)) continue;  // too far to touch the hand
      const float zf = static_cast<float>(z);
      const Eigen::Vector3f p_C((u - cx) * zf * inv_fx, (v - cy) * zf * inv_fy, zf);
      const Eigen::Vector3f p_W = R_WC * p_C + p_WC_f;
      if (ground.enabled && p_W.z() < ground_z) continue;  // the ground plane is checked apart
      if (in_box && in_band) {
        out->object_W.push_back(p_W);
      } else {
        const int t = crop.box_tolerance_px;
        const bool near_box = u >= u0 - t && u <= u1 + t && v >= v0 - t && v <= v1 + t;
        if (!(near_box && in_band)) out->obstacles_W.push_back(p_W);
      }
    }
  }
  stats->object_points = static_cast<int>(out->object_W.size());
  stats->obstacle_points = static_cast<int>(out->obstacles_W.size());
  if (static_cast<int>(out->object_W.size()) < crop.min_object_points) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "too few object points in the box (%zu < %d) after the depth band and ground "
                  "removal",
                  out->object_W.size(), crop.min_object_points);
    return Fail(why, text);
  }
  return true;
}

}  // namespace quadsag::grasping::internal
