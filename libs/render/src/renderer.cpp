#include "quadsag/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "errors.hpp"

namespace quadsag::render {

using internal::Fail;
using internal::Num;

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNoHit = std::numeric_limits<float>::infinity();

bool InUnitInterval(double p) {
  return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}

// ---------------------------------------------------------------------------------------------
// Screen-space bounds. Normalised image coordinates are x/z and y/z in the optical frame.

// Inclusive pixel rectangle; empty when first > last on either axis.
struct PixelRect {
  int u0, u1, v0, v1;
  bool empty() const { return u0 > u1 || v0 > v1; }
};

// Range of a/z over a disc of `radius` centred at (a, z) in a plane through the optical centre.
// The projection of a sphere onto the xz (or yz) plane is such a disc, and x/z does not depend on
// y, so this is the exact x (or y) extent of a sphere's image. Open sides become infinite.
void DiscSlopeBounds(double a, double z, double radius, double* lo, double* hi) {
  const double distance_squared = a * a + z * z;
  if (distance_squared <= radius * radius) {
    *lo = -kInf;
    *hi = kInf;
    return;
  }
  constexpr double kHalfPi = 0.5 * std::numbers::pi;
  const double theta = std::atan2(a, z);
  const double alpha = std::asin(radius / std::sqrt(distance_squared));
  const double lo_angle = theta - alpha;
  const double hi_angle = theta + alpha;
  // Tangents at or past 90 degrees mean the disc reaches behind the camera on that side.
  *lo = (lo_angle <= -kHalfPi || lo_angle >= kHalfPi) ? -kInf : std::tan(lo_angle);
  *hi = (hi_angle >= kHalfPi || hi_angle <= -kHalfPi) ? kInf : std::tan(hi_angle);
}

// Pixels whose centres may fall in [lo, hi] (normalised), with a one-pixel safety margin. A NaN
// bound (from absurdly far poses overflowing) widens to the image edge instead of reaching the
// int cast.
void SlopesToPixels(double lo, double hi, double focal, double centre, int size, int* first,
                    int* last) {
  const double limit = static_cast<double>(size);
  double p_lo = focal * lo + centre;
  double p_hi = focal * hi + centre;
  p_lo = p_lo > -1.0 ? std::min(p_lo, limit) : -1.0;
  p_hi = p_hi < limit ? std::max(p_hi, -1.0) : limit;
  *first = std::max(0, static_cast<int>(std::floor(p_lo)));
  *last = std::min(size - 1, static_cast<int>(std::ceil(p_hi)));
}

// Tighter bounds from the 8 corners of an oriented box (half sizes h about P's origin), valid
// only when every corner is in front of the near plane: then the image of the box is the convex
// hull of the corners' images.
bool BoxSlopeBounds(const Eigen::Isometry3d& X_CP, const Vec3& h, double near_clip, double* x_lo,
                    double* x_hi, double* y_lo, double* y_hi) {
  *x_lo = *y_lo = kInf;
  *x_hi = *y_hi = -kInf;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p_P((corner & 1) ? h.x() : -h.x(), (corner & 2) ? h.y() : -h.y(),
                   (corner & 4) ? h.z() : -h.z());
    const Vec3 p_C = X_CP * p_P;
    if (p_C.z() < near_clip) return false;
    const double x = p_C.x() / p_C.z();
    const double y = p_C.y() / p_C.z();
    *x_lo = std::min(*x_lo, x);
    *x_hi = std::max(*x_hi, x);
    *y_lo = std::min(*y_lo, y);
    *y_hi = std::max(*y_hi, y);
  }
  return true;
}

// Half sizes of the box about P's origin that holds the shape (not used for planes).
Vec3 BoundingHalfSizes(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::kSphere:
      return Vec3::Constant(shape.radius);
    case ShapeType::kBox:
      return shape.half_sizes;
    case ShapeType::kCylinder:
      return Vec3(shape.radius, shape.radius, 0.5 * shape.length);
    case ShapeType::kCapsule:
      return Vec3(shape.radius, shape.radius, 0.5 * shape.length + shape.radius);
    case ShapeType::kGroundPlane:
      break;
  }
  return Vec3::Constant(kInf);
}

