#include "quadsag/grasping/grasp_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "cloud_processing.hpp"
#include "depth_cloud.hpp"
#include "hand_search.hpp"
#include "refine.hpp"
#include "shape_fit.hpp"
#include "shape_grasps.hpp"

namespace quadsag::grasping {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Orientation {
  Eigen::Vector3d origin;
  Eigen::Matrix3d R_WG;
};

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // The hand is symmetric under a half turn about its approach: compare with both.
  const Eigen::Matrix3d flip = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const double direct = Eigen::AngleAxisd(a.transpose() * b).angle();
  const double flipped = Eigen::AngleAxisd(a.transpose() * b * flip).angle();
  return std::min(direct, flipped);
}

double Linspace(double lo, double hi, int count, int i) {
  return count <= 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (count - 1);
}

}  // namespace

struct GraspGenerator::Impl {
  internal::DepthCropper cropper;
  internal::FrameCloud frame_cloud;
  internal::CloudProcessor processor;
  internal::ProcessedCloud cloud;
  internal::HandSearch search;
  std::vector<int> indices;
  std::vector<int> samples;
  std::vector<internal::LocalFrame> frames;
  std::vector<Orientation> orientations;
  std::vector<internal::HandCandidate> candidates;
  std::vector<internal::Contact> contacts;
  std::vector<Eigen::Vector3f> finite_points;
  std::vector<Eigen::Vector3f> no_obstacles;
  std::vector<internal::ShapeGrasp> shape_poses;
  std::vector<internal::HandCandidate> shape_candidates;
  std::mt19937 rng;
};

GraspGenerator::GraspGenerator(const HandGeometry& hand)
    : hand_(hand), impl_(std::make_unique<Impl>()) {}
GraspGenerator::~GraspGenerator() = default;

std::unique_ptr<GraspGenerator> GraspGenerator::Create(const HandGeometry& hand,
                                                       std::string* error) {
  if (!hand.IsValid(error)) return nullptr;
  return std::unique_ptr<GraspGenerator>(new GraspGenerator(hand));
}

GraspResult GraspGenerator::Generate(const camera_frame_t& frame, const Box& box,
                                     const GraspParams& params) {
  GraspResult result;
  Generate(frame, box, params, &result);
  return result;
}

