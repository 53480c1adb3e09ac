#pragma once
// Synthetic test scenes: flat-coloured objects shaded like the simulator's renderer (Lambert
// plus ambient scales the albedo), on a low-saturation background.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "quadsag/perception/config.hpp"

namespace quadsag::perception::testing {

inline const cv::Vec3b kRed(200, 30, 30);  // RGB
inline const cv::Vec3b kBlue(30, 60, 200);
inline const cv::Vec3b kGreen(40, 180, 60);
inline const cv::Vec3b kYellow(220, 200, 40);

inline cv::Mat Background(int width = 424, int height = 240) {
  cv::Mat rgb(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const auto g = static_cast<uint8_t>(90 + (u * 3 + v * 5) % 40);  // grey texture
      rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, static_cast<uint8_t>(g - 8));
    }
  return rgb;
}

// Paints `albedo` where `mask` is set, scaled by ambient + diffuse * cos(angle to a light at the
// upper left): value falls to `ambient` of the albedo on the far side.
inline void PaintShaded(const cv::Mat& mask, cv::Vec3b albedo, cv::Mat* rgb,
                        double ambient = 0.35) {
  const cv::Rect box = cv::boundingRect(mask);
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!mask.at<uint8_t>(v, u)) continue;
      const double s = (u - box.x + v - box.y) / std::max(1.0, box.width + box.height - 2.0);
      const double shade = ambient + (1 - ambient) * std::cos(1.2 * s);
      cv::Vec3b& p = rgb->at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(albedo[c] * shade);
    }
}

// Filled rectangle covering pixels x0..x1, y0..y1 inclusive.
inline void DrawRect(cv::Mat* rgb, int x0, int y0, int x1, int y1, cv::Vec3b albedo) {
  cv::Mat mask = cv::Mat::zeros(rgb->size(), CV_8U);
  cv::rectangle(mask, cv::Point(x0, y0), cv::Point(x1, y1), cv::Scalar(255), cv::FILLED);
  PaintShaded(mask, albedo, rgb);
}

inline void DrawCircle(cv::Mat* rgb, int cu, int cv_, int radius, cv::Vec3b albedo) {
  cv::Mat mask = cv::Mat::zeros(rgb->size(), CV_8U);
  cv::circle(mask, cv::Point(cu, cv_), radius, cv::Scalar(255), cv::FILLED);
  PaintShaded(mask, albedo, rgb);
}

inline std::string DetectorYaml() {
  return std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/detector.yaml";
}

inline DetectorConfig ProjectConfig() {
  DetectorConfig config;
  std::string error;
  EXPECT_TRUE(LoadDetectorConfig(DetectorYaml(), &config, &error)) << error;
  return config;
}

}  // namespace quadsag::perception::testing
