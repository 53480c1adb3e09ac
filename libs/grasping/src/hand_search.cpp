#include "hand_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadsag::grasping::internal {
namespace {

// Lowest world z of a box (centre c, half extents h in G) under rotation R and origin o.
double LowestZ(const Eigen::Matrix3d& R, const Eigen::Vector3d& o, const Eigen::Vector3d& c,
               const Eigen::Vector3d& h) {
  const Eigen::RowVector3d row = R.row(2);
  return o.z() + row.dot(c) - row.cwiseAbs().dot(h);
}

}  // namespace

bool ApproachReachable(const Eigen::Vector3d& approach, const Eigen::Vector3d& p_W_object,
                       const Eigen::Vector3d& p_W_robot, const CheckParams& checks) {
  if (approach.z() > checks.max_approach_up) return false;
  Eigen::Vector3d away = p_W_object - p_W_robot;
  away.z() = 0;
  return away.norm() <= 1e-6 || approach.dot(away.normalized()) >= checks.min_approach_away;
}

Reject HandSearch::CheckPose(const ProcessedCloud& cloud, const SearchContext& ctx,
                             const Eigen::Vector3d& p_W_tcp, const Eigen::Matrix3d& R_WG,
                             double sweep, const FittedShape& shape, double shape_clearance,
                             int* points_between) {
  const HandGeometry& hand = *ctx.hand;
  const CheckParams& checks = ctx.params->checks;
  const GroundParams& ground = ctx.params->ground;
  *points_between = 0;
  const Eigen::Vector3d approach = R_WG.col(0);
  if (!ApproachReachable(approach, shape.centre, ctx.p_W_robot, checks)) return Reject::kReach;

  const double half_width = hand.finger_half_width;
  const double half_stroke = 0.5 * hand.stroke;
  const double finger_outer = half_stroke + hand.finger_thickness;
  const double clearance = checks.palm_clearance;
  // A point at G x collides with a part spanning [x_min, x_max] at the slides s with
  // x - s in that span; the path covers the slides [-sweep, 0].
  auto on_path = [&](double x, double x_min, double x_max) {
    return x - x_max <= 0.0 && x - x_min >= -sweep;
  };
  auto hits = [&](const Eigen::Vector3d& q) {
    const double ay = std::abs(q.y()), az = std::abs(q.z());
    if (az <= half_width && ay >= half_stroke && ay <= finger_outer &&
        on_path(q.x(), hand.finger_x_min, hand.finger_x_max))
      return true;
    return ay <= hand.palm_half_y + clearance && az <= hand.palm_half_z + clearance &&
           on_path(q.x(), hand.palm_x_min, hand.palm_x_max + clearance);
  };
  const Eigen::Matrix3d Rt = R_WG.transpose();
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3d q = Rt * (cloud.points.col(i).cast<double>() - p_W_tcp);
    if (hits(q)) return Reject::kCollision;
    if (std::abs(q.z()) <= half_width && std::abs(q.y()) < half_stroke && q.x() >= hand.pad_x_min &&
        q.x() <= hand.pad_x_max)
      ++*points_between;
  }
  for (Eigen::Index i = 0; i < cloud.obstacles.cols(); ++i)
    if (hits(Rt * (cloud.obstacles.col(i).cast<double>() - p_W_tcp))) return Reject::kCollision;

  // Ground and support: the lowest corner of the fingers and palm over the path (linear in s).
  const double fy = half_stroke + 0.5 * hand.finger_thickness;
  const Eigen::Vector3d finger_half(0.5 * (hand.finger_x_max - hand.finger_x_min),
                                    0.5 * hand.finger_thickness, half_width);
  const double finger_cx = 0.5 * (hand.finger_x_max + hand.finger_x_min);
  const Eigen::Vector3d palm_half(0.5 * (hand.palm_x_max - hand.palm_x_min), hand.palm_half_y,
                                  hand.palm_half_z);
  const double palm_cx = 0.5 * (hand.palm_x_max + hand.palm_x_min);
  const double lowest = std::min({LowestZ(R_WG, p_W_tcp, {finger_cx, fy, 0}, finger_half),
                                  LowestZ(R_WG, p_W_tcp, {finger_cx, -fy, 0}, finger_half),
                                  LowestZ(R_WG, p_W_tcp, {palm_cx, 0, 0}, palm_half)});
  const double lowest_on_path = lowest + std::min(0.0, -sweep * approach.z());
  const double floor =
      std::max(ground.enabled ? ground.height : -1e9, shape.support_z) + ground.hand_margin;
  if (lowest_on_path < floor) return Reject::kCollision;

  // The whole shape, hidden half included: sample the fingers' and the palm's boxes.
  const double step = 0.01;
  const int slides = std::max(1, static_cast<int>(std::ceil(sweep / step))) + 1;
  for (int k = 0; k < slides; ++k) {
    const double s = -sweep + sweep * k / std::max(1, slides - 1);
    for (int side = -1; side <= 1; side += 2) {
      for (int ix = 0; ix <= 4; ++ix) {
        for (int iy = 0; iy <= 1; ++iy) {
          for (int iz = -1; iz <= 1; ++iz) {
            const Eigen::Vector3d q(
                s + hand.finger_x_min + (hand.finger_x_max - hand.finger_x_min) * ix / 4.0,
                side * (half_stroke + hand.finger_thickness * iy), iz * half_width);
            if (shape.SignedDistance(p_W_tcp + R_WG * q) < shape_clearance)
              return Reject::kCollision;
          }
        }
      }
    }
    for (int iy = -2; iy <= 2; ++iy) {
      for (int iz = -2; iz <= 2; ++iz) {
        const Eigen::Vector3d q(s + hand.palm_x_max, hand.palm_half_y * iy / 2.0,
                                hand.palm_half_z * iz / 2.0);
        if (shape.SignedDistance(p_W_tcp + R_WG * q) < shape_clearance) return Reject::kCollision;
      }
    }
  }
  if (*points_between < checks.min_points_between) return Reject::kFewPoints;
  return Reject::kNone;
}