// ---------------------------------------------------------------------------------------------
// Ray-shape intersection in the primitive frame P. The ray is o + t d with d = R_PC (x, y, 1), so
// t is the depth z in the optical frame. Each hitter returns the nearest t in [t_min, t_max) and
// the unit outward normal there.

// Smallest root of a t^2 + 2 b t + c = 0 in [t_min, t_max). Range checks throughout are written
// so that NaN (from overflowing, absurd poses) fails them: no NaN ever reaches the z-buffer.
inline bool QuadraticRoot(double a, double b, double c, double t_min, double t_max, double* t) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0) return false;
  const double s = std::sqrt(discriminant);
  double root = (-b - s) / a;
  if (root < t_min) root = (-b + s) / a;  // origin inside (only when the near plane cuts it)
  if (!(root >= t_min && root < t_max)) return false;
  *t = root;
  return true;
}

struct SphereHitter {
  SphereHitter(const Vec3& origin, double radius)
      : o(origin), inv_radius(1.0 / radius), c(origin.squaredNorm() - radius * radius) {}
  bool Hit(const Vec3& d, double t_min, double t_max, double* t, Vec3* n) const {
    if (!QuadraticRoot(d.squaredNorm(), o.dot(d), c, t_min, t_max, t)) return false;
    *n = (o + *t * d) * inv_radius;
    return true;
  }
  Vec3 o;
  double inv_radius;
  double c;
};

struct BoxHitter {
  BoxHitter(const Vec3& origin, const Vec3& half_sizes) : o(origin), h(half_sizes) {}
  bool Hit(const Vec3& d, double t_min, double t_max, double* t, Vec3* n) const {
    double t_enter = -kInf;
    double t_exit = kInf;
    int enter_axis = -1;
    int exit_axis = -1;
    for (int i = 0; i < 3; ++i) {
      // IEEE division: a ray parallel to a slab gives +-inf, which the min/max handle.
      const double inv = 1.0 / d[i];
      double t_a = (-h[i] - o[i]) * inv;
      double t_b = (h[i] - o[i]) * inv;
      if (t_a > t_b) std::swap(t_a, t_b);
      if (t_a > t_enter) {
        t_enter = t_a;
        enter_axis = i;
      }
      if (t_b < t_exit) {
        t_exit = t_b;
        exit_axis = i;
      }
      if (t_enter > t_exit || t_exit < t_min) return false;
    }
    double root = t_enter;
    int axis = enter_axis;
    if (root < t_min) {  // origin inside (only when the near plane cuts the box)
      root = t_exit;
      axis = exit_axis;
    }
    if (!(root >= t_min && root < t_max) || axis < 0) return false;
    *t = root;
    *n = Vec3::Zero();
    (*n)[axis] = d[axis] > 0.0 ? -1.0 : 1.0;  // the face the ray meets, facing the ray
    return true;
  }
  Vec3 o;
  Vec3 h;
};

// Side of a z-aligned cylinder (|z| <= half_length); updates *best and *n when nearer.
inline bool HitCylinderSide(const Vec3& o, const Vec3& d, double c_side, double inv_radius,
                            double half_length, double t_min, double* best, Vec3* n) {
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a <= 0.0) return false;
  const double b = o.x() * d.x() + o.y() * d.y();
  const double discriminant = b * b - a * c_side;
  if (discriminant < 0.0) return false;
  const double s = std::sqrt(discriminant);
  for (const double root : {(-b - s) / a, (-b + s) / a}) {
    if (!(root >= t_min && root < *best)) continue;
    const Vec3 p = o + root * d;
    if (std::abs(p.z()) > half_length) continue;
    *best = root;
    *n = Vec3(p.x() * inv_radius, p.y() * inv_radius, 0.0);
    return true;
  }
  return false;
}

