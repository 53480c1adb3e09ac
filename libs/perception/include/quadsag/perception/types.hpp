#pragma once
// Plain image views and detections shared by the detectors, the tracker and the 3D step.
#include <cstdint>
#include <string>

namespace quadsag::perception {

enum class ColorEncoding { kRgb8, kBgr8 };

// A colour image the caller owns: `height` rows of `width` * 3 bytes, top row first.
struct ColorImageView {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  ColorEncoding encoding = ColorEncoding::kRgb8;
};

// A depth image the caller owns: little-endian uint16 millimetres, 0 = no measurement.
struct DepthImageView {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
};

// Pinhole intrinsics without distortion; pixel centres at integer coordinates.
struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0;
  double fy = 0;
  double cx = 0;
  double cy = 0;
};

// One object in an image. The box is in pixels with pixel centres at integer coordinates:
// a blob covering columns 10..20 has x_min = 10, x_max = 20.
struct Detection {
  std::string class_name;
  int class_id = -1;
  float confidence = 0;  // 0..1
  double x_min = 0;
  double y_min = 0;
  double x_max = 0;
  double y_max = 0;
  double center_u = 0;  // centroid (colour) or box centre (learned), pixels
  double center_v = 0;
  int area_px = 0;  // pixels of the blob (colour backend), 0 when unknown
};

}  // namespace quadsag::perception