namespace {

void Reset(GraspResult* r) {
  r->success = false;
  r->failure_reason.clear();
  r->grasps.clear();
  r->timings = GraspTimings{};
  r->stats = GraspStats{};
}

// Narrowest extent of the cloud across the viewing direction (the visible silhouette's width),
// over 36 directions in the plane normal to the camera ray.
double SilhouetteWidth(const Eigen::Matrix3Xf& points, const Eigen::Vector3d& p_W_camera) {
  if (points.cols() == 0) return 0;
  const Eigen::Vector3d centroid = points.rowwise().mean().cast<double>();
  const Eigen::Vector3d view = (centroid - p_W_camera).normalized();
  Eigen::Vector3d u = view.unitOrthogonal();
  const Eigen::Vector3d v = view.cross(u);
  double narrowest = std::numeric_limits<double>::max();
  for (int k = 0; k < 36; ++k) {
    const double a = M_PI * k / 36;
    const Eigen::Vector3f d = (std::cos(a) * u + std::sin(a) * v).cast<float>();
    const Eigen::VectorXf proj = d.transpose() * points;
    narrowest = std::min<double>(narrowest, proj.maxCoeff() - proj.minCoeff());
  }
  return narrowest;
}

int MaxGrasps(const GraspParams& params) {
  return params.max_grasps_override > 0 ? params.max_grasps_override : params.output.max_grasps;
}

// Model-based candidates: the class's shape fitted to the view, poses placed on it, each checked
// along its path from the pre-grasp; best first. Empty (with *why) when the class has no shape
// or the fit fails.
void ShapeCandidates(internal::HandSearch& search, const internal::ProcessedCloud& cloud,
                     const internal::SearchContext& ctx, const HandGeometry& hand,
                     const GraspParams& params, std::vector<internal::ShapeGrasp>* poses,
                     std::vector<internal::HandCandidate>* out, GraspStats* stats,
                     std::string* why) {
  out->clear();
  why->clear();
  const auto it = params.shapes.class_shapes.find(params.target_class);
  if (params.target_class.empty() || it == params.shapes.class_shapes.end()) return;
  ShapeKind kind = ShapeKind::kSphere;
  if (!ShapeKindFromString(it->second, &kind)) return;  // refused by IsValid
  internal::FittedShape shape;
  const double ground_z = params.ground.enabled ? params.ground.height : -1e9;
  if (!internal::FitShape(kind, cloud.points, cloud.normals, ground_z, params.shapes, &shape, why))
    return;
  stats->shape_fitted = true;
  stats->shape_rms = shape.rms;
  stats->shape_centre = shape.centre;
  stats->shape_half_extents = shape.half_extents;
  poses->clear();
  internal::ShapeGrasps(shape, hand, params.shapes, ctx.p_W_robot, poses);
  const double half_stroke = 0.5 * hand.stroke;
  for (const internal::ShapeGrasp& g : *poses) {
    ++stats->shape_poses;
    if (g.width + 2 * params.shapes.width_clearance > hand.stroke + 1e-9) {
      ++stats->rejected_too_wide;
      continue;
    }
    const double margin = half_stroke - 0.5 * g.width;
    const double clearance = std::min(params.shapes.path_clearance, std::max(0.5 * margin, 0.001));
    // Backed off along the approach in small steps when the palm meets the shape's top.
    for (int k = 0; k <= 4; ++k) {
      const Eigen::Vector3d tcp = g.p_W_tcp - g.R_WG.col(0) * (0.004 * k);
      int between = 0;
      const internal::Reject r = search.CheckPose(
          cloud, ctx, tcp, g.R_WG, params.output.pregrasp_distance, shape, clearance, &between);
      if (r == internal::Reject::kNone) {
        internal::HandCandidate c;
        c.R_WG = g.R_WG;
        c.p_W_tcp = tcp;
        c.width = g.width;
        c.points_between = between;
        c.antipodal = 1.0;  // by the model: the closing axis is a symmetry axis of the shape
        const double room = std::min(1.0, margin / 0.02);
        c.score = std::min(1.0, 0.6 * g.preference + 0.4 * room - 0.02 * k);
        out->push_back(c);
        break;
      }
      if (r != internal::Reject::kCollision || k == 4) {
        if (r == internal::Reject::kReach)
          ++stats->rejected_reach;
        else if (r == internal::Reject::kFewPoints)
          ++stats->rejected_few_points;
        else
          ++stats->rejected_collision;
        break;
      }
    }
  }
  std::stable_sort(out->begin(), out->end(),
                   [](const auto& a, const auto& b) { return a.score > b.score; });
  stats->shape_valid = static_cast<int>(out->size());
  if (out->empty()) *why = "no shape grasp is collision-free and reachable";
}

// Appends the model-based candidates (up to the grasp count) to the result.
void EmitShapeGrasps(const std::vector<internal::HandCandidate>& candidates,
                     const GraspParams& params, GraspResult* result) {
  for (const internal::HandCandidate& c : candidates) {
    if (static_cast<int>(result->grasps.size()) >= MaxGrasps(params)) break;
    Grasp g;
    g.p_W_tcp = c.p_W_tcp;
    g.quat_WG = Eigen::Quaterniond(c.R_WG).normalized();
    if (g.quat_WG.w() < 0) g.quat_WG.coeffs() *= -1.0;
    g.p_W_pregrasp = c.p_W_tcp - c.R_WG.col(0) * params.output.pregrasp_distance;
    g.width = c.width;
    g.score = c.score;
    g.antipodal_quality = c.antipodal;
    g.points_between = c.points_between;
    g.from_shape = true;
    result->grasps.push_back(g);
  }
}

}  // namespace

void GraspGenerator::Generate(const camera_frame_t& frame, const Box& box,
                              const GraspParams& params, GraspResult* result) {
  Reset(result);
  const auto start = Clock::now();
  std::string why;
  if (!params.IsValid(&why)) {
    result->failure_reason = "invalid parameters: " + why;
    return;
  }
  Impl& s = *impl_;
  const bool ok = s.cropper.Extract(frame, box, params.crop, params.ground, &s.frame_cloud,
                                    &result->stats, &result->failure_reason);
  result->timings.cloud_ms = MsSince(start);
  if (!ok) {
    result->timings.total_ms = MsSince(start);
    return;
  }
  const Eigen::Vector3d p_W_robot =
      params.has_robot_position ? params.p_W_robot : s.frame_cloud.p_W_robot;
  Run(s.frame_cloud.object_W, s.frame_cloud.obstacles_W, s.frame_cloud.p_W_camera, p_W_robot,
      params, result);
  result->timings.total_ms = MsSince(start);
}