Reject HandSearch::Evaluate(const ProcessedCloud& cloud, const SearchContext& ctx,
                            const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WG,
                            double slide_min, double slide_step, int num_slides, HandCandidate* out,
                            double* width_estimate, std::vector<Contact>* contacts) {
  const HandGeometry& hand = *ctx.hand;
  const CheckParams& checks = ctx.params->checks;
  const GroundParams& ground = ctx.params->ground;
  *width_estimate = 0;

  // Reach first: it depends on the orientation only.
  const Eigen::Vector3d approach = R_WG.col(0);
  if (!ApproachReachable(approach, origin, ctx.p_W_robot, checks)) return Reject::kReach;
  Eigen::Vector3d away = origin - ctx.p_W_robot;
  away.z() = 0;

  // Points in G (before re-centring and sliding).
  const Eigen::Matrix3f Rt = R_WG.transpose().cast<float>();
  const Eigen::Vector3f o = origin.cast<float>();
  local_obj_.resize(3, cloud.points.cols());
  local_obj_.noalias() = Rt * (cloud.points.colwise() - o);
  local_obs_.resize(3, cloud.obstacles.cols());
  if (cloud.obstacles.cols() > 0) local_obs_.noalias() = Rt * (cloud.obstacles.colwise() - o);

  const float half_width = static_cast<float>(hand.finger_half_width);
  const float half_stroke = static_cast<float>(0.5 * hand.stroke);
  const double slide_max = slide_min + slide_step * (num_slides - 1);

  // Re-centre along y on the object in the finger slab over the whole slide range.
  {
    const float x_lo = static_cast<float>(slide_min + hand.pad_x_min);
    const float x_hi = static_cast<float>(slide_max + hand.pad_x_max);
    float y_lo = std::numeric_limits<float>::max(), y_hi = std::numeric_limits<float>::lowest();
    const float y_limit = static_cast<float>(hand.stroke);
    for (Eigen::Index i = 0; i < local_obj_.cols(); ++i) {
      const float x = local_obj_(0, i), y = local_obj_(1, i), z = local_obj_(2, i);
      if (std::abs(z) > half_width || x < x_lo || x > x_hi || std::abs(y) > y_limit) continue;
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
    if (y_lo > y_hi) return Reject::kFewPoints;
    *width_estimate = y_hi - y_lo;
    // An extent that reaches the search limit may be wider still.
    if (*width_estimate + 2 * checks.width_clearance > hand.stroke) return Reject::kTooWide;
    const float y_centre = 0.5f * (y_lo + y_hi);
    local_obj_.row(1).array() -= y_centre;
    if (local_obs_.cols() > 0) local_obs_.row(1).array() -= y_centre;
    out->p_W_tcp = origin + R_WG.col(1) * y_centre;
  }
  const Eigen::Vector3d tcp0 = out->p_W_tcp;

  // Slide intervals: a point at x forbids slides s with x - s inside a hand part.
  collide_diff_.assign(num_slides + 1, 0);
  between_diff_.assign(num_slides + 1, 0);
  auto mark = [&](std::vector<int>& diff, double s_lo, double s_hi) {
    int k_lo = static_cast<int>(std::ceil((s_lo - slide_min) / slide_step - 1e-9));
    int k_hi = static_cast<int>(std::floor((s_hi - slide_min) / slide_step + 1e-9));
    if (num_slides == 1) {  // a single pose: inside or not
      k_lo = (s_lo <= slide_min && slide_min <= s_hi) ? 0 : 1;
      k_hi = 0;
    }
    k_lo = std::max(k_lo, 0);
    k_hi = std::min(k_hi, num_slides - 1);
    if (k_lo > k_hi) return;
    ++diff[k_lo];
    --diff[k_hi + 1];
  };
  const float finger_outer = half_stroke + static_cast<float>(hand.finger_thickness);
  const double clearance = checks.palm_clearance;
  const float palm_y = static_cast<float>(hand.palm_half_y + clearance);
  const float palm_z = static_cast<float>(hand.palm_half_z + clearance);
  auto collide = [&](float x, float y, float z) {
    const float ay = std::abs(y), az = std::abs(z);
    if (az <= half_width && ay >= half_stroke && ay <= finger_outer)
      mark(collide_diff_, x - hand.finger_x_max, x - hand.finger_x_min);
    if (ay <= palm_y && az <= palm_z)
      mark(collide_diff_, x - hand.palm_x_max - clearance, x - hand.palm_x_min);
  };
  for (Eigen::Index i = 0; i < local_obj_.cols(); ++i) {
    const float x = local_obj_(0, i), y = local_obj_(1, i), z = local_obj_(2, i);
    collide(x, y, z);
    if (std::abs(z) <= half_width && std::abs(y) < half_stroke)
      mark(between_diff_, x - hand.pad_x_max, x - hand.pad_x_min);
  }
  for (Eigen::Index i = 0; i < local_obs_.cols(); ++i)
    collide(local_obs_(0, i), local_obs_(1, i), local_obs_(2, i));

  // Ground: the lowest corner of the fingers and palm, per slide.
  double lowest = std::numeric_limits<double>::max();
  if (ground.enabled) {
    const double fy = 0.5 * hand.stroke + 0.5 * hand.finger_thickness;
    const Eigen::Vector3d finger_half(0.5 * (hand.finger_x_max - hand.finger_x_min),
                                      0.5 * hand.finger_thickness, hand.finger_half_width);
    const double finger_cx = 0.5 * (hand.finger_x_max + hand.finger_x_min);
    const Eigen::Vector3d palm_half(0.5 * (hand.palm_x_max - hand.palm_x_min), hand.palm_half_y,
                                    hand.palm_half_z);
    const double palm_cx = 0.5 * (hand.palm_x_max + hand.palm_x_min);
    lowest = std::min({LowestZ(R_WG, tcp0, {finger_cx, fy, 0}, finger_half),
                       LowestZ(R_WG, tcp0, {finger_cx, -fy, 0}, finger_half),
                       LowestZ(R_WG, tcp0, {palm_cx, 0, 0}, palm_half)});
  }
  const double ground_limit = ground.height + ground.hand_margin;

  // Free slides with enough support, deepest first (as GPD: the fingers enclose the most and
  // the pads reach the object's widest part rather than its near surface).
  int free_slides[256];
  int between_at[256];
  int num_free = 0;
  bool any_free = false;
  int collisions = 0, between = 0;
  for (int k = 0; k < num_slides && k < 256; ++k) {
    collisions += collide_diff_[k];
    between += between_diff_[k];
    const double s = slide_min + k * slide_step;
    if (collisions > 0) continue;
    if (ground.enabled && lowest + s * approach.z() < ground_limit) continue;
    any_free = true;
    if (between < checks.min_points_between) continue;
    between_at[num_free] = between;
    free_slides[num_free++] = k;
  }
  if (!any_free) return Reject::kCollision;
  if (num_free == 0) return Reject::kFewPoints;
  for (int f = num_free - 1; f >= 0; --f) {
    const double slide = slide_min + free_slides[f] * slide_step;
    if (Antipodal(cloud, ctx, R_WG, tcp0 + approach * slide, slide, out, contacts)) {
      out->p_W_tcp = tcp0 + approach * slide;
      out->R_WG = R_WG;
      out->points_between = between_at[f];
      // Score: antipodal quality first, then support between the fingers, then a preference
      // for approaching away from the robot (the arm reaches that way without folding back).
      const double support =
          std::min(1.0, between_at[f] / (4.0 * std::max(1, checks.min_points_between)));
      const double away_alignment = away.norm() > 1e-6 ? approach.dot(away.normalized()) : 0.0;
      out->score = 0.6 * out->antipodal + 0.25 * support + 0.15 * (0.5 + 0.5 * away_alignment);
      return Reject::kNone;
    }
  }
  return Reject::kAntipodal;
}

bool HandSearch::Antipodal(const ProcessedCloud& cloud, const SearchContext& ctx,
                           const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_W_tcp,
                           double slide, HandCandidate* out, std::vector<Contact>* contacts) {
  const HandGeometry& hand = *ctx.hand;
  const CheckParams& checks = ctx.params->checks;
  const float half_width = static_cast<float>(hand.finger_half_width);
  const float half_stroke = static_cast<float>(0.5 * hand.stroke);
  const Eigen::Vector3d closing = R_WG.col(1);
  between_points_.clear();
  float y_lo = std::numeric_limits<float>::max(), y_hi = std::numeric_limits<float>::lowest();
  // Width and contacts over the whole finger length: what the closing fingers meet.
  const float reach_lo = static_cast<float>(slide + hand.finger_x_min);
  const float reach_hi = static_cast<float>(slide + hand.finger_x_max);
  for (Eigen::Index i = 0; i < local_obj_.cols(); ++i) {
    const float x = local_obj_(0, i), y = local_obj_(1, i), z = local_obj_(2, i);
    if (std::abs(z) > half_width || std::abs(y) >= half_stroke || x < reach_lo || x > reach_hi)
      continue;
    between_points_.push_back(static_cast<int>(i));
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  }
  if (between_points_.empty()) return false;
  out->width = std::min<double>(y_hi - y_lo, hand.stroke);

  const double cos_cone = std::cos(std::atan(checks.friction_coefficient));
  const float band = static_cast<float>(checks.contact_band);
  const Eigen::Vector3d to_camera = (ctx.p_W_camera - p_W_tcp).normalized();
  int in_cone[2] = {0, 0}, total[2] = {0, 0};
  double facing_camera[2] = {0, 0};  // sum of |n . view ray| over a side's contacts
  double across[2] = {0, 0};         // sum of |n . closing|
  double alignment_sum[2] = {0, 0};  // 1 along the closing axis, 0 at the cone's edge
  if (contacts) contacts->clear();
  for (const int i : between_points_) {
    const float y = local_obj_(1, i);
    int side = -1;
    if (y <= y_lo + band)
      side = 0;
    else if (y >= y_hi - band)
      side = 1;
    if (side < 0) continue;
    const Eigen::Vector3d n = cloud.normals.col(i).cast<double>();
    const Eigen::Vector3d p = cloud.points.col(i).cast<double>();
    facing_camera[side] += std::abs(n.dot((p - ctx.p_W_camera).normalized()));
    across[side] += std::abs(n.dot(closing));
    const double outward = side == 0 ? -n.dot(closing) : n.dot(closing);
    ++total[side];
    alignment_sum[side] += std::max(0.0, (outward - cos_cone) / (1.0 - cos_cone));
    if (outward >= cos_cone) {
      ++in_cone[side];
      if (contacts) contacts->push_back({p, n, side == 0 ? -1 : 1});
    }
  }
  bool observed[2], assumed[2];
  double alignment[2];
  for (int side = 0; side < 2; ++side) {
    const double fraction = total[side] > 0 ? double(in_cone[side]) / total[side] : 0.0;
    alignment[side] = total[side] > 0 ? alignment_sum[side] / total[side] : 0.0;
    observed[side] = fraction >= checks.min_contact_fraction;
    // A surface facing away from the camera is invisible; its contact is assumed, but only
    // when the visible part ends at an edge: its last points lie on a face across the closing
    // axis that still faces the camera (a box's top face at its far edge). Where it ends at a
    // silhouette (the view ray grazes the surface, as on a cylinder) the object goes on out of
    // sight and its width there is unknown.
    const double outward_dot_camera = (side == 0 ? -1.0 : 1.0) * closing.dot(to_camera);
    const bool ends_at_edge = total[side] > 0 &&
                              facing_camera[side] / total[side] > checks.min_edge_facing &&
                              across[side] / total[side] < 0.5;
    assumed[side] = !observed[side] && outward_dot_camera < 0.1 && ends_at_edge;
  }
  // Two bands that overlap are one surface, not two contacts.
  if (y_hi - y_lo <= 2 * band) return false;
  if (!((observed[0] && (observed[1] || assumed[1])) || (observed[1] && assumed[0]))) return false;
  out->left_observed = observed[0];
  out->right_observed = observed[1];
  // Both contacts seen always rank above one seen and one assumed.
  out->antipodal = observed[0] && observed[1] ? 0.5 + 0.25 * (alignment[0] + alignment[1])
                                              : 0.5 * checks.occluded_side_quality *
                                                    (observed[0] ? alignment[0] : alignment[1]);
  return true;
}

}  // namespace quadsag::grasping::internal