struct CylinderHitter {
  CylinderHitter(const Vec3& origin, double radius, double length)
      : o(origin),
        radius_squared(radius * radius),
        inv_radius(1.0 / radius),
        half_length(0.5 * length),
        c_side(origin.x() * origin.x() + origin.y() * origin.y() - radius * radius) {}
  bool Hit(const Vec3& d, double t_min, double t_max, double* t, Vec3* n) const {
    double best = t_max;
    bool hit = HitCylinderSide(o, d, c_side, inv_radius, half_length, t_min, &best, n);
    if (d.z() != 0.0) {
      for (const double cap_z : {-half_length, half_length}) {
        const double root = (cap_z - o.z()) / d.z();
        if (!(root >= t_min && root < best)) continue;
        const double px = o.x() + root * d.x();
        const double py = o.y() + root * d.y();
        if (px * px + py * py > radius_squared) continue;
        best = root;
        *n = Vec3(0.0, 0.0, cap_z > 0.0 ? 1.0 : -1.0);
        hit = true;
      }
    }
    if (hit) *t = best;
    return hit;
  }
  Vec3 o;
  double radius_squared;
  double inv_radius;
  double half_length;
  double c_side;
};

// Union of the cylinder side and the two end spheres: for a ray from outside, the nearest hit
// of the parts is the nearest hit of the capsule.
struct CapsuleHitter {
  CapsuleHitter(const Vec3& origin, double radius, double length)
      : o(origin),
        inv_radius(1.0 / radius),
        half_length(0.5 * length),
        c_side(origin.x() * origin.x() + origin.y() * origin.y() - radius * radius) {
    for (int end = 0; end < 2; ++end) {
      const Vec3 o_end = o - Vec3(0.0, 0.0, end == 0 ? -half_length : half_length);
      c_end[end] = o_end.squaredNorm() - radius * radius;
    }
  }
  bool Hit(const Vec3& d, double t_min, double t_max, double* t, Vec3* n) const {
    double best = t_max;
    bool hit = HitCylinderSide(o, d, c_side, inv_radius, half_length, t_min, &best, n);
    const double a = d.squaredNorm();
    const double b_centre = o.dot(d);
    for (int end = 0; end < 2; ++end) {
      const double end_z = end == 0 ? -half_length : half_length;
      double root;
      if (!QuadraticRoot(a, b_centre - end_z * d.z(), c_end[end], t_min, best, &root)) continue;
      best = root;
      *n = (o + root * d - Vec3(0.0, 0.0, end_z)) * inv_radius;
      hit = true;
    }
    if (hit) *t = best;
    return hit;
  }
  Vec3 o;
  double inv_radius;
  double half_length;
  double c_side;
  double c_end[2];
};

// ---------------------------------------------------------------------------------------------
// Per-pixel loops.

// What one primitive's pixel loop needs, all in the primitive frame P.
struct DrawContext {
  const double* xs;  // normalised x of each column
  const double* ys;  // normalised y of each row
  size_t width;
  double near_clip;
  double far_clip;
  float* z;  // z-buffer, kNoHit where empty
  uint8_t* rgb;
  int32_t* instance;
  Vec3 c0, c1, c2;  // columns of R_PC: ray d = x c0 + y c1 + c2
  Vec3 to_light;    // unit, in P
  double ambient;
  double diffuse;
  float color[3];
  float checker_color[3];
  int32_t id;
};

// floor() for the checker pattern, without the libm call; huge values (meaningless for a
// pattern anyway) are clamped so the cast stays defined.
inline int64_t FastFloor(double value) {
  value = std::clamp(value, -1e15, 1e15);
  const auto truncated = static_cast<int64_t>(value);
  return truncated - (value < static_cast<double>(truncated) ? 1 : 0);
}

// Probability in [0, 1] as a threshold on a uniform 32-bit draw (1 -> always).
uint64_t ProbabilityThreshold(double probability) {
  return static_cast<uint64_t>(probability * 4294967296.0);
}

inline uint8_t ToByte(float value) {
  return static_cast<uint8_t>(std::min(255.0f, value + 0.5f));  // value >= 0
}