void GraspGenerator::GenerateFromCloud(const std::vector<Eigen::Vector3f>& points_W,
                                       const Eigen::Vector3d& p_W_camera, const GraspParams& params,
                                       GraspResult* result) {
  Reset(result);
  const auto start = Clock::now();
  std::string why;
  if (!params.IsValid(&why)) {
    result->failure_reason = "invalid parameters: " + why;
    return;
  }
  if (!p_W_camera.allFinite()) {
    result->failure_reason = "camera position is not finite";
    return;
  }
  Impl& s = *impl_;
  if (points_W.empty()) {
    result->failure_reason = "empty cloud";
    return;
  }
  s.finite_points.clear();
  for (const Eigen::Vector3f& p : points_W) {
    if (!p.allFinite()) {
      ++result->stats.dropped_non_finite;
      continue;
    }
    if (params.ground.enabled &&
        p.z() < static_cast<float>(params.ground.height + params.ground.point_margin))
      continue;
    s.finite_points.push_back(p);
  }
  result->stats.object_points = static_cast<int>(s.finite_points.size());
  if (s.finite_points.empty()) {
    result->failure_reason = result->stats.dropped_non_finite > 0
                                 ? "no finite point in the cloud (" +
                                       std::to_string(result->stats.dropped_non_finite) +
                                       " NaN or infinite)"
                                 : "no point above the ground in the cloud";
    return;
  }
  if (static_cast<int>(s.finite_points.size()) < params.crop.min_object_points) {
    result->failure_reason = "too few finite points in the cloud (" +
                             std::to_string(s.finite_points.size()) + " < " +
                             std::to_string(params.crop.min_object_points) + ")";
    return;
  }
  result->timings.cloud_ms = MsSince(start);
  const Eigen::Vector3d p_W_robot = params.has_robot_position ? params.p_W_robot : p_W_camera;
  s.no_obstacles.clear();
  Run(s.finite_points, s.no_obstacles, p_W_camera, p_W_robot, params, result);
  result->timings.total_ms = MsSince(start);
}

