#include "quadsag/perception/depth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "quadsag/perception/pipeline.hpp"
#include "synthetic.hpp"

namespace quadsag::perception {
namespace {

PinholeIntrinsics Camera(int w = 424, int h = 240) {
  return PinholeIntrinsics{w, h, 0.74 * w, 0.74 * w, w / 2.0 - 0.5, h / 2.0 - 0.5};
}

// A little-endian uint16 millimetre image of a fronto-parallel background.
std::vector<uint8_t> DepthImage(int w, int h, uint16_t background_mm) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(w) * h * 2);
  for (std::size_t i = 0; i < bytes.size(); i += 2) {
    bytes[i] = background_mm & 0xff;
    bytes[i + 1] = background_mm >> 8;
  }
  return bytes;
}

void SetDepth(std::vector<uint8_t>* bytes, int w, int u, int v, uint16_t mm) {
  const std::size_t i = (static_cast<std::size_t>(v) * w + u) * 2;
  (*bytes)[i] = mm & 0xff;
  (*bytes)[i + 1] = mm >> 8;
}

Detection Box(double x0, double y0, double x1, double y1) {
  Detection d;
  d.x_min = x0, d.y_min = y0, d.x_max = x1, d.y_max = y1;
  return d;
}

// An object at p_C = (0.2, -0.1, 1.5) seen by a known pinhole, with 30 % of its pixels missing
// and background (4 m) inside the box core.
TEST(DepthTest, KnownGeometryWithMissingPixelsAndBackground) {
  const PinholeIntrinsics k = Camera();
  const Eigen::Vector3d p_C_true(0.2, -0.1, 1.5);
  const double u = k.cx + k.fx * p_C_true.x() / p_C_true.z();
  const double v = k.cy + k.fy * p_C_true.y() / p_C_true.z();
  const Detection box = Box(u - 30, v - 30, u + 30, v + 30);

  std::vector<uint8_t> depth = DepthImage(k.width, k.height, 4000);
  cv::RNG rng(3);
  int zeros = 0, background = 0, total = 0;
  for (int y = static_cast<int>(box.y_min); y <= static_cast<int>(box.y_max); ++y)
    for (int x = static_cast<int>(box.x_min); x <= static_cast<int>(box.x_max); ++x) {
      const double r = rng.uniform(0.0, 1.0);
      ++total;
      if (r < 0.30) {
        SetDepth(&depth, k.width, x, y, 0), ++zeros;
      } else if (r < 0.45) {
        ++background;  // stays at 4 m
      } else {
        SetDepth(&depth, k.width, x, y, 1500);
      }
    }
  ASSERT_GT(zeros, 0.25 * total);
  ASSERT_GT(background, 0.10 * total);

  DepthEstimator estimator(DepthConfig{});
  const auto d = estimator.Estimate({depth.data(), k.width, k.height}, k, k, box, 0.18, 5.0);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->depth, 1.5, 0.015);
  EXPECT_LT(d->valid_pixels, d->core_pixels);
  const Eigen::Vector3d p_C =
      BackProject(k, 0.5 * (box.x_min + box.x_max), 0.5 * (box.y_min + box.y_max), d->depth);
  EXPECT_LT((p_C - p_C_true).norm(), 0.01 * p_C_true.norm()) << p_C.transpose();
}

TEST(DepthTest, OutOfRangeAndMissingMeasurementsGiveNoDepth) {
  const PinholeIntrinsics k = Camera();
  DepthEstimator estimator(DepthConfig{});
  const Detection box = Box(100, 100, 140, 140);
  std::vector<uint8_t> zeros = DepthImage(k.width, k.height, 0);
  EXPECT_FALSE(estimator.Estimate({zeros.data(), k.width, k.height}, k, k, box, 0.18, 5.0));
  std::vector<uint8_t> too_far = DepthImage(k.width, k.height, 9000);
  EXPECT_FALSE(estimator.Estimate({too_far.data(), k.width, k.height}, k, k, box, 0.18, 5.0));
  EXPECT_FALSE(estimator.Estimate({nullptr, k.width, k.height}, k, k, box, 0.18, 5.0));
}

