#pragma once
// Shared fixtures for the render tests.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "quadsag/render/renderer.hpp"

namespace quadsag::render::testing {

// 424x240 with an integer principal point, so pixel (212, 120) looks straight along z.
inline CameraModel TestModel() {
  CameraModel model;
  model.width = 424;
  model.height = 240;
  model.fx = 300.0;
  model.fy = 310.0;
  model.cx = 212.0;
  model.cy = 120.0;
  return model;
}

inline std::unique_ptr<Renderer> MakeRenderer(const RendererOptions& options = {}) {
  std::string error;
  auto renderer = Renderer::Create(options, &error);
  EXPECT_NE(renderer, nullptr) << error;
  return renderer;
}

inline Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::AngleAxisd& rotation) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.toRotationMatrix();
  X.translation() = p;
  return X;
}

inline Primitive MakePrimitive(const Shape& shape, const Eigen::Isometry3d& X_WP, int32_t id,
                               Rgb color = {200, 200, 200}) {
  Primitive primitive;
  primitive.shape = shape;
  primitive.X_WP = X_WP;
  primitive.id = id;
  primitive.color = color;
  return primitive;
}

inline int AddOrDie(Scene* scene, const Primitive& primitive) {
  std::string error;
  const int index = scene->Add(primitive, &error);
  EXPECT_GE(index, 0) << error;
  return index;
}

}  // namespace quadsag::render::testing
