#include <gtest/gtest.h>

#include "quadsag/perception/yolo_detector.hpp"

namespace quadsag::perception {
namespace {

const std::vector<std::string> kClasses = {"bottle", "box", "ball"};
constexpr int kImageW = 424, kImageH = 240;

struct FakeBox {
  // In image pixels.
  double x0, y0, x1, y1;
  float objectness;
  std::array<float, 3> class_scores;
};

// A v5 tensor [1, N, 5 + C] in network pixels.
cv::Mat V5Tensor(const std::vector<FakeBox>& boxes, const Letterbox& l) {
  const int sizes[] = {1, static_cast<int>(boxes.size()), 5 + 3};
  cv::Mat t(3, sizes, CV_32F, cv::Scalar(0));
  for (int i = 0; i < sizes[1]; ++i) {
    float* row = t.ptr<float>(0, i);
    const FakeBox& b = boxes[i];
    const double x0 = b.x0 * l.scale + l.pad_x, x1 = b.x1 * l.scale + l.pad_x;
    const double y0 = b.y0 * l.scale + l.pad_y, y1 = b.y1 * l.scale + l.pad_y;
    row[0] = static_cast<float>((x0 + x1) / 2);
    row[1] = static_cast<float>((y0 + y1) / 2);
    row[2] = static_cast<float>(x1 - x0);
    row[3] = static_cast<float>(y1 - y0);
    row[4] = b.objectness;
    for (int c = 0; c < 3; ++c) row[5 + c] = b.class_scores[c];
  }
  return t;
}

// The same boxes as v8 [1, 4 + C, N]: no objectness (folded into the class scores).
cv::Mat V8Tensor(const std::vector<FakeBox>& boxes, const Letterbox& l) {
  const cv::Mat v5 = V5Tensor(boxes, l);
  const int n = static_cast<int>(boxes.size());
  const int sizes[] = {1, 4 + 3, n};
  cv::Mat t(3, sizes, CV_32F, cv::Scalar(0));
  for (int i = 0; i < n; ++i) {
    const float* row = v5.ptr<float>(0, i);
    for (int k = 0; k < 4; ++k) t.ptr<float>(0, k)[i] = row[k];
    for (int c = 0; c < 3; ++c) t.ptr<float>(0, 4 + c)[i] = row[4] * row[5 + c];
  }
  return t;
}

const std::vector<FakeBox> kScene = {
    {100, 50, 160, 200, 0.9f, {0.9f, 0.05f, 0.0f}},  // bottle, 0.81
    {104, 54, 164, 204, 0.9f, {0.7f, 0.05f, 0.0f}},  // the same bottle again, 0.63: NMS
    {102, 52, 162, 202, 0.8f, {0.0f, 0.8f, 0.1f}},   // a box in the same place, 0.64: kept
    {300, 100, 340, 140, 0.9f, {0.0f, 0.0f, 0.2f}},  // ball below threshold, 0.18
    {380, 120, 500, 260, 0.9f, {0.0f, 0.0f, 0.6f}},  // ball cut by the image edge, 0.54
};

void ExpectScene(const std::vector<Detection>& d) {
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].class_name, "bottle");
  EXPECT_NEAR(d[0].confidence, 0.81, 1e-5);
  EXPECT_NEAR(d[0].x_min, 100, 0.5);
  EXPECT_NEAR(d[0].y_min, 50, 0.5);
  EXPECT_NEAR(d[0].x_max, 160, 0.5);
  EXPECT_NEAR(d[0].y_max, 200, 0.5);
  EXPECT_NEAR(d[0].center_u, 130, 0.5);
  EXPECT_EQ(d[1].class_name, "box");
  EXPECT_EQ(d[1].class_id, 1);
  EXPECT_NEAR(d[1].x_min, 102, 0.5);
  EXPECT_EQ(d[2].class_name, "ball");
  EXPECT_NEAR(d[2].x_min, 380, 0.5);
  EXPECT_DOUBLE_EQ(d[2].x_max, kImageW - 1);  // clipped
  EXPECT_DOUBLE_EQ(d[2].y_max, kImageH - 1);
}

TEST(LetterboxTest, KeepsAspectAndCentres) {
  const Letterbox l = Letterbox::Compute(424, 240, 640, 640);
  EXPECT_NEAR(l.scale, 640.0 / 424, 1e-12);
  EXPECT_EQ(l.pad_x, 0);
  EXPECT_EQ(l.pad_y, (640 - 362) / 2);
  EXPECT_NEAR(l.ToImageX(100 * l.scale + l.pad_x), 100, 1e-9);
  EXPECT_NEAR(l.ToImageY(77 * l.scale + l.pad_y), 77, 1e-9);

  cv::Mat image(240, 424, CV_8UC3, cv::Scalar(10, 20, 30)), resized, out;
  ApplyLetterbox(image, l, &resized, &out);
  EXPECT_EQ(out.cols, 640);
  EXPECT_EQ(out.rows, 640);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(114, 114, 114));
  EXPECT_EQ(out.at<cv::Vec3b>(320, 320), cv::Vec3b(10, 20, 30));
}

TEST(YoloDecodeTest, V5LayoutWithObjectnessAndClassWiseNms) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(DecodeYoloOutput(V5Tensor(kScene, l), kClasses, YoloDecodeOptions{}, l, kImageW,
                               kImageH, &d, &error))
      << error;
  ExpectScene(d);
}

