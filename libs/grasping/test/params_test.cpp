// Config loading, the hand built from gripper.yaml, and the G <-> EE frame mapping.
#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>

#include "grasp_test_util.hpp"
#include "quadsag/grasping/types.hpp"

namespace quadsag::grasping {
namespace {

TEST(GraspParams, ProjectConfigLoadsAndBuildsTheHandFromTheGripper) {
  GraspGeneratorConfig config;
  HandGeometry hand;
  testing::LoadProject(&config, &hand);
  std::string error;
  EXPECT_TRUE(config.params.IsValid(&error)) << error;
  // configs/robot/gripper.yaml: stroke 0.085, TCP at EE z 0.12, fingers z 0.08..0.14.
  EXPECT_DOUBLE_EQ(hand.stroke, 0.085);
  EXPECT_NEAR(hand.finger_x_min, -0.04, 1e-12);
  EXPECT_NEAR(hand.finger_x_max, 0.02, 1e-12);
  EXPECT_NEAR(hand.finger_thickness, 0.012, 1e-12);
  EXPECT_NEAR(hand.finger_half_width, 0.011, 1e-12);
  EXPECT_NEAR(hand.pad_x_max - hand.pad_x_min, 0.038, 1e-12);
  EXPECT_NEAR(hand.palm_x_min, -0.12, 1e-12);
  EXPECT_NEAR(hand.palm_x_max, -0.04, 1e-12);
  EXPECT_NEAR(hand.palm_half_y, 0.0425, 1e-12);
  EXPECT_NEAR(hand.palm_half_z, 0.0325, 1e-12);
  EXPECT_EQ(config.frame_ring_size, 8);
}

TEST(GraspParams, BadValuesAreNamed) {
  const std::string path = ::testing::TempDir() + "/grasp_bad_" + std::to_string(getpid()) + ".yaml";
  {
    std::ifstream in(testing::ConfigPath());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "slide_step: 0.01";
    ASSERT_NE(text.find(key), std::string::npos);
    text.replace(text.find(key), key.size(), "slide_step: -1");
    text.replace(text.find("../robot/robot.yaml"), 19,
                 std::string(QUADSAG_SOURCE_DIR) + "/configs/robot/robot.yaml");
    std::ofstream(path) << text;
  }
  GraspGeneratorConfig config;
  HandGeometry hand;
  std::string error;
  EXPECT_FALSE(LoadGraspGeneratorConfig(path, &config, &hand, &error));
  EXPECT_NE(error.find("slide_step"), std::string::npos) << error;

  GraspParams params;
  params.candidates.slide_min = 0.1;
  params.candidates.slide_max = -0.1;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("slide_min"), std::string::npos) << error;
}

TEST(GraspParams, HandRejectsAGripperThatDoesNotCloseAlongEeX) {
  model::GripperDescription gripper;
  gripper.opening_axis = Eigen::Vector3d::UnitY();
  gripper.tool_centre_offset = {0, 0, 0.12};
  HandGeometry hand;
  std::string error;
  EXPECT_FALSE(HandGeometry::FromGripper(gripper, &hand, &error));
  EXPECT_NE(error.find("opening_axis"), std::string::npos) << error;
}

TEST(GraspFrames, GripperAxesMapToTheEndEffectorsAsDocumented) {
  const Eigen::Matrix3d R_EE_G = RotationEndEffectorGripper();
  EXPECT_TRUE(R_EE_G.col(0).isApprox(Eigen::Vector3d::UnitZ()));  // approach = EE z
  EXPECT_TRUE(R_EE_G.col(1).isApprox(Eigen::Vector3d::UnitX()));  // closing = EE x
  EXPECT_NEAR(R_EE_G.determinant(), 1.0, 1e-12);

  // A top-down grasp closing along world y: EE z points down, EE x along world y.
  Grasp g;
  g.p_W_tcp = {0.8, 0.1, 0.05};
  Eigen::Matrix3d R_WG;
  R_WG.col(0) = -Eigen::Vector3d::UnitZ();
  R_WG.col(1) = Eigen::Vector3d::UnitY();
  R_WG.col(2) = R_WG.col(0).cross(R_WG.col(1));
  g.quat_WG = Eigen::Quaterniond(R_WG);
  const Eigen::Vector3d p_EE_tcp(0, 0, 0.12);
  const Eigen::Isometry3d X_W_EE = EndEffectorPose(g, p_EE_tcp);
  EXPECT_TRUE((X_W_EE.linear().col(2)).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((X_W_EE.linear().col(0)).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((X_W_EE * p_EE_tcp).isApprox(g.p_W_tcp, 1e-12));
  EXPECT_NEAR(X_W_EE.translation().z(), 0.17, 1e-12);  // flange 0.12 above the TCP
}

}  // namespace
}  // namespace quadsag::grasping