inline void WritePixel(const DrawContext& ctx, size_t i, double t, double brightness,
                       const float* color) {
  ctx.z[i] = static_cast<float>(t);
  const float b = static_cast<float>(brightness);
  uint8_t* pixel = ctx.rgb + 3 * i;
  pixel[0] = ToByte(color[0] * b);
  pixel[1] = ToByte(color[1] * b);
  pixel[2] = ToByte(color[2] * b);
  ctx.instance[i] = ctx.id;
}

template <class Hitter>
void RasterizeShape(const Hitter& hitter, const DrawContext& ctx, const PixelRect& rect) {
  for (int v = rect.v0; v <= rect.v1; ++v) {
    const Vec3 row = ctx.ys[v] * ctx.c1 + ctx.c2;
    const size_t row_start = static_cast<size_t>(v) * ctx.width;
    for (int u = rect.u0; u <= rect.u1; ++u) {
      const size_t i = row_start + static_cast<size_t>(u);
      const Vec3 d = row + ctx.xs[u] * ctx.c0;
      const double t_max = std::min(ctx.far_clip, static_cast<double>(ctx.z[i]));
      double t;
      Vec3 n;
      if (!hitter.Hit(d, ctx.near_clip, t_max, &t, &n)) continue;
      if (n.dot(d) > 0.0) n = -n;  // light the side the camera sees
      const double brightness = ctx.ambient + ctx.diffuse * std::max(0.0, n.dot(ctx.to_light));
      WritePixel(ctx, i, t, brightness, ctx.color);
    }
  }
}

// The plane z = 0 of P, lit on the side the camera is on, optionally checkered.
void RasterizePlane(const Vec3& o, double checker_size, const DrawContext& ctx,
                    const PixelRect& rect) {
  const double normal_z = o.z() >= 0.0 ? 1.0 : -1.0;
  const double brightness = ctx.ambient + ctx.diffuse * std::max(0.0, normal_z * ctx.to_light.z());
  const bool checkered = checker_size > 0.0;
  const double inv_checker = checkered ? 1.0 / checker_size : 0.0;
  for (int v = rect.v0; v <= rect.v1; ++v) {
    const Vec3 row = ctx.ys[v] * ctx.c1 + ctx.c2;
    const size_t row_start = static_cast<size_t>(v) * ctx.width;
    for (int u = rect.u0; u <= rect.u1; ++u) {
      const size_t i = row_start + static_cast<size_t>(u);
      const double dz = row.z() + ctx.xs[u] * ctx.c0.z();
      if (dz == 0.0) continue;
      const double t = -o.z() / dz;
      if (!(t >= ctx.near_clip && t < std::min(ctx.far_clip, static_cast<double>(ctx.z[i])))) {
        continue;
      }
      const float* color = ctx.color;
      if (checkered) {
        const double px = o.x() + t * (row.x() + ctx.xs[u] * ctx.c0.x());
        const double py = o.y() + t * (row.y() + ctx.xs[u] * ctx.c0.y());
        const int64_t cell = FastFloor(px * inv_checker) + FastFloor(py * inv_checker);
        if (cell & 1) color = ctx.checker_color;
      }
      WritePixel(ctx, i, t, brightness, color);
    }
  }
}

// Standard normal quantile x with Phi(x) = p, 0 < p < 1: the rational start of Abramowitz and
// Stegun 26.2.23 (error < 4.5e-4) refined by two Newton steps on Phi(x) = erfc(-x / sqrt 2) / 2.
double NormalQuantile(double p) {
  const double tail = std::min(p, 1.0 - p);
  const double t = std::sqrt(-2.0 * std::log(tail));
  double x = t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                     (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308)));
  if (p < 0.5) x = -x;
  for (int iteration = 0; iteration < 2; ++iteration) {
    const double cdf = 0.5 * std::erfc(-x / std::numbers::sqrt2);
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
    x -= (cdf - p) / pdf;
  }
  return x;
}