TEST(YoloDecodeTest, V8LayoutTransposedWithoutObjectness) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(DecodeYoloOutput(V8Tensor(kScene, l), kClasses, YoloDecodeOptions{}, l, kImageW,
                               kImageH, &d, &error))
      << error;
  ExpectScene(d);
}

TEST(YoloDecodeTest, PortraitLetterboxPadsTheSides) {
  const Letterbox l = Letterbox::Compute(240, 424, 320, 320);
  EXPECT_GT(l.pad_x, 0);
  EXPECT_EQ(l.pad_y, 0);
  const std::vector<FakeBox> one = {{20, 300, 60, 400, 1.0f, {0.0f, 0.9f, 0.0f}}};
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(
      DecodeYoloOutput(V5Tensor(one, l), kClasses, YoloDecodeOptions{}, l, 240, 424, &d, &error));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].x_min, 20, 0.5);
  EXPECT_NEAR(d[0].y_max, 400, 0.5);
}

TEST(YoloDecodeTest, TwoDimensionalOutputIsAccepted) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  const cv::Mat t = V5Tensor(kScene, l);
  const cv::Mat flat(static_cast<int>(kScene.size()), 8, CV_32F,
                     const_cast<float*>(t.ptr<float>()));
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(
      DecodeYoloOutput(flat, kClasses, YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  ExpectScene(d);
}

TEST(YoloDecodeTest, NonFiniteAndPaddingOnlyBoxesAreDropped) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  cv::Mat t = V5Tensor({{100, 50, 160, 200, 0.9f, {0.9f, 0.0f, 0.0f}},
                        {100, 50, 160, 200, 0.9f, {0.9f, 0.0f, 0.0f}},
                        {100, 50, 160, 200, 0.9f, {0.0f, 0.9f, 0.0f}}},
                       l);
  t.ptr<float>(0, 0)[0] = std::numeric_limits<float>::quiet_NaN();
  // Second box moved into the top padding band (y < pad_y in network pixels).
  t.ptr<float>(0, 1)[1] = static_cast<float>(l.pad_y / 2);
  t.ptr<float>(0, 1)[3] = static_cast<float>(l.pad_y / 4);
  t.ptr<float>(0, 2)[4] = std::numeric_limits<float>::infinity();
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(DecodeYoloOutput(t, kClasses, YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  EXPECT_TRUE(d.empty());
}

TEST(YoloDecodeTest, UnknownShapesAreClearErrors) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  std::vector<Detection> d;
  std::string error;
  const int unknown[] = {1, 10, 17};
  EXPECT_FALSE(DecodeYoloOutput(cv::Mat(3, unknown, CV_32F, cv::Scalar(0)), kClasses,
                                YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  EXPECT_NE(error.find("[1, 10, 17]"), std::string::npos) << error;
  EXPECT_NE(error.find("[1, N, 8] (v5)"), std::string::npos) << error;

  const int four_d[] = {1, 3, 8, 8};
  EXPECT_FALSE(DecodeYoloOutput(cv::Mat(4, four_d, CV_32F, cv::Scalar(0)), kClasses,
                                YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  EXPECT_NE(error.find("neither"), std::string::npos) << error;

  // [1, 7, 8] is v5 with 7 boxes or v8 with 8 boxes.
  const int ambiguous[] = {1, 7, 8};
  const cv::Mat both(3, ambiguous, CV_32F, cv::Scalar(0));
  EXPECT_FALSE(
      DecodeYoloOutput(both, kClasses, YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  EXPECT_NE(error.find("set yolo.layout"), std::string::npos) << error;
  YoloDecodeOptions v8;
  v8.layout = YoloLayout::kV8;
  EXPECT_TRUE(DecodeYoloOutput(both, kClasses, v8, l, kImageW, kImageH, &d, &error)) << error;

  // An explicit layout the tensor does not fit.
  YoloDecodeOptions v5;
  v5.layout = YoloLayout::kV5;
  EXPECT_FALSE(
      DecodeYoloOutput(V8Tensor(kScene, l), kClasses, v5, l, kImageW, kImageH, &d, &error));

  const cv::Mat doubles(5, 8, CV_64F, cv::Scalar(0));
  EXPECT_FALSE(
      DecodeYoloOutput(doubles, kClasses, YoloDecodeOptions{}, l, kImageW, kImageH, &d, &error));
  EXPECT_NE(error.find("float32"), std::string::npos);
}

TEST(YoloDecodeTest, MaxDetectionsCapsTheOutput) {
  const Letterbox l = Letterbox::Compute(kImageW, kImageH, 640, 640);
  std::vector<FakeBox> many;
  for (int i = 0; i < 20; ++i)
    many.push_back({10.0 + 20 * i, 10, 25.0 + 20 * i, 30, 1.0f, {0.5f + 0.01f * i, 0, 0}});
  YoloDecodeOptions options;
  options.max_detections = 5;
  std::vector<Detection> d;
  std::string error;
  ASSERT_TRUE(
      DecodeYoloOutput(V5Tensor(many, l), kClasses, options, l, kImageW, kImageH, &d, &error));
  ASSERT_EQ(d.size(), 5u);
  EXPECT_NEAR(d[0].confidence, 0.69, 1e-5);
}

}  // namespace
}  // namespace quadsag::perception
