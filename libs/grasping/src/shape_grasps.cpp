#include "shape_grasps.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace quadsag::grasping::internal {
namespace {

double Spread(double max, int steps, int i) {
  return steps <= 1 ? 0.0 : -max + 2.0 * max * i / (steps - 1);
}
double Ramp(double max, int steps, int i) {
  return steps <= 1 ? 0.0 : max * i / (steps - 1);
}

}  // namespace

Eigen::Matrix3d GripperFrame(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  Eigen::Matrix3d R;
  const Eigen::Vector3d x = approach.normalized();
  const Eigen::Vector3d y = (closing - closing.dot(x) * x).normalized();
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

void ShapeGrasps(const FittedShape& shape, const HandGeometry& hand, const ShapeParams& params,
                 const Eigen::Vector3d& p_W_robot, std::vector<ShapeGrasp>* out) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d d = shape.centre - p_W_robot;
  d.z() = 0;
  d = d.norm() > 1e-6 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
  const double deg = M_PI / 180.0;
  const double max_yaw = params.max_yaw_offset_deg * deg;
  const double max_tilt = params.max_tilt_deg * deg;
  const double mid_tilt = 0.5 * max_tilt;
  auto direction = [&](double yaw) { return Eigen::AngleAxisd(yaw, up) * d; };
  // Preference within a family: near the robot's line of sight, moderately tilted (the arm
  // reaches down and forward most easily).
  auto preference = [&](double family, double yaw, double tilt) {
    return family - 0.1 * (max_yaw > 0 ? std::abs(yaw) / max_yaw : 0.0) -
           0.1 * (max_tilt > 0 ? std::abs(tilt - mid_tilt) / max_tilt : 0.0);
  };
  auto add = [&](const Eigen::Vector3d& tcp, const Eigen::Vector3d& approach,
                 const Eigen::Vector3d& closing, double width, double pref) {
    ShapeGrasp g;
    g.p_W_tcp = tcp;
    g.R_WG = GripperFrame(approach, closing);
    g.width = width;
    g.preference = pref;
    out->push_back(g);
  };
  const Eigen::Vector3d& h = shape.half_extents;
  const double pad_half = 0.5 * (hand.pad_x_max - hand.pad_x_min);

  switch (shape.kind) {
    case ShapeKind::kSphere: {
      // Through the centre, or on the widest chord that fits the stroke, just short of it.
      const double r = h.x();
      const double half_fit = 0.5 * hand.stroke - params.width_clearance;
      const double back = r > half_fit ? std::sqrt(r * r - half_fit * half_fit) + 1e-4 : 0.0;
      const double chord = 2.0 * std::sqrt(std::max(0.0, r * r - back * back));
      for (int i = 0; i < params.yaw_steps; ++i) {
        const double yaw = Spread(max_yaw, params.yaw_steps, i);
        const Eigen::Vector3d dir = direction(yaw);
        for (int j = 0; j < params.tilt_steps; ++j) {
          const double tilt = Ramp(max_tilt, params.tilt_steps, j);
          const Eigen::Vector3d a = -std::cos(tilt) * up + std::sin(tilt) * dir;
          add(shape.centre - back * a, a, up.cross(dir), chord, preference(1.0, yaw, tilt));
        }
      }
      // Straight down, closing along the line of sight.
      add(shape.centre + back * up, -up, d, chord, preference(0.9, 0, 0));
      break;
    }
    case ShapeKind::kCylinder: {
      const Eigen::Vector3d axis = shape.R_WS.col(2);
      const bool standing = std::abs(axis.z()) > 0.8;
      if (standing) {
        const double bottom = shape.centre.z() - h.z(), top = shape.centre.z() + h.z();
        const double side_z = std::clamp(bottom + params.side_height * 2 * h.z(),
                                         bottom + params.tip_clearance + pad_half,
                                         std::max(bottom, top - pad_half - 0.005));
        const Eigen::Vector3d side_tcp(shape.centre.x(), shape.centre.y(), side_z);
        const Eigen::Vector3d top_tcp(shape.centre.x(), shape.centre.y(), top - params.grip_depth);
        for (int i = 0; i < params.yaw_steps; ++i) {
          const double yaw = Spread(max_yaw, params.yaw_steps, i);
          const Eigen::Vector3d dir = direction(yaw);
          for (int j = 0; j < params.tilt_steps; ++j) {
            const double tilt = Ramp(max_tilt, params.tilt_steps, j);
            // From the side, tilted down from horizontal; and from above, tilted from vertical.
            add(side_tcp, std::cos(tilt) * dir - std::sin(tilt) * up, up.cross(dir), 2 * h.x(),
                preference(1.0, yaw, tilt));
            add(top_tcp, -std::cos(tilt) * up + std::sin(tilt) * dir, up.cross(dir), 2 * h.x(),
                preference(0.8, yaw, tilt));
          }
        }
      } else {
        // Lying: from above, closing across the axis, tilted along the axis.
        Eigen::Vector3d along(axis.x(), axis.y(), 0);
        along = along.norm() > 1e-6 ? Eigen::Vector3d(along.normalized()) : d;
        if (along.dot(d) < 0) along = -along;
        const Eigen::Vector3d closing = up.cross(along);
        for (int j = 0; j < params.tilt_steps; ++j) {
          const double tilt = Ramp(max_tilt, params.tilt_steps, j);
          add(shape.centre, -std::cos(tilt) * up + std::sin(tilt) * along, closing, 2 * h.x(),
              preference(1.0, 0, tilt));
          add(shape.centre, -std::cos(tilt) * up - std::sin(tilt) * along, closing, 2 * h.x(),
              preference(0.9, 0, tilt));
        }
      }
      break;
    }
    case ShapeKind::kBox: {
      const double bottom = shape.centre.z() - h.z(), top = shape.centre.z() + h.z();
      const double side_z = std::clamp(bottom + params.side_height * 2 * h.z(),
                                       bottom + params.tip_clearance + pad_half,
                                       std::max(bottom, top - pad_half - 0.005));
      const Eigen::Vector3d top_tcp(shape.centre.x(), shape.centre.y(),
                                    std::max(top - params.grip_depth, bottom + pad_half));
      const Eigen::Vector3d side_tcp(shape.centre.x(), shape.centre.y(), side_z);
      for (int axis = 0; axis < 2; ++axis) {
        // Close along one pair of faces; approach in the plane of the other pair's normal.
        const Eigen::Vector3d closing = shape.R_WS.col(axis);
        Eigen::Vector3d across = shape.R_WS.col(1 - axis);
        if (across.dot(d) < 0) across = -across;
        const double width = 2 * h[axis];
        // The narrower pair of faces first: more room for the fingers either side.
        const double narrow = h[axis] <= h[1 - axis] ? 0.05 : 0.0;
        for (int j = 0; j < params.tilt_steps; ++j) {
          const double tilt = Ramp(max_tilt, params.tilt_steps, j);
          add(top_tcp, -std::cos(tilt) * up + std::sin(tilt) * across, closing, width,
              preference(0.95 + narrow, 0, tilt));
          add(side_tcp, std::cos(tilt) * across - std::sin(tilt) * up, closing, width,
              preference(0.75 + narrow, 0, tilt));
        }
      }
      break;
    }
  }
}

}  // namespace quadsag::grasping::internal
