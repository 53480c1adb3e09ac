// Loads hand-written ONNX graphs through YoloDetector's real code path (file checks,
// readNetFromONNX, warm-up, letterbox, blob, forward, decode).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "onnx_writer.hpp"
#include "quadsag/perception/pipeline.hpp"
#include "quadsag/perception/yolo_detector.hpp"
#include "synthetic.hpp"

namespace quadsag::perception {
namespace {

namespace onnx = testing::onnx;

constexpr int kInput = 16;                      // network input side
constexpr int kRows = kInput * kInput * 3 / 6;  // boxes in the fake output

class YoloModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(QUADSAG_BINARY_DIR) / "perception_test_models" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
  }

  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  // output = Reshape(images, [1, 128, 6]) * 0 + bias: a v5 head with one class whose answer is
  // fixed by `bias` yet still computed from the input tensor.
  std::string FixedV5Model(const std::vector<float>& first_row) {
    std::vector<float> bias(kRows * 6, 0.0f);
    std::copy(first_row.begin(), first_row.end(), bias.begin());
    const std::string model = onnx::Model(
        {onnx::Node("Reshape", {"images", "shape"}, "flat"),
         onnx::Node("Mul", {"flat", "zero"}, "zeroed"),
         onnx::Node("Add", {"zeroed", "bias"}, "output")},
        {onnx::Int64Tensor("shape", {1, kRows, 6}), onnx::FloatTensor("zero", {}, {0.0f}),
         onnx::FloatTensor("bias", {1, kRows, 6}, bias)},
        onnx::ValueInfo("images", {1, 3, kInput, kInput}),
        onnx::ValueInfo("output", {1, kRows, 6}));
    return Write("fixed_v5.onnx", model);
  }

  YoloConfig Config(const std::string& model, const std::vector<std::string>& classes) {
    std::string names;
    for (const auto& c : classes) names += c + "\n";
    YoloConfig c;
    c.model_path = model;
    c.class_names_path = Write("classes.txt", names);
    c.input_width = c.input_height = kInput;
    return c;
  }

  std::filesystem::path dir_;
};

TEST_F(YoloModelTest, LoadsAndRunsASmallOnnxGraph) {
  // In network pixels: centre (8, 8), 8 x 4, objectness 1, class score 0.9.
  std::string error;
  auto detector =
      YoloDetector::Load(Config(FixedV5Model({8, 8, 8, 4, 1.0f, 0.9f}), {"bottle"}), &error);
  ASSERT_NE(detector, nullptr) << error;
  // A 32 x 16 image is scaled by 0.5 into 16 x 8 with 4 rows of padding above and below.
  cv::Mat image(16, 32, CV_8UC3, cv::Scalar(50, 60, 70));
  std::vector<Detection> d;
  ASSERT_TRUE(
      detector->Detect({image.data, image.cols, image.rows, ColorEncoding::kRgb8}, &d, &error))
      << error;
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].class_name, "bottle");
  EXPECT_NEAR(d[0].confidence, 0.9, 1e-5);
  EXPECT_NEAR(d[0].x_min, 8, 1e-4);
  EXPECT_NEAR(d[0].x_max, 24, 1e-4);
  EXPECT_NEAR(d[0].y_min, 4, 1e-4);
  EXPECT_NEAR(d[0].y_max, 12, 1e-4);
}

TEST_F(YoloModelTest, PipelineWithTheYoloBackend) {
  DetectorConfig config = testing::ProjectConfig();
  config.backend = "yolo";
  config.default_target = "bottle";
  config.yolo = Config(FixedV5Model({8, 8, 8, 4, 1.0f, 0.9f}), {"bottle"});
  std::string error;
  auto pipeline = DetectionPipeline::Create(config, &error);
  ASSERT_NE(pipeline, nullptr) << error;
  EXPECT_TRUE(pipeline->KnowsClass("bottle"));
  EXPECT_FALSE(pipeline->KnowsClass("box"));
  cv::Mat image(16, 32, CV_8UC3, cv::Scalar(0, 0, 0));
  std::vector<uint8_t> depth(32 * 16 * 2, 0);
  FrameInput in;
  in.color = {image.data, 32, 16, ColorEncoding::kRgb8};
  in.color_intrinsics = {32, 16, 20, 20, 15.5, 7.5};
  in.depth = {depth.data(), 32, 16};
  in.depth_intrinsics = in.color_intrinsics;
  in.depth_max = 5;
  FrameResult out;
  ASSERT_TRUE(pipeline->Process(in, &out, &error)) << error;
  EXPECT_TRUE(out.track.seen);
  EXPECT_FALSE(out.target_3d_valid);  // no depth measurements
}

TEST_F(YoloModelTest, OutputShapeThatFitsNoLayoutFailsAtLoad) {
  // Six columns are v5 for one class, not for three.
  std::string error;
  auto detector = YoloDetector::Load(
      Config(FixedV5Model({8, 8, 8, 4, 1.0f, 0.9f}), {"bottle", "box", "ball"}), &error);
  EXPECT_EQ(detector, nullptr);
  EXPECT_NE(error.find("[1, 128, 6]"), std::string::npos) << error;
}

TEST_F(YoloModelTest, MissingModelFile) {
  std::string error;
  auto detector = YoloDetector::Load(Config((dir_ / "nope.onnx").string(), {"bottle"}), &error);
  EXPECT_EQ(detector, nullptr);
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}

TEST_F(YoloModelTest, GarbageModelFile) {
  std::string error;
  auto detector = YoloDetector::Load(
      Config(Write("garbage.onnx", "this is not a protobuf"), {"bottle"}), &error);
  EXPECT_EQ(detector, nullptr);
  EXPECT_NE(error.find("cannot load ONNX model"), std::string::npos) << error;
}

TEST_F(YoloModelTest, MissingOrEmptyClassNames) {
  YoloConfig config = Config(FixedV5Model({8, 8, 8, 4, 1.0f, 0.9f}), {"bottle"});
  config.class_names_path = (dir_ / "missing.txt").string();
  std::string error;
  EXPECT_EQ(YoloDetector::Load(config, &error), nullptr);
  EXPECT_NE(error.find("cannot open class names"), std::string::npos) << error;
  config.class_names_path = Write("empty.txt", "\n  \n");
  EXPECT_EQ(YoloDetector::Load(config, &error), nullptr);
  EXPECT_NE(error.find("has no names"), std::string::npos) << error;
}

}  // namespace
}  // namespace quadsag::perception
