#include "quadsag/model/description.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.hpp"

namespace quadsag::model {
namespace {

using testing::LoadProjectRobot;
using testing::ReadText;

std::string ArmText() {
  return ReadText(std::string(QUADSAG_SOURCE_DIR) + "/configs/robot/arm.yaml");
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos == std::string::npos) return s;
  return s.replace(pos, from.size(), to);
}

// 1-based line of the first occurrence of `needle`.
int LineOf(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

std::string ArmError(const std::string& text) {
  ArmDescription arm;
  std::string error;
  EXPECT_FALSE(LoadArmDescriptionString(text, "arm.yaml", &arm, &error));
  return error;
}

std::string Line(int n) {
  return " (line " + std::to_string(n) + ")";
}

TEST(RobotDescription, ProjectFilesLoad) {
  const RobotDescription d = LoadProjectRobot();
  EXPECT_EQ(d.name, "quadsag_hyq_gen3");
  EXPECT_DOUBLE_EQ(d.trunk.link.inertial.mass, 58.96);
  ASSERT_EQ(d.legs.legs.size(), 4u);
  EXPECT_EQ(d.legs.legs[3].name, "rh");
  EXPECT_DOUBLE_EQ(d.legs.legs[2].hip.inertial.com.x(), 0.16931);  // hind hip via YAML alias
  ASSERT_EQ(d.arm.joints.size(), 7u);
  EXPECT_FALSE(d.arm.joints[0].limit.has_value());  // continuous
  ASSERT_TRUE(d.arm.joints[1].limit.has_value());
  EXPECT_DOUBLE_EQ(d.arm.joints[1].limit->upper, 2.24);
  EXPECT_DOUBLE_EQ(d.gripper.inertial.mass, 0.925);
  EXPECT_DOUBLE_EQ(d.gripper.tool_centre_offset.z(), 0.120);
  ASSERT_NE(d.camera.FindMode(424, 240), nullptr);
  EXPECT_DOUBLE_EQ(d.camera.FindMode(424, 240)->fx, 314.625);
  ASSERT_NE(d.camera.FindMode(640, 480), nullptr);
  EXPECT_DOUBLE_EQ(d.camera.FindMode(640, 480)->cy, 232.40);
  EXPECT_EQ(d.camera.FindMode(100, 100), nullptr);
  // Every link has at least one shape for the simulator and the renderer.
  for (const auto& l : d.arm.links) EXPECT_FALSE(l.shapes.empty()) << l.name;
}

TEST(RobotDescription, ArmFileAsIsLoads) {
  ArmDescription arm;
  std::string error;
  EXPECT_TRUE(LoadArmDescriptionString(ArmText(), "arm.yaml", &arm, &error)) << error;
}

TEST(RobotDescription, RejectsMissingLink) {
  const std::string text = Replace(ArmText(), "child: half_arm_2", "child: half_arm_X");
  EXPECT_EQ(ArmError(text),
            "arm.yaml: joints[2].child: no link named 'half_arm_X' (links: base_link, "
            "shoulder_link, half_arm_1, half_arm_2, forearm, sph_wrist_1, sph_wrist_2, "
            "bracelet_link)" +
                Line(LineOf(text, "child: half_arm_X")));
}

TEST(RobotDescription, RejectsBrokenChain) {
  const std::string text =
      Replace(ArmText(), "joint_5, parent: forearm", "joint_5, parent: half_arm_2");
  EXPECT_EQ(ArmError(text),
            "arm.yaml: joints[4].parent: 'half_arm_2' breaks the serial chain: expected "
            "'forearm'" +
                Line(LineOf(text, "joint_5, parent")));
}

TEST(RobotDescription, RejectsNegativeMass) {
  const std::string text = Replace(ArmText(), "mass: 1.1636", "mass: -1.1636");
  EXPECT_EQ(ArmError(text), "arm.yaml: links[2].inertial: mass must be positive, got -1.1636" +
                                Line(LineOf(text, "{mass: -1.1636")));
}

TEST(RobotDescription, RejectsNonPositiveDefiniteInertia) {
  const std::string text =
      Replace(ArmText(),
              "{ixx: 0.008147, ixy: -0.000001, ixz: 0, iyy: 0.000631, iyz: -0.0005, izz: 0.008316}",
              "{ixx: 1, ixy: 0, ixz: 0, iyy: 1, iyz: 0, izz: -1}");
  EXPECT_EQ(ArmError(text),
            "arm.yaml: links[4].inertial: inertia is not positive definite (principal moments "
            "[-1, 1, 1])" +
                Line(LineOf(text, "{mass: 0.9302")));
}

TEST(RobotDescription, RejectsUnrealisableInertia) {
  const std::string text =
      Replace(ArmText(),
              "{ixx: 0.008147, ixy: -0.000001, ixz: 0, iyy: 0.000631, iyz: -0.0005, izz: 0.008316}",
              "{ixx: 1, ixy: 0, ixz: 0, iyy: 1, iyz: 0, izz: 3}");
  EXPECT_EQ(ArmError(text),
            "arm.yaml: links[4].inertial: inertia is not physically realisable: principal "
            "moment 3 exceeds the sum of the other two ([1, 1, 3])" +
                Line(LineOf(text, "{mass: 0.9302")));
}

TEST(RobotDescription, RejectsReversedLimits) {
  const std::string text = Replace(ArmText(), "limit: {lower: -2.24, upper: 2.24}",
                                   "limit: {lower: 2.24, upper: -2.24}");
  EXPECT_EQ(ArmError(text),
            "arm.yaml: joints[1].limit: lower limit 2.24 is not below upper limit -2.24" +
                Line(LineOf(text, "{lower: 2.24")));
}

TEST(RobotDescription, RejectsNonUnitAxis) {
  const std::string text =
      Replace(ArmText(), "joint_4, parent: half_arm_2, child: forearm, axis: [0, 0, 1]",
              "joint_4, parent: half_arm_2, child: forearm, axis: [0, 0, 2]");
  EXPECT_EQ(ArmError(text), "arm.yaml: joints[3]: axis [0, 0, 2] is not a unit vector (norm 2)" +
                                Line(LineOf(text, "{name: joint_4")));
}

TEST(RobotDescription, RejectsHomeOutsideLimits) {
  const std::string text = Replace(ArmText(), "home_q: [0, 0.26,", "home_q: [0, 2.5,");
  EXPECT_EQ(ArmError(text), "arm.yaml: home_q[1]: 2.5 is outside joint_2's limits [-2.24, 2.24]" +
                                Line(LineOf(text, "2.5, 3.14")));
}

TEST(RobotDescription, RejectsShapeWithoutSize) {
  const std::string text =
      Replace(ArmText(), "{type: box, size: [0.09, 0.025, 0.02], ", "{type: box, ");
  EXPECT_EQ(ArmError(text), "arm.yaml: links[7].shapes[1]: a box needs size [x, y, z]" +
                                Line(LineOf(text, "{type: box, pose")));
}

TEST(RobotDescription, ConfigLibraryErrorsCarryTheKey) {
  // Missing and unknown keys are reported by quadsag::config with the key path.
  const std::string missing =
      Replace(ArmText(), "velocity_limit: 1.3963, effort_limit: 39}", "effort_limit: 39}");
  EXPECT_NE(ArmError(missing).find("arm.yaml: joints[0].velocity_limit: missing required key"),
            std::string::npos)
      << ArmError(missing);
  const std::string unknown =
      Replace(ArmText(), "effort_limit: 39}", "effort_limit: 39, damping: 1}");
  EXPECT_NE(ArmError(unknown).find("arm.yaml: joints[0].damping: unknown key"), std::string::npos)
      << ArmError(unknown);
}

class TempRobotDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("quadsag_model_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const std::filesystem::path src = std::string(QUADSAG_SOURCE_DIR) + "/configs/robot";
    for (const auto& e : std::filesystem::directory_iterator(src))
      std::filesystem::copy_file(e.path(), dir_ / e.path().filename(),
                                 std::filesystem::copy_options::overwrite_existing);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(TempRobotDir, CopiedDescriptionLoads) {
  RobotDescription d;
  std::string error;
  EXPECT_TRUE(LoadRobotDescription(Path("robot.yaml"), &d, &error)) << error;
}

TEST_F(TempRobotDir, MissingPartFileIsNamed) {
  Write("robot.yaml",
        Replace(ReadText(Path("robot.yaml")), "camera: camera.yaml", "camera: nope.yaml"));
  RobotDescription d;
  std::string error;
  EXPECT_FALSE(LoadRobotDescription(Path("robot.yaml"), &d, &error));
  EXPECT_EQ(error, Path("nope.yaml") + ": cannot open file");
}

TEST_F(TempRobotDir, LegHomeOutsideLimitsIsRejected) {
  const std::string text = Replace(ReadText(Path("legs.yaml")), "home_q: [-0.2, 0.75, -1.5]",
                                   "home_q: [-0.2, 0.75, -0.1]");
  Write("legs.yaml", text);
  RobotDescription d;
  std::string error;
  EXPECT_FALSE(LoadRobotDescription(Path("robot.yaml"), &d, &error));
  EXPECT_EQ(error, Path("legs.yaml") +
                       ": legs[0]: home_q KFE -0.1 is outside its limits [-2.44346, -0.349066]" +
                       Line(LineOf(text, "- name: lf")));
}

TEST_F(TempRobotDir, LegAxisMustBeHyqTopology) {
  const std::string text =
      Replace(ReadText(Path("legs.yaml")), "haa_axis: [-1, 0, 0]", "haa_axis: [0, 0, 1]");
  Write("legs.yaml", text);
  RobotDescription d;
  std::string error;
  EXPECT_FALSE(LoadRobotDescription(Path("robot.yaml"), &d, &error));
  EXPECT_EQ(error, Path("legs.yaml") +
                       ": legs[0]: haa_axis must be [1, 0, 0] or [-1, 0, 0], got [0, 0, 1]" +
                       Line(LineOf(text, "name: lf")));
}

TEST_F(TempRobotDir, TrunkNegativeMassIsRejected) {
  const std::string text = Replace(ReadText(Path("trunk.yaml")), "mass: 58.96", "mass: -58.96");
  Write("trunk.yaml", text);
  RobotDescription d;
  std::string error;
  EXPECT_FALSE(LoadRobotDescription(Path("robot.yaml"), &d, &error));
  EXPECT_EQ(error, Path("trunk.yaml") + ": link.inertial: mass must be positive, got -58.96" +
                       Line(LineOf(text, "mass: -58.96")));
}

}  // namespace
}  // namespace quadsag::model
