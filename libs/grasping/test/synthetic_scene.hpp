#pragma once
// A tiny ray caster for tests: analytic shapes seen by a pinhole depth camera (the wrist camera's
// 424x240 mode), depth in little-endian uint16 millimetres with Gaussian noise, packed into a
// camera_frame_t with the camera pose. Independent of libs/render on purpose: the tests check
// the generator, not the renderer.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "quadsag/camera_frame_t.hpp"
#include "quadsag/grasping/types.hpp"

namespace quadsag::grasping::testing {

struct Shape {
  enum class Kind { kSphere, kCylinder, kBox, kGround };
  Kind kind = Kind::kSphere;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // cylinder along S z
  double radius = 0;
  double length = 0;                                       // cylinder
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box
  int id = 1;                                              // 0 is reserved for "nothing"

  static Shape Sphere(const Eigen::Vector3d& centre, double r, int id = 1) {
    Shape s;
    s.kind = Kind::kSphere;
    s.X_WS.translation() = centre;
    s.radius = r;
    s.id = id;
    return s;
  }
  static Shape Cylinder(const Eigen::Isometry3d& X_WS, double r, double length, int id = 1) {
    Shape s;
    s.kind = Kind::kCylinder;
    s.X_WS = X_WS;
    s.radius = r;
    s.length = length;
    s.id = id;
    return s;
  }
  static Shape Box(const Eigen::Isometry3d& X_WS, const Eigen::Vector3d& size, int id = 1) {
    Shape s;
    s.kind = Kind::kBox;
    s.X_WS = X_WS;
    s.half_extents = 0.5 * size;
    s.id = id;
    return s;
  }
  static Shape Ground(int id = 100) {
    Shape s;
    s.kind = Kind::kGround;
    s.id = id;
    return s;
  }

  // Smallest t > 0 with o + t d on the surface (o, d in W), or +inf.
  double Intersect(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W) const {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    if (kind == Kind::kGround) {
      if (std::abs(d_W.z()) < 1e-12) return kNone;
      const double t = -o_W.z() / d_W.z();
      return t > 1e-9 ? t : kNone;
    }
    const Eigen::Vector3d o = X_WS.inverse() * o_W;
    const Eigen::Vector3d d = X_WS.linear().transpose() * d_W;
    double best = kNone;
    auto consider = [&](double t) {
      if (t > 1e-9 && t < best) best = t;
    };
    if (kind == Kind::kSphere) {
      const double b = o.dot(d), c = o.squaredNorm() - radius * radius, a = d.squaredNorm();
      const double disc = b * b - a * c;
      if (disc < 0) return kNone;
      consider((-b - std::sqrt(disc)) / a);
      consider((-b + std::sqrt(disc)) / a);
    } else if (kind == Kind::kCylinder) {
      const double h = 0.5 * length;
      const double a = d.x() * d.x() + d.y() * d.y();
      const double b = o.x() * d.x() + o.y() * d.y();
      const double c = o.x() * o.x() + o.y() * o.y() - radius * radius;
      const double disc = b * b - a * c;
      if (a > 1e-12 && disc >= 0) {
        for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a})
          if (std::abs(o.z() + t * d.z()) <= h) consider(t);
      }
      if (std::abs(d.z()) > 1e-12) {
        for (double zc : {-h, h}) {
          const double t = (zc - o.z()) / d.z();
          const Eigen::Vector3d p = o + t * d;
          if (p.x() * p.x() + p.y() * p.y() <= radius * radius) consider(t);
        }
      }
    } else {  // box: slabs
      double t_in = -kNone, t_out = kNone;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(d(i)) < 1e-12) {
          if (std::abs(o(i)) > half_extents(i)) return kNone;
          continue;
        }
        double t0 = (-half_extents(i) - o(i)) / d(i), t1 = (half_extents(i) - o(i)) / d(i);
        if (t0 > t1) std::swap(t0, t1);
        t_in = std::max(t_in, t0);
        t_out = std::min(t_out, t1);
      }
      if (t_in > t_out) return kNone;
      consider(t_in);
      consider(t_out);
    }
    return best;
  }
};