// Quantiles at the centres of equal-probability bins, rescaled to unit variance (cutting the
// tails would otherwise shrink the std by ~0.1%).
void FillNormalQuantiles(std::vector<float>* table) {
  const size_t n = table->size();
  double sum_squares = 0.0;
  std::vector<double> quantiles(n);
  for (size_t i = 0; i < n; ++i) {
    quantiles[i] = NormalQuantile((static_cast<double>(i) + 0.5) / static_cast<double>(n));
    sum_squares += quantiles[i] * quantiles[i];
  }
  const double scale = 1.0 / std::sqrt(sum_squares / static_cast<double>(n));
  for (size_t i = 0; i < n; ++i) (*table)[i] = static_cast<float>(quantiles[i] * scale);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool DepthNoiseOptions::IsValid(std::string* error) const {
  if (!std::isfinite(std_constant) || std_constant < 0.0) {
    return Fail(error, "depth noise std_constant must be non-negative and finite, got " +
                           Num(std_constant));
  }
  if (!std::isfinite(std_per_z2) || std_per_z2 < 0.0) {
    return Fail(error,
                "depth noise std_per_z2 must be non-negative and finite, got " + Num(std_per_z2));
  }
  if (!InUnitInterval(random_dropout)) {
    return Fail(error, "depth noise random_dropout must be in [0, 1], got " + Num(random_dropout));
  }
  if (!InUnitInterval(edge_dropout)) {
    return Fail(error, "depth noise edge_dropout must be in [0, 1], got " + Num(edge_dropout));
  }
  if (!std::isfinite(edge_threshold) || edge_threshold <= 0.0) {
    return Fail(error, "depth noise edge_threshold must be positive and finite, got " +
                           Num(edge_threshold));
  }
  return true;
}

bool RendererOptions::IsValid(std::string* error) const {
  if (max_width <= 0 || max_height <= 0) {
    return Fail(error, "renderer maximum image size must be positive, got " +
                           std::to_string(max_width) + "x" + std::to_string(max_height));
  }
  // Keeps pixel indices and buffer sizes far from overflow.
  if (static_cast<int64_t>(max_width) * max_height > (int64_t{1} << 26)) {
    return Fail(error, "renderer maximum image size " + std::to_string(max_width) + "x" +
                           std::to_string(max_height) + " exceeds 2^26 pixels");
  }
  if (!to_light_W.allFinite() || to_light_W.norm() < 1e-9) {
    return Fail(error, "renderer light direction must be finite and non-zero");
  }
  if (!InUnitInterval(ambient) || !InUnitInterval(diffuse)) {
    return Fail(error, "renderer ambient and diffuse must be in [0, 1], got " + Num(ambient) +
                           " and " + Num(diffuse));
  }
  return noise.IsValid(error);
}

Images::Images(int max_width, int max_height)
    : max_width_(std::max(max_width, 0)), max_height_(std::max(max_height, 0)) {
  const size_t pixels = static_cast<size_t>(max_width_) * static_cast<size_t>(max_height_);
  rgb_.resize(3 * pixels);
  depth_mm_.resize(pixels);
  depth_m_.resize(pixels);
  instance_.resize(pixels);
}

void Images::CopyDepthBytesLittleEndian(uint8_t* out) const {
  const size_t n = pixel_count();
  for (size_t i = 0; i < n; ++i) {
    out[2 * i] = static_cast<uint8_t>(depth_mm_[i] & 0xff);
    out[2 * i + 1] = static_cast<uint8_t>(depth_mm_[i] >> 8);
  }
}

std::unique_ptr<Renderer> Renderer::Create(const RendererOptions& options, std::string* error) {
  if (!options.IsValid(error)) return nullptr;
  return std::unique_ptr<Renderer>(new Renderer(options));
}

Renderer::Renderer(const RendererOptions& options)
    : options_(options),
      rays_(options.max_width, options.max_height),
      gaussian_quantiles_(kGaussianTableSize),
      rng_(options.noise.seed) {
  options_.to_light_W.normalize();
  FillNormalQuantiles(&gaussian_quantiles_);
}

void Renderer::Reseed(uint32_t seed) {
  rng_.seed(seed);
}

bool Renderer::SetLight(const Eigen::Vector3d& to_light_W, double ambient, double diffuse,
                        std::string* error) {
  RendererOptions candidate = options_;
  candidate.to_light_W = to_light_W;
  candidate.ambient = ambient;
  candidate.diffuse = diffuse;
  if (!candidate.IsValid(error)) return false;
  options_.to_light_W = to_light_W.normalized();
  options_.ambient = ambient;
  options_.diffuse = diffuse;
  return true;
}

bool Renderer::Render(const Scene& scene, const Camera& camera, Images* images,
                      std::string* error) {
  if (images == nullptr) return Fail(error, "Render: images must not be null");
  const CameraModel& model = camera.model;
  if (!model.IsValid(error)) return false;
  if (!IsValidPose(camera.X_WC, nullptr)) {
    std::string why;
    IsValidPose(camera.X_WC, &why);
    return Fail(error, "camera pose X_WC: " + why);
  }
  if (model.width > options_.max_width || model.height > options_.max_height) {
    return Fail(error, "camera image " + std::to_string(model.width) + "x" +
                           std::to_string(model.height) + " exceeds the renderer's maximum " +
                           std::to_string(options_.max_width) + "x" +
                           std::to_string(options_.max_height));
  }
  if (model.width > images->max_width() || model.height > images->max_height()) {
    return Fail(error, "camera image " + std::to_string(model.width) + "x" +
                           std::to_string(model.height) + " exceeds the images' maximum " +
                           std::to_string(images->max_width()) + "x" +
                           std::to_string(images->max_height()));
  }
  rays_.Update(model);  // cannot fail: the size was checked above

  images->width_ = model.width;
  images->height_ = model.height;
  const size_t pixels = images->pixel_count();
  std::fill_n(images->depth_m_.begin(), pixels, kNoHit);
  std::fill_n(images->instance_.begin(), pixels, 0);
  for (size_t i = 0; i < pixels; ++i) {
    images->rgb_[3 * i] = options_.background.r;
    images->rgb_[3 * i + 1] = options_.background.g;
    images->rgb_[3 * i + 2] = options_.background.b;
  }

  // Closed shapes first so that the full-screen planes mostly fail the depth test early.
  for (const bool planes : {false, true}) {
    for (const Primitive& primitive : scene.primitives()) {
      if (!primitive.visible) continue;
      if ((primitive.shape.type == ShapeType::kGroundPlane) != planes) continue;
      DrawPrimitive(primitive, camera, images);
    }
  }
  FinishDepth(model, images);
  return true;
}

void Renderer::DrawPrimitive(const Primitive& primitive, const Camera& camera,
                             Images* images) const {
  const CameraModel& model = camera.model;
  const Shape& shape = primitive.shape;
  const Eigen::Isometry3d X_CP = camera.X_WC.inverse(Eigen::Isometry) * primitive.X_WP;
  const Eigen::Isometry3d X_PC = X_CP.inverse(Eigen::Isometry);

  PixelRect rect{0, model.width - 1, 0, model.height - 1};
  if (shape.type != ShapeType::kGroundPlane) {
    const Vec3 p_CP = X_CP.translation();
    const double radius = shape.BoundingRadius();
    if (!(p_CP.z() + radius >= model.near_clip && p_CP.z() - radius <= model.far_clip)) return;
    double x_lo, x_hi, y_lo, y_hi;
    DiscSlopeBounds(p_CP.x(), p_CP.z(), radius, &x_lo, &x_hi);
    DiscSlopeBounds(p_CP.y(), p_CP.z(), radius, &y_lo, &y_hi);
    double bx_lo, bx_hi, by_lo, by_hi;
    if (shape.type != ShapeType::kSphere &&
        BoxSlopeBounds(X_CP, BoundingHalfSizes(shape), model.near_clip, &bx_lo, &bx_hi, &by_lo,
                       &by_hi)) {
      x_lo = std::max(x_lo, bx_lo);
      x_hi = std::min(x_hi, bx_hi);
      y_lo = std::max(y_lo, by_lo);
      y_hi = std::min(y_hi, by_hi);
    }
    SlopesToPixels(x_lo, x_hi, model.fx, model.cx, model.width, &rect.u0, &rect.u1);
    SlopesToPixels(y_lo, y_hi, model.fy, model.cy, model.height, &rect.v0, &rect.v1);
    if (rect.empty()) return;
  }

  DrawContext ctx;
  ctx.xs = rays_.xs();
  ctx.ys = rays_.ys();
  ctx.width = static_cast<size_t>(model.width);
  ctx.near_clip = model.near_clip;
  ctx.far_clip = model.far_clip;
  ctx.z = images->depth_m_.data();
  ctx.rgb = images->rgb_.data();
  ctx.instance = images->instance_.data();
  const Eigen::Matrix3d& R_PC = X_PC.linear();
  ctx.c0 = R_PC.col(0);
  ctx.c1 = R_PC.col(1);
  ctx.c2 = R_PC.col(2);
  ctx.to_light = primitive.X_WP.linear().transpose() * options_.to_light_W;
  ctx.ambient = options_.ambient;
  ctx.diffuse = options_.diffuse;
  ctx.color[0] = primitive.color.r;
  ctx.color[1] = primitive.color.g;
  ctx.color[2] = primitive.color.b;
  ctx.checker_color[0] = shape.checker_color.r;
  ctx.checker_color[1] = shape.checker_color.g;
  ctx.checker_color[2] = shape.checker_color.b;
  ctx.id = primitive.id;

  const Vec3 o = X_PC.translation();
  switch (shape.type) {
    case ShapeType::kSphere:
      RasterizeShape(SphereHitter(o, shape.radius), ctx, rect);
      break;
    case ShapeType::kBox:
      RasterizeShape(BoxHitter(o, shape.half_sizes), ctx, rect);
      break;
    case ShapeType::kCylinder:
      RasterizeShape(CylinderHitter(o, shape.radius, shape.length), ctx, rect);
      break;
    case ShapeType::kCapsule:
      RasterizeShape(CapsuleHitter(o, shape.radius, shape.length), ctx, rect);
      break;
    case ShapeType::kGroundPlane:
      RasterizePlane(o, shape.checker_size, ctx, rect);
      break;
  }
}

void Renderer::FinishDepth(const CameraModel& model, Images* images) {
  float* z = images->depth_m_.data();
  uint16_t* depth_mm = images->depth_mm_.data();
  const DepthNoiseOptions& noise = options_.noise;
  const int width = model.width;
  const int height = model.height;
  const uint64_t random_threshold = ProbabilityThreshold(noise.random_dropout);
  const uint64_t edge_threshold = ProbabilityThreshold(noise.edge_dropout);
  // Neighbours before the current pixel are already converted (no hit -> 0), those after are
  // not (no hit -> inf): both read as "no hit" here.
  const auto has_hit = [](float value) { return value > 0.0f && value != kNoHit; };
  const auto at_discontinuity = [&](int u, int v, float centre) {
    const int offsets[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    for (const auto& offset : offsets) {
      const int nu = u + offset[0];
      const int nv = v + offset[1];
      if (nu < 0 || nu >= width || nv < 0 || nv >= height) continue;
      const float neighbour =
          z[static_cast<size_t>(nv) * static_cast<size_t>(width) + static_cast<size_t>(nu)];
      if (!has_hit(neighbour) || std::abs(neighbour - centre) > noise.edge_threshold) return true;
    }
    return false;
  };

  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(width) + static_cast<size_t>(u);
      const float true_z = z[i];
      if (true_z == kNoHit) {
        z[i] = 0.0f;
        depth_mm[i] = 0;
        continue;
      }
      double measured = true_z;
      if (noise.enabled) {
        if (random_threshold > 0 && Chance(random_threshold)) {
          depth_mm[i] = 0;
          continue;
        }
        if (edge_threshold > 0 && at_discontinuity(u, v, true_z) && Chance(edge_threshold)) {
          depth_mm[i] = 0;
          continue;
        }
        const double std_dev = noise.std_constant + noise.std_per_z2 * measured * measured;
        if (std_dev > 0.0) measured += std_dev * NextGaussian();
      }
      depth_mm[i] = (measured >= model.depth_min && measured <= model.depth_max)
                        ? static_cast<uint16_t>(measured * 1000.0 + 0.5)  // positive: rounds
                        : uint16_t{0};
    }
  }
}

}  // namespace quadsag::render