void GraspGenerator::Run(const std::vector<Eigen::Vector3f>& object_W,
                         const std::vector<Eigen::Vector3f>& obstacles_W,
                         const Eigen::Vector3d& p_W_camera, const Eigen::Vector3d& p_W_robot,
                         const GraspParams& params, GraspResult* result) {
  Impl& s = *impl_;
  GraspStats& stats = result->stats;
  GraspTimings& t = result->timings;
  if (!s.processor.Process(object_W, obstacles_W, p_W_camera, params.filter, params.normals,
                           params.crop.min_object_points, &s.cloud, &t.filter_ms, &t.normals_ms,
                           &result->failure_reason))
    return;
  const int n = static_cast<int>(s.cloud.points.cols());
  stats.filtered_points = n;
  stats.min_object_width = SilhouetteWidth(s.cloud.points, p_W_camera);

  internal::SearchContext ctx;
  ctx.hand = &hand_;
  ctx.params = &params;
  ctx.p_W_camera = p_W_camera;
  ctx.p_W_robot = p_W_robot;
  std::string shape_why;
  ShapeCandidates(s.search, s.cloud, ctx, hand_, params, &s.shape_poses, &s.shape_candidates,
                  &stats, &shape_why);
  const bool have_shape_grasps = !s.shape_candidates.empty();

  // A box seen across its diagonal looks wider than its faces are apart: allow a margin.
  if (have_shape_grasps) {
    // The fitted shape decided; the view-only candidates below only add fallbacks.
  } else if (params.checks.refuse_wide_silhouette &&
             stats.min_object_width > hand_.stroke + params.checks.wide_silhouette_margin) {
    char text[160];
    std::snprintf(text, sizeof(text), "object wider than the stroke (%.3f m > %.3f m)",
                  stats.min_object_width, hand_.stroke);
    result->failure_reason = text;
    return;
  }

  // Samples: a seeded partial shuffle, so a request is reproducible.
  auto phase = Clock::now();
  const CandidateParams& cp = params.candidates;
  s.indices.resize(n);
  std::iota(s.indices.begin(), s.indices.end(), 0);
  s.rng.seed(cp.seed);
  const int num_samples = std::min(cp.num_samples, n);
  for (int i = 0; i < num_samples; ++i) {
    std::uniform_int_distribution<int> pick(i, n - 1);
    std::swap(s.indices[i], s.indices[pick(s.rng)]);
  }
  s.samples.assign(s.indices.begin(), s.indices.begin() + num_samples);
  stats.samples = num_samples;
  s.processor.Frames(s.cloud, s.samples, params.normals.frame_radius, &s.frames);

  s.orientations.clear();
  s.orientations.reserve(static_cast<std::size_t>(num_samples) *
                         (cp.normal_rotations + cp.face_approaches));
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d down(0, 0, -1);
  for (const internal::LocalFrame& f : s.frames) {
    // GPD family: approach against the normal, turned about the curvature axis; fingers across
    // the curvature (a cylinder is closed across its axis).
    for (int i = 0; i < cp.normal_rotations; ++i) {
      const double a = Linspace(-cp.max_normal_rotation_deg, cp.max_normal_rotation_deg,
                                cp.normal_rotations, i) *
                       deg;
      const Eigen::Vector3d approach = Eigen::AngleAxisd(a, f.axis) * (-f.normal);
      s.orientations.push_back({f.point, internal::GripperFrame(approach, f.axis.cross(approach))});
    }
    // Face family: close along the normal (fingers on this face and the one opposite it);
    // approaches in the plane normal to it, starting from the most downward one.
    Eigen::Vector3d u = down - down.dot(f.normal) * f.normal;
    if (u.norm() < 0.1) u = f.normal.unitOrthogonal();
    u.normalize();
    const Eigen::Vector3d v = f.normal.cross(u);
    for (int i = 0; i < cp.face_approaches; ++i) {
      const double a =
          Linspace(-cp.max_face_approach_deg, cp.max_face_approach_deg, cp.face_approaches, i) *
          deg;
      const Eigen::Vector3d approach = std::cos(a) * u + std::sin(a) * v;
      s.orientations.push_back({f.point, internal::GripperFrame(approach, f.normal)});
    }
  }
  t.candidates_ms = MsSince(phase);

  // Hand search over every orientation.
  phase = Clock::now();
  const int num_slides =
      static_cast<int>(std::floor((cp.slide_max - cp.slide_min) / cp.slide_step + 1e-9)) + 1;
  s.candidates.clear();
  double narrowest_hand = std::numeric_limits<double>::max();
  internal::HandCandidate candidate;
  for (const Orientation& o : s.orientations) {
    double width = 0;
    const internal::Reject r = s.search.Evaluate(s.cloud, ctx, o.origin, o.R_WG, cp.slide_min,
                                                 cp.slide_step, num_slides, &candidate, &width);
    ++stats.hands_evaluated;
    if (width > 0) narrowest_hand = std::min(narrowest_hand, width);
    switch (r) {
      case internal::Reject::kNone:
        s.candidates.push_back(candidate);
        break;
      case internal::Reject::kReach:
        ++stats.rejected_reach;
        break;
      case internal::Reject::kTooWide:
        ++stats.rejected_too_wide;
        break;
      case internal::Reject::kCollision:
        ++stats.rejected_collision;
        break;
      case internal::Reject::kFewPoints:
        ++stats.rejected_few_points;
        break;
      case internal::Reject::kAntipodal:
        ++stats.rejected_antipodal;
        break;
    }
  }
  stats.valid_hands = static_cast<int>(s.candidates.size());
  t.scoring_ms = MsSince(phase);

  if (s.candidates.empty() && have_shape_grasps) {
    EmitShapeGrasps(s.shape_candidates, params, result);
    t.refine_ms = 0;
    result->success = true;
    return;
  }
  if (s.candidates.empty()) {
    const double limit = hand_.stroke - 2 * params.checks.width_clearance;
    char text[400];
    const int evaluated = stats.hands_evaluated - stats.rejected_reach;
    if (stats.min_object_width > limit || (evaluated > 0 && stats.rejected_too_wide == evaluated)) {
      std::snprintf(text, sizeof(text), "object wider than the stroke (%.3f m > %.3f m)",
                    std::max(stats.min_object_width, narrowest_hand < 1e9 ? narrowest_hand : 0.0),
                    hand_.stroke);
      result->failure_reason = text;
      return;
    }
    const char* lead = "no valid candidate";
    if (evaluated == 0)
      lead = "no approach reachable from the robot side";
    else if (stats.rejected_collision >=
             std::max(
                 {stats.rejected_few_points, stats.rejected_antipodal, stats.rejected_too_wide}))
      lead = "no collision-free candidate";
    else if (stats.rejected_antipodal >= stats.rejected_few_points)
      lead = "no antipodal candidate";
    else
      lead = "too few points between the fingers";
    std::snprintf(text, sizeof(text),
                  "%s (%d hands: %d in collision, %d too wide, %d with too few points between "
                  "the fingers, %d not antipodal, %d unreachable)",
                  lead, stats.hands_evaluated, stats.rejected_collision, stats.rejected_too_wide,
                  stats.rejected_few_points, stats.rejected_antipodal, stats.rejected_reach);
    result->failure_reason = text;
    if (!shape_why.empty()) result->failure_reason += "; shape: " + shape_why;
    return;
  }

  // Rank, refine the best, rank again, suppress near-duplicates, keep the top K.
  phase = Clock::now();
  auto by_score = [](const internal::HandCandidate& a, const internal::HandCandidate& b) {
    return a.score > b.score;
  };
  std::sort(s.candidates.begin(), s.candidates.end(), by_score);
  std::vector<bool> refined(s.candidates.size(), false);
  if (params.output.refine) {
    const int count = std::min<int>(params.output.refine_count, s.candidates.size());
    for (int i = 0; i < count; ++i) {
      internal::HandCandidate& c = s.candidates[i];
      double width = 0;
      internal::HandCandidate scratch;
      // The contacts of this candidate, then a rotation that aligns them with the closing axis.
      if (s.search.Evaluate(s.cloud, ctx, c.p_W_tcp, c.R_WG, 0.0, 1.0, 1, &scratch, &width,
                            &s.contacts) != internal::Reject::kNone)
        continue;
      Eigen::Matrix3d R = c.R_WG;
      if (!internal::RefineOrientation(s.contacts, params.output.refine_iterations, &R)) continue;
      if (s.search.Evaluate(s.cloud, ctx, c.p_W_tcp, R, 0.0, 1.0, 1, &scratch, &width) !=
          internal::Reject::kNone)
        continue;
      if (scratch.score + 1e-9 >= c.score) {
        c = scratch;
        refined[i] = true;
      }
    }
    // Keep the refined flag with its candidate through the sort.
    std::vector<std::pair<internal::HandCandidate, bool>> tagged;
    tagged.reserve(s.candidates.size());
    for (std::size_t i = 0; i < s.candidates.size(); ++i)
      tagged.emplace_back(s.candidates[i], refined[i]);
    std::stable_sort(tagged.begin(), tagged.end(),
                     [](const auto& a, const auto& b) { return a.first.score > b.first.score; });
    for (std::size_t i = 0; i < tagged.size(); ++i) {
      s.candidates[i] = tagged[i].first;
      refined[i] = tagged[i].second;
    }
  }

  const int max_grasps = MaxGrasps(params);
  const double nms_angle = params.output.nms_angle_deg * M_PI / 180.0;
  result->grasps.reserve(max_grasps);
  EmitShapeGrasps(s.shape_candidates, params, result);
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    if (static_cast<int>(result->grasps.size()) >= max_grasps) break;
    const internal::HandCandidate& c = s.candidates[i];
    bool duplicate = false;
    for (const Grasp& g : result->grasps) {
      if ((g.p_W_tcp - c.p_W_tcp).norm() < params.output.nms_distance &&
          AngleBetween(g.quat_WG.toRotationMatrix(), c.R_WG) < nms_angle) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) continue;
    Grasp g;
    g.p_W_tcp = c.p_W_tcp;
    g.quat_WG = Eigen::Quaterniond(c.R_WG).normalized();
    if (g.quat_WG.w() < 0) g.quat_WG.coeffs() *= -1.0;  // one sign for one rotation
    g.p_W_pregrasp = c.p_W_tcp - c.R_WG.col(0) * params.output.pregrasp_distance;
    g.width = c.width;
    g.score = c.score;
    g.antipodal_quality = c.antipodal;
    g.points_between = c.points_between;
    g.refined = refined[i];
    result->grasps.push_back(g);
  }
  t.refine_ms = MsSince(phase);
  result->success = true;
}

}  // namespace quadsag::grasping
