#pragma once
// CPU ray-cast renderer of RGB, depth and instance images from analytic primitives.
//
// For every primitive the renderer bounds its projection by a pixel rectangle, intersects the ray
// of each pixel in it with the exact shape and keeps the nearest hit in a z-buffer, so depth has
// no tessellation error. Shading is Lambert with one directional light plus ambient. Render()
// does no heap allocation; it is single-threaded on purpose (the simulator owns one core).
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "quadsag/render/camera.hpp"
#include "quadsag/render/scene.hpp"

namespace quadsag::render {

// Stereo-like depth noise and dropout, applied to the uint16 depth image only. Off by default.
struct DepthNoiseOptions {
  bool enabled = false;
  // Standard deviation of the Gaussian depth error: std_constant + std_per_z2 * z^2 (m, 1/m).
  // Samples come from a table of 16384 normal quantiles (|error| < 3.9 std).
  double std_constant = 0.0;
  double std_per_z2 = 0.0;
  // Probability that a valid pixel reads 0, anywhere / at a depth discontinuity.
  double random_dropout = 0.0;
  double edge_dropout = 0.0;
  // A pixel is at a discontinuity when a 4-neighbour has no hit or differs by more than this (m).
  double edge_threshold = 0.05;
  uint32_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct RendererOptions {
  // Largest image Render() accepts; buffers are sized for it at construction.
  int max_width = 640;
  int max_height = 480;
  // Direction from the scene towards the light, in the world (normalised here).
  Eigen::Vector3d to_light_W = Eigen::Vector3d(0.4, 0.3, 1.0);
  // Brightness = ambient + diffuse * max(0, n . l), times the primitive colour, clamped to 255.
  double ambient = 0.3;
  double diffuse = 0.7;
  Rgb background{135, 170, 215};
  DepthNoiseOptions noise;

  bool IsValid(std::string* error) const;
};

// Output buffers, sized once for a maximum resolution; Render() sets width() and height().
class Images {
 public:
  Images(int max_width, int max_height);

  int width() const { return width_; }
  int height() const { return height_; }
  int max_width() const { return max_width_; }
  int max_height() const { return max_height_; }
  size_t pixel_count() const { return static_cast<size_t>(width_) * static_cast<size_t>(height_); }

  // RGB8, row-major, top row first (width * height * 3 bytes).
  std::span<const uint8_t> rgb() const { return {rgb_.data(), 3 * pixel_count()}; }
  // Sensor depth in millimetres, 0 = no measurement (outside the depth range, dropout, no hit).
  std::span<const uint16_t> depth_mm() const { return {depth_mm_.data(), pixel_count()}; }
  // Exact z of the nearest surface in metres (no range limit, no noise), 0 = no hit.
  std::span<const float> depth_m() const { return {depth_m_.data(), pixel_count()}; }
  // Id of the primitive seen at each pixel, 0 = background.
  std::span<const int32_t> instance() const { return {instance_.data(), pixel_count()}; }

  // Pixel accessors (no bounds check beyond the debug assertions of std::vector).
  Rgb RgbAt(int u, int v) const {
    const size_t i = 3 * Index(u, v);
    return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
  }
  uint16_t DepthMmAt(int u, int v) const { return depth_mm_[Index(u, v)]; }
  float DepthMAt(int u, int v) const { return depth_m_[Index(u, v)]; }
  int32_t InstanceAt(int u, int v) const { return instance_[Index(u, v)]; }

  // Little-endian bytes of depth_mm(), as camera_frame_t carries them (width * height * 2 bytes).
  // Writes into `out`, which must hold 2 * pixel_count() bytes.
  void CopyDepthBytesLittleEndian(uint8_t* out) const;

 private:
  friend class Renderer;
  size_t Index(int u, int v) const {
    return static_cast<size_t>(v) * static_cast<size_t>(width_) + static_cast<size_t>(u);
  }

  int max_width_;
  int max_height_;
  int width_ = 0;
  int height_ = 0;
  std::vector<uint8_t> rgb_;
  std::vector<uint16_t> depth_mm_;
  std::vector<float> depth_m_;  // the z-buffer while rendering
  std::vector<int32_t> instance_;
};

class Renderer {
 public:
  // Returns nullptr with *error set when the options are invalid.
  static std::unique_ptr<Renderer> Create(const RendererOptions& options,
                                          std::string* error = nullptr);

  // Renders `scene` from `camera` into `images`. Returns false with *error set (and leaves the
  // images unspecified) for an invalid camera model or pose, a camera bigger than the renderer's
  // or the images' maximum, or null images. (Primitives were validated when added or moved.)
  // No heap allocation on success.
  bool Render(const Scene& scene, const Camera& camera, Images* images,
              std::string* error = nullptr);

  // Images sized for this renderer's maximum resolution.
  Images MakeImages() const { return Images(options_.max_width, options_.max_height); }

  // Restarts the noise generator (frames of one renderer differ, as a real sensor's do).
  void Reseed(uint32_t seed);
  // Lighting can change between frames (e.g. a different look for videos).
  bool SetLight(const Eigen::Vector3d& to_light_W, double ambient, double diffuse,
                std::string* error = nullptr);

  const RendererOptions& options() const { return options_; }

 private:
  explicit Renderer(const RendererOptions& options);
  void DrawPrimitive(const Primitive& primitive, const Camera& camera, Images* images) const;
  void FinishDepth(const CameraModel& model, Images* images);

  RendererOptions options_;
  PixelRays rays_;
  // Standard normal sample: one 32-bit draw indexes a table of equally likely normal quantiles
  // (kGaussianTableSize of them, tails cut near 3.9 sigma). Several times cheaper per pixel than
  // std::normal_distribution or Box-Muller, which dominated noisy frames.
  double NextGaussian() { return gaussian_quantiles_[rng_() >> kGaussianTableShift]; }
  // True with probability threshold / 2^32 (one 32-bit draw).
  bool Chance(uint64_t threshold) { return rng_() < threshold; }

  static constexpr int kGaussianTableShift = 18;  // 32 - 14 bits
  static constexpr size_t kGaussianTableSize = size_t{1} << (32 - kGaussianTableShift);
  std::vector<float> gaussian_quantiles_;
  std::mt19937 rng_;
};

}  // namespace quadsag::render
