#pragma once
// Shared by the grasping tests: the project's hand and parameters, and the hand's corners.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "quadsag/grasping/grasp_generator.hpp"
#include "quadsag/grasping/params.hpp"

namespace quadsag::grasping::testing {

inline std::string ConfigPath() {
  return std::string(QUADSAG_SOURCE_DIR) + "/configs/perception/grasp_generator.yaml";
}

inline void LoadProject(GraspGeneratorConfig* config, HandGeometry* hand) {
  std::string error;
  ASSERT_TRUE(LoadGraspGeneratorConfig(ConfigPath(), config, hand, &error)) << error;
}

// The project's generator and parameters, loaded once per test.
class GeneratorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LoadProject(&config_, &hand_);
    std::string error;
    generator_ = GraspGenerator::Create(hand_, &error);
    ASSERT_NE(generator_, nullptr) << error;
    params_ = config_.params;
  }
  GraspGeneratorConfig config_;
  HandGeometry hand_;
  GraspParams params_;
  std::unique_ptr<GraspGenerator> generator_;
};

// The 16 corners of the two finger boxes (open to the full stroke) and the 8 of the palm, in W.
inline std::vector<Eigen::Vector3d> HandCorners(const HandGeometry& h, const Grasp& g) {
  std::vector<Eigen::Vector3d> corners;
  const Eigen::Matrix3d R = g.quat_WG.toRotationMatrix();
  for (double side : {-1.0, 1.0})
    for (double x : {h.finger_x_min, h.finger_x_max})
      for (double y : {0.5 * h.stroke, 0.5 * h.stroke + h.finger_thickness})
        for (double z : {-h.finger_half_width, h.finger_half_width})
          corners.push_back(g.p_W_tcp + R * Eigen::Vector3d(x, side * y, z));
  for (double x : {h.palm_x_min, h.palm_x_max})
    for (double y : {-h.palm_half_y, h.palm_half_y})
      for (double z : {-h.palm_half_z, h.palm_half_z})
        corners.push_back(g.p_W_tcp + R * Eigen::Vector3d(x, y, z));
  return corners;
}

}  // namespace quadsag::grasping::testing