struct SyntheticCamera {
  int width = 424, height = 240;
  double fx = 314.625, fy = 314.625, cx = 212.26, cy = 120.86;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_WB{0, 0, 0.6};  // robot base (its axes are the world's)
  double noise_std = 0.0015;        // m
  unsigned seed = 7;

  // Optical frame at `eye` looking at `target`: z forward, x right, y down (world z up).
  void LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY().cross(z);  // looking straight down
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    X_WC.linear().col(0) = x;
    X_WC.linear().col(1) = y;
    X_WC.linear().col(2) = z;
    X_WC.translation() = eye;
  }
};

struct SyntheticFrame {
  camera_frame_t frame;
  Box box;  // pixels of the shape with id `target_id`, grown by 2 px
  int target_pixels = 0;
};

inline SyntheticFrame Render(const SyntheticCamera& cam, const std::vector<Shape>& shapes,
                             int target_id = 1) {
  SyntheticFrame out;
  camera_frame_t& f = out.frame;
  f.utime = 1000000;
  f.frame_id = 1;
  camera_intrinsics_t k{};
  k.width = cam.width;
  k.height = cam.height;
  k.fx = cam.fx;
  k.fy = cam.fy;
  k.cx = cam.cx;
  k.cy = cam.cy;
  f.color_intrinsics = k;
  f.depth_intrinsics = k;
  f.color_encoding = camera_frame_t::COLOR_RGB8;
  f.color_size = cam.width * cam.height * 3;
  f.color.assign(f.color_size, 128);
  f.depth_encoding = camera_frame_t::DEPTH_U16_MM;
  f.depth_size = cam.width * cam.height * 2;
  f.depth.assign(f.depth_size, 0);
  f.depth_min = 0.1;
  f.depth_max = 6.0;
  const Eigen::Quaterniond q_WC(cam.X_WC.linear());
  for (int i = 0; i < 3; ++i) f.p_WC[i] = cam.X_WC.translation()(i);
  f.quat_WC[0] = q_WC.w(), f.quat_WC[1] = q_WC.x(), f.quat_WC[2] = q_WC.y(),
  f.quat_WC[3] = q_WC.z();
  const Eigen::Vector3d p_BC = cam.X_WC.translation() - cam.p_WB;
  for (int i = 0; i < 3; ++i) f.p_BC[i] = p_BC(i);
  for (int i = 0; i < 4; ++i) f.quat_BC[i] = f.quat_WC[i];

  std::mt19937 rng(cam.seed);
  std::normal_distribution<double> noise(0.0, cam.noise_std);
  int u_min = cam.width, u_max = -1, v_min = cam.height, v_max = -1;
  const Eigen::Matrix3d R_WC = cam.X_WC.linear();
  const Eigen::Vector3d o = cam.X_WC.translation();
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d_C((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d d_W = R_WC * d_C;  // t along it is the optical depth z
      double best = std::numeric_limits<double>::infinity();
      int hit = 0;
      for (const Shape& s : shapes) {
        const double t = s.Intersect(o, d_W);
        if (t < best) {
          best = t;
          hit = s.id;
        }
      }
      if (!std::isfinite(best)) continue;
      if (hit == target_id) {
        ++out.target_pixels;
        u_min = std::min(u_min, u), u_max = std::max(u_max, u);
        v_min = std::min(v_min, v), v_max = std::max(v_max, v);
      }
      const double z = best + (cam.noise_std > 0 ? noise(rng) : 0.0);
      const long mm = std::lround(z * 1000.0);
      if (mm <= 0 || mm > 65535) continue;
      const std::size_t i = 2 * (static_cast<std::size_t>(v) * cam.width + u);
      f.depth[i] = static_cast<uint8_t>(mm & 0xff);
      f.depth[i + 1] = static_cast<uint8_t>((mm >> 8) & 0xff);
    }
  }
  if (u_max >= 0) out.box = {u_min - 2.0, v_min - 2.0, u_max + 2.0, v_max + 2.0};
  return out;
}

}  // namespace quadsag::grasping::testing
