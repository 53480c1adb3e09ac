#include "quadsag/perception/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "synthetic.hpp"

namespace quadsag::perception {
namespace {

TEST(DetectorConfigTest, ProjectConfigLoads) {
  const DetectorConfig c = testing::ProjectConfig();
  EXPECT_EQ(c.backend, "color");
  ASSERT_EQ(c.color.classes.size(), 4u);
  EXPECT_TRUE(c.color.classes[0].HueWraps());
  EXPECT_FALSE(c.yolo.has_value());
}

std::string Load(const std::string& text) {
  DetectorConfig c;
  std::string error;
  if (config::LoadYamlString(text, "test.yaml", &c, &error)) return "";
  return error;
}

constexpr const char* kBase = R"(
backend: color
default_target: bottle
color:
  classes:
    - {name: bottle, hue: [170, 10], saturation: [100, 255], value: [40, 255]}
  morphology: {open_kernel: 3, close_kernel: 5}
  min_area_px: 30
  full_confidence_area_px: 400
  max_detections_per_class: 5
tracker: {gate_px: 60, lost_after_frames: 10}
depth: {core_fraction: 0.5, min_valid_fraction: 0.1}
)";

std::string With(const std::string& from, const std::string& to) {
  std::string text = kBase;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(DetectorConfigTest, PreciseErrors) {
  EXPECT_EQ(Load(kBase), "");
  EXPECT_NE(Load(With("backend: color", "backend: sonar")).find("backend"), std::string::npos);
  EXPECT_NE(Load(With("backend: color", "backend: yolo")).find("no yolo section"),
            std::string::npos);
  EXPECT_NE(Load(With("default_target: bottle", "default_target: cup")).find("cup"),
            std::string::npos);
  EXPECT_NE(Load(With("hue: [170, 10]", "hue: [170, 190]")).find("hue"), std::string::npos);
  EXPECT_NE(Load(With("saturation: [100, 255]", "saturation: [200, 100]")).find("saturation"),
            std::string::npos);
  EXPECT_NE(Load(With("open_kernel: 3", "open_kernel: 4")).find("odd"), std::string::npos);
  EXPECT_NE(Load(With("gate_px: 60", "gate_px: -1")).find("gate_px"), std::string::npos);
}

TEST(DetectorConfigTest, YoloPathsAreRelativeToTheConfigFile) {
  const auto dir = std::filesystem::path(QUADSAG_BINARY_DIR) / "perception_config_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "detector.yaml";
  std::ofstream(file) << With("backend: color", "backend: yolo") +
                             "yolo: {model_path: m/y.onnx, class_names_path: /abs/names.txt}\n";
  DetectorConfig c;
  std::string error;
  ASSERT_TRUE(LoadDetectorConfig(file.string(), &c, &error)) << error;
  ASSERT_TRUE(c.yolo.has_value());
  EXPECT_EQ(c.yolo->model_path, (dir / "m/y.onnx").string());
  EXPECT_EQ(c.yolo->class_names_path, "/abs/names.txt");
  EXPECT_EQ(c.yolo->layout, "auto");
}

}  // namespace
}  // namespace quadsag::perception
