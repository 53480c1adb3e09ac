#include "shape_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace quadsag::grasping::internal {
namespace {

bool Fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return false;
}

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char text[200];
  std::snprintf(text, sizeof(text), fmt, a, b, c);
  return text;
}

// Value at fraction q (0..1) of the sorted copy of v.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Algebraic (Kasa) circle fit to 2D points: centre and radius; rms of |q - c| - r.
bool FitCircle(const std::vector<Eigen::Vector2d>& q, Eigen::Vector2d* c, double* r, double* rms) {
  if (q.size() < 5) return false;
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : q) {
    const Eigen::Vector3d row(2 * p.x(), 2 * p.y(), 1.0);
    AtA += row * row.transpose();
    Atb += row * p.squaredNorm();
  }
  const Eigen::Vector3d x = AtA.ldlt().solve(Atb);
  if (!x.allFinite()) return false;
  *c = x.head<2>();
  const double r2 = x.z() + c->squaredNorm();
  if (!(r2 > 0)) return false;
  *r = std::sqrt(r2);
  double sum = 0;
  for (const Eigen::Vector2d& p : q) sum += std::pow((p - *c).norm() - *r, 2);
  *rms = std::sqrt(sum / q.size());
  return true;
}

// Lowest height the object can rest on: a table layer found in the points, else the ground.
double SupportHeight(const std::vector<Eigen::Vector3d>& pts,
                     const std::vector<Eigen::Vector3d>& ns, double ground_z, double layer_gap) {
  std::vector<double> up;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (ns[i].z() > 0.9) up.push_back(pts[i].z());
  if (up.size() < 10) return ground_z;
  const double low = Quantile(up, 0.02), high = Quantile(up, 0.98);
  if (high - low <= layer_gap) return ground_z;
  int in_low = 0;
  for (double z : up) in_low += (z <= low + 0.01) ? 1 : 0;
  if (in_low < std::max<int>(10, static_cast<int>(0.05 * up.size()))) return ground_z;
  return low;
}

// Bottom of a shape resting on `support`, from its lowest visible point: the support when the
// view reaches close to it (the contact itself is hidden), else what was seen.
double Bottom(double lowest_seen, double support) {
  return lowest_seen - support < 0.05 ? support : lowest_seen;
}

void Basis(const Eigen::Vector3d& axis, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  *u = axis.unitOrthogonal();
  *v = axis.cross(*u);
}

}  // namespace

double FittedShape::SignedDistance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p = R_WS.transpose() * (p_W - centre);
  switch (kind) {
    case ShapeKind::kSphere:
      return p.norm() - half_extents.x();
    case ShapeKind::kCylinder: {
      const double radial = std::hypot(p.x(), p.y()) - half_extents.x();
      const double axial = std::abs(p.z()) - half_extents.z();
      const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
      return outside + std::min(std::max(radial, axial), 0.0);
    }
    case ShapeKind::kBox: {
      const Eigen::Vector3d d = p.cwiseAbs() - half_extents;
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
  }
  return 0;
}