TEST(DepthTest, DepthImageOfAnotherResolution) {
  const PinholeIntrinsics color = Camera(424, 240);
  const PinholeIntrinsics depth_k = Camera(212, 120);
  std::vector<uint8_t> depth = DepthImage(212, 120, 3000);
  // The object covers colour pixels 200..240 x 100..140, i.e. depth pixels 100..120 x 50..70.
  for (int v = 50; v <= 70; ++v)
    for (int u = 100; u <= 120; ++u) SetDepth(&depth, 212, u, v, 800);
  DepthEstimator estimator(DepthConfig{});
  const auto d =
      estimator.Estimate({depth.data(), 212, 120}, depth_k, color, Box(200, 100, 240, 140), 0.1, 5);
  ASSERT_TRUE(d.has_value());
  EXPECT_DOUBLE_EQ(d->depth, 0.8);
}

TEST(DepthTest, CameraToWorldUsesThePose) {
  // Camera looking along world +x: optical z -> world x, optical x -> world -y, y -> -z.
  Eigen::Matrix3d R_WC;
  R_WC << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaterniond quat_WC(R_WC);
  const Eigen::Vector3d p_W =
      CameraToWorld(Eigen::Vector3d(1, 2, 0.5), quat_WC, Eigen::Vector3d(0.1, 0.2, 2.0));
  EXPECT_TRUE(p_W.isApprox(Eigen::Vector3d(3.0, 1.9, 0.3), 1e-12)) << p_W.transpose();
}

TEST(DepthTest, NormalisedCoordinatesOfThePrincipalPoint) {
  const PinholeIntrinsics k = Camera();
  EXPECT_TRUE(NormalisedCoordinates(k, k.cx, k.cy).isZero());
  EXPECT_NEAR(NormalisedCoordinates(k, k.cx + k.fx, k.cy).x(), 1.0, 1e-12);
}

// The whole step: colour detection, tracking, depth and world position of a red bottle.
TEST(PipelineTest, SyntheticFrameToWorldPosition) {
  std::string error;
  auto pipeline = DetectionPipeline::Create(testing::ProjectConfig(), &error);
  ASSERT_NE(pipeline, nullptr) << error;
  const PinholeIntrinsics k = Camera();
  cv::Mat rgb = testing::Background();
  testing::DrawRect(&rgb, 250, 80, 290, 160, testing::kRed);
  std::vector<uint8_t> depth = DepthImage(k.width, k.height, 3500);
  for (int v = 80; v <= 160; ++v)
    for (int u = 250; u <= 290; ++u) SetDepth(&depth, k.width, u, v, (u + v) % 3 ? 1200 : 0);

  FrameInput in;
  in.color = {rgb.data, rgb.cols, rgb.rows, ColorEncoding::kRgb8};
  in.color_intrinsics = k;
  in.depth = {depth.data(), k.width, k.height};
  in.depth_intrinsics = k;
  in.depth_min = 0.18;
  in.depth_max = 5;
  in.p_WC = Eigen::Vector3d(1, 0, 0.5);
  FrameResult out;
  ASSERT_TRUE(pipeline->Process(in, &out, &error)) << error;
  ASSERT_TRUE(out.track.seen);
  ASSERT_TRUE(out.target_3d_valid);
  EXPECT_NEAR(out.target_depth, 1.2, 1e-9);
  // The seen surface point, pushed along the ray to the bottle's centre by the configured offset.
  const Eigen::Vector3d surface = BackProject(k, 270, 120, 1.2);
  const double offset = testing::ProjectConfig().depth.surface_to_centre.at("bottle");
  ASSERT_GT(offset, 0.0);
  const Eigen::Vector3d expected = surface + offset * surface.normalized();
  EXPECT_TRUE(out.p_C_target.isApprox(expected, 5e-3)) << out.p_C_target.transpose();
  EXPECT_TRUE(out.p_W_target.isApprox(expected + in.p_WC, 5e-3));
  EXPECT_NEAR(out.target_center_norm.x(), (270 - k.cx) / k.fx, 1e-3);

  // A class without an offset reports the surface point itself.
  DetectorConfig no_offset = testing::ProjectConfig();
  no_offset.depth.surface_to_centre.clear();
  auto surface_pipeline = DetectionPipeline::Create(no_offset, &error);
  ASSERT_NE(surface_pipeline, nullptr) << error;
  ASSERT_TRUE(surface_pipeline->Process(in, &out, &error)) << error;
  EXPECT_TRUE(out.p_C_target.isApprox(surface, 5e-3)) << out.p_C_target.transpose();
}

}  // namespace
}  // namespace quadsag::perception
