#pragma once
// Shared by the model tests: the project's robot description.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "quadsag/model/description.hpp"

namespace quadsag::model::testing {

inline std::string RobotYamlPath() {
  return std::string(QUADSAG_SOURCE_DIR) + "/configs/robot/robot.yaml";
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline RobotDescription LoadProjectRobot() {
  RobotDescription desc;
  std::string error;
  const bool ok = LoadRobotDescription(RobotYamlPath(), &desc, &error);
  EXPECT_TRUE(ok) << error;
  return desc;
}

}  // namespace quadsag::model::testing