bool FitShape(ShapeKind kind, const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& normals,
              double ground_z, const ShapeParams& params, FittedShape* out, std::string* why) {
  std::vector<Eigen::Vector3d> all, ns;
  all.reserve(points.cols());
  ns.reserve(points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    all.push_back(points.col(i).cast<double>());
    ns.push_back(i < normals.cols() ? Eigen::Vector3d(normals.col(i).cast<double>())
                                    : Eigen::Vector3d::UnitZ());
  }
  const double support = SupportHeight(all, ns, ground_z, params.support_layer);
  std::vector<Eigen::Vector3d> pts, pts_n;
  pts.reserve(all.size());
  pts_n.reserve(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].z() <= support + 0.01) continue;
    pts.push_back(all[i]);
    pts_n.push_back(ns[i]);
  }
  if (pts.size() < 20)
    return Fail(why, Format("too few points above the support (%.0f)", pts.size()));

  FittedShape s;
  s.kind = kind;
  s.support_z = support;
  s.points = static_cast<int>(pts.size());
  double lowest = 1e9;
  for (const Eigen::Vector3d& p : pts) lowest = std::min(lowest, p.z());

  if (kind == ShapeKind::kSphere) {
    Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
    Eigen::Vector4d Atb = Eigen::Vector4d::Zero();
    for (const Eigen::Vector3d& p : pts) {
      const Eigen::Vector4d row(2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0);
      AtA += row * row.transpose();
      Atb += row * p.squaredNorm();
    }
    const Eigen::Vector4d x = AtA.ldlt().solve(Atb);
    const double r2 = x(3) + x.head<3>().squaredNorm();
    if (!x.allFinite() || !(r2 > 0)) return Fail(why, "sphere fit is degenerate");
    s.centre = x.head<3>();
    const double r = std::sqrt(r2);
    s.half_extents.setConstant(r);
    double sum = 0;
    for (const Eigen::Vector3d& p : pts) sum += std::pow((p - s.centre).norm() - r, 2);
    s.rms = std::sqrt(sum / pts.size());
  } else if (kind == ShapeKind::kCylinder) {
    // Standing (axis vertical) or lying (axis along the points' longest spread): the better
    // circle in the plane across the axis wins; standing is preferred when both fit.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : pts) mean += p;
    mean /= pts.size();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d lying_axis = eig.eigenvectors().col(2);
    lying_axis.z() = 0;  // a lying cylinder's axis is horizontal
    const bool can_lie = lying_axis.norm() > 0.3;
    if (can_lie) lying_axis.normalize();
    struct Fit {
      Eigen::Vector3d axis, u, v;
      Eigen::Vector2d c;
      double r = 0, rms = 1e9;
      bool ok = false;
    };
    // The circle is fitted to the mantle only: cap points (normals along the axis) project
    // inside it and would shrink it.
    auto fit_axis = [&](const Eigen::Vector3d& axis) {
      Fit f;
      f.axis = axis;
      Basis(axis, &f.u, &f.v);
      std::vector<Eigen::Vector2d> q, mantle;
      q.reserve(pts.size());
      mantle.reserve(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        q.emplace_back(pts[i].dot(f.u), pts[i].dot(f.v));
        if (std::abs(pts_n[i].dot(axis)) < 0.7) mantle.push_back(q.back());
      }
      f.ok = FitCircle(mantle.size() >= 20 ? mantle : q, &f.c, &f.r, &f.rms);
      return f;
    };
    const Fit standing = fit_axis(Eigen::Vector3d::UnitZ());
    Fit lying;
    if (can_lie) lying = fit_axis(lying_axis);
    const bool use_standing =
        standing.ok && (standing.rms <= params.max_rms || !lying.ok || standing.rms <= lying.rms);
    const Fit& f = use_standing ? standing : lying;
    if (!f.ok) return Fail(why, "cylinder fit is degenerate");
    double t_lo = 1e9, t_hi = -1e9;
    for (const Eigen::Vector3d& p : pts) {
      t_lo = std::min(t_lo, p.dot(f.axis));
      t_hi = std::max(t_hi, p.dot(f.axis));
    }
    if (use_standing) t_lo = Bottom(t_lo, support);
    s.R_WS.col(0) = f.u;
    s.R_WS.col(1) = f.v;
    s.R_WS.col(2) = f.axis;
    s.centre = f.c.x() * f.u + f.c.y() * f.v + 0.5 * (t_lo + t_hi) * f.axis;
    s.half_extents = Eigen::Vector3d(f.r, f.r, 0.5 * (t_hi - t_lo));
    s.rms = f.rms;
  } else {
    // A box resting on a face: the yaw of the smallest rectangle around the footprint.
    auto area_at = [&](double yaw, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
      const Eigen::Vector2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
      lo->setConstant(1e9);
      hi->setConstant(-1e9);
      for (const Eigen::Vector3d& p : pts) {
        const Eigen::Vector2d q(p.head<2>().dot(ex), p.head<2>().dot(ey));
        *lo = lo->cwiseMin(q);
        *hi = hi->cwiseMax(q);
      }
      return (hi->x() - lo->x()) * (hi->y() - lo->y());
    };
    Eigen::Vector2d lo, hi;
    double best_yaw = 0, best_area = 1e18;
    for (int k = 0; k < 90; ++k) {
      const double yaw = k * M_PI / 180.0;
      const double a = area_at(yaw, &lo, &hi);
      if (a < best_area) best_area = a, best_yaw = yaw;
    }
    for (int k = -10; k <= 10; ++k) {
      const double yaw = best_yaw + k * 0.1 * M_PI / 180.0;
      const double a = area_at(yaw, &lo, &hi);
      if (a < best_area) best_area = a, best_yaw = yaw;
    }
    area_at(best_yaw, &lo, &hi);
    std::vector<double> zs;
    zs.reserve(pts.size());
    for (const Eigen::Vector3d& p : pts) zs.push_back(p.z());
    const double top = Quantile(zs, 0.98);
    const double bottom = Bottom(lowest, support);
    const Eigen::Vector2d ex(std::cos(best_yaw), std::sin(best_yaw));
    const Eigen::Vector2d ey(-std::sin(best_yaw), std::cos(best_yaw));
    const Eigen::Vector2d mid = 0.5 * (lo + hi);
    s.R_WS.col(0) = Eigen::Vector3d(ex.x(), ex.y(), 0);
    s.R_WS.col(1) = Eigen::Vector3d(ey.x(), ey.y(), 0);
    s.R_WS.col(2) = Eigen::Vector3d::UnitZ();
    const Eigen::Vector2d c_xy = mid.x() * ex + mid.y() * ey;
    s.centre = Eigen::Vector3d(c_xy.x(), c_xy.y(), 0.5 * (top + bottom));
    s.half_extents =
        Eigen::Vector3d(0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y()), 0.5 * (top - bottom));
    double sum = 0;
    for (const Eigen::Vector3d& p : pts) sum += std::pow(s.SignedDistance(p), 2);
    s.rms = std::sqrt(sum / pts.size());
  }
  if (!s.centre.allFinite() || !s.half_extents.allFinite())
    return Fail(why, "shape fit is not finite");
  if (s.rms > params.max_rms)
    return Fail(why, Format("fit residual %.4f m above max_rms %.4f m", s.rms, params.max_rms));
  const double smallest = s.half_extents.minCoeff(), largest = s.half_extents.maxCoeff();
  if (smallest < params.min_size || largest > params.max_size)
    return Fail(
        why, Format("fitted size %.3f..%.3f m outside %.3f..", smallest, largest, params.min_size) +
                 Format("%.3f m", params.max_size));
  *out = s;
  return true;
}

}  // namespace quadsag::grasping::internal
