#include "quadsag/perception/color_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "synthetic.hpp"

namespace quadsag::perception {
namespace {

using testing::Background;
using testing::DrawCircle;
using testing::DrawRect;

std::unique_ptr<ColorDetector> MakeDetector(const ColorDetectorConfig& config) {
  std::string error;
  auto detector = ColorDetector::Create(config, &error);
  EXPECT_NE(detector, nullptr) << error;
  return detector;
}

std::vector<Detection> DetectAll(ColorDetector* detector, const cv::Mat& rgb,
                                 ColorEncoding encoding = ColorEncoding::kRgb8) {
  std::vector<Detection> detections;
  std::string error;
  EXPECT_TRUE(detector->Detect({rgb.data, rgb.cols, rgb.rows, encoding}, &detections, &error))
      << error;
  return detections;
}

void ExpectBox(const Detection& d, double x0, double y0, double x1, double y1, double tol = 2) {
  EXPECT_NEAR(d.x_min, x0, tol);
  EXPECT_NEAR(d.y_min, y0, tol);
  EXPECT_NEAR(d.x_max, x1, tol);
  EXPECT_NEAR(d.y_max, y1, tol);
}

TEST(ColorDetectorTest, ShadedRectangleBoxWithinTwoPixels) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 100, 60, 160, 180, testing::kRed);
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_EQ(detections[0].class_name, "bottle");
  ExpectBox(detections[0], 100, 60, 160, 180);
  EXPECT_NEAR(detections[0].center_u, 130, 1);
  EXPECT_NEAR(detections[0].center_v, 120, 1);
  EXPECT_GT(detections[0].confidence, 0.5f);
  EXPECT_LE(detections[0].confidence, 1.0f);
}

TEST(ColorDetectorTest, ShadedCircleEveryClass) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  const std::vector<std::pair<cv::Vec3b, std::string>> objects = {
      {testing::kRed, "bottle"},
      {testing::kBlue, "box"},
      {testing::kGreen, "ball"},
      {testing::kYellow, "yellow_ball"}};
  for (const auto& [albedo, name] : objects) {
    cv::Mat rgb = Background();
    DrawCircle(&rgb, 300, 120, 30, albedo);
    const auto detections = DetectAll(detector.get(), rgb);
    ASSERT_EQ(detections.size(), 1u) << name;
    EXPECT_EQ(detections[0].class_name, name);
    ExpectBox(detections[0], 270, 90, 330, 150);
    EXPECT_NEAR(detections[0].center_u, 300, 1) << name;
    EXPECT_NEAR(detections[0].center_v, 120, 1) << name;
  }
}

TEST(ColorDetectorTest, BgrInputGivesTheSameDetection) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 20, 30, 70, 90, testing::kBlue);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const auto from_rgb = DetectAll(detector.get(), rgb);
  const auto from_bgr = DetectAll(detector.get(), bgr, ColorEncoding::kBgr8);
  ASSERT_EQ(from_rgb.size(), 1u);
  ASSERT_EQ(from_bgr.size(), 1u);
  EXPECT_EQ(from_bgr[0].class_name, "box");
  EXPECT_EQ(from_bgr[0].x_min, from_rgb[0].x_min);
  EXPECT_EQ(from_bgr[0].y_max, from_rgb[0].y_max);
  // Read as RGB, the BGR image has a red box and no blue one.
  const auto wrong = DetectAll(detector.get(), bgr, ColorEncoding::kRgb8);
  for (const auto& d : wrong) EXPECT_NE(d.class_name, "box");
}

// Hue on both sides of 0 (175 and 5 in OpenCV units) must form one red blob.
TEST(ColorDetectorTest, RedHueWrapsAroundZero) {
  cv::Mat hsv(100, 120, CV_8UC3, cv::Scalar(0, 0, 110));  // grey
  hsv(cv::Rect(20, 20, 40, 50)).setTo(cv::Scalar(175, 200, 200));
  hsv(cv::Rect(60, 20, 40, 50)).setTo(cv::Scalar(5, 200, 200));
  cv::Mat rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);

  ColorDetectorConfig config = testing::ProjectConfig().color;
  config.classes = {ColorClassConfig{"red", {170, 10}, {100, 255}, {50, 255}}};
  auto wrapping = MakeDetector(config);
  auto detections = DetectAll(wrapping.get(), rgb);
  ASSERT_EQ(detections.size(), 1u);
  ExpectBox(detections[0], 20, 20, 99, 69);

  // Without the wrap only the upper half of the range is seen.
  config.classes = {ColorClassConfig{"red", {170, 180}, {100, 255}, {50, 255}}};
  auto upper_only = MakeDetector(config);
  detections = DetectAll(upper_only.get(), rgb);
  ASSERT_EQ(detections.size(), 1u);
  ExpectBox(detections[0], 20, 20, 59, 69);
}

TEST(ColorDetectorTest, TwoObjectsOfDifferentClasses) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 40, 50, 90, 200, testing::kRed);
  DrawCircle(&rgb, 320, 100, 25, testing::kGreen);
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 2u);
  const Detection* bottle = nullptr;
  const Detection* ball = nullptr;
  for (const auto& d : detections) {
    if (d.class_name == "bottle") bottle = &d;
    if (d.class_name == "ball") ball = &d;
  }
  ASSERT_NE(bottle, nullptr);
  ASSERT_NE(ball, nullptr);
  ExpectBox(*bottle, 40, 50, 90, 200);
  ExpectBox(*ball, 295, 75, 345, 125);
}

TEST(ColorDetectorTest, MinimumAreaRejectsSpecks) {
  ColorDetectorConfig config = testing::ProjectConfig().color;
  config.min_area_px = 30;
  auto detector = MakeDetector(config);
  cv::Mat rgb = Background();
  // 5 x 5 = 25 px specks survive the 3 x 3 opening but not the minimum area.
  for (int i = 0; i < 8; ++i) DrawRect(&rgb, 20 + 40 * i, 200, 24 + 40 * i, 204, testing::kRed);
  DrawRect(&rgb, 200, 50, 209, 59, testing::kRed);  // 100 px: a real (small) object
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 1u);
  ExpectBox(detections[0], 200, 50, 209, 59);
  EXPECT_EQ(detections[0].area_px, 100);
}

TEST(ColorDetectorTest, OpeningRemovesSinglePixelNoise) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  cv::RNG rng(7);
  for (int i = 0; i < 300; ++i)
    rgb.at<cv::Vec3b>(rng.uniform(0, rgb.rows), rng.uniform(0, rgb.cols)) = testing::kRed;
  EXPECT_TRUE(DetectAll(detector.get(), rgb).empty());
}

TEST(ColorDetectorTest, LargerObjectIsMoreConfident) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 20, 20, 30, 30, testing::kRed);
  DrawRect(&rgb, 200, 40, 260, 140, testing::kRed);
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 2u);
  // Most confident first.
  EXPECT_NEAR(detections[0].x_min, 200, 2);
  EXPECT_GT(detections[0].confidence, detections[1].confidence);
}

TEST(ColorDetectorTest, KeepsAtMostTheConfiguredNumberPerClass) {
  ColorDetectorConfig config = testing::ProjectConfig().color;
  config.max_detections_per_class = 2;
  auto detector = MakeDetector(config);
  cv::Mat rgb = Background();
  for (int i = 0; i < 4; ++i)
    DrawRect(&rgb, 20 + 80 * i, 50, 50 + 80 * i + 5 * i, 100, testing::kRed);
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_GE(detections[0].confidence, detections[1].confidence);
}

TEST(ColorDetectorTest, ReusesBuffersAcrossFrames) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 100, 60, 160, 180, testing::kRed);
  DetectAll(detector.get(), rgb);
  const uint8_t* mask_data = detector->mask(0).data;
  DrawRect(&rgb, 10, 10, 30, 30, testing::kBlue);
  DetectAll(detector.get(), rgb);
  EXPECT_EQ(detector->mask(0).data, mask_data);
}

TEST(ColorDetectorTest, RejectsEmptyImageAndBadConfig) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  std::vector<Detection> detections;
  std::string error;
  EXPECT_FALSE(detector->Detect({nullptr, 10, 10, ColorEncoding::kRgb8}, &detections, &error));
  EXPECT_NE(error.find("empty image"), std::string::npos);

  ColorDetectorConfig bad = testing::ProjectConfig().color;
  bad.morphology.open_kernel = 4;
  EXPECT_EQ(ColorDetector::Create(bad, &error), nullptr);
  EXPECT_NE(error.find("open_kernel"), std::string::npos) << error;
}

// The run-based labelling against OpenCV's on the detector's own mask: random red shapes that
// touch, nest, and meet only at corners (8-connectivity).
TEST(ColorDetectorTest, ComponentsMatchOpenCvLabelling) {
  ColorDetectorConfig config = testing::ProjectConfig().color;
  config.morphology = {1, 1};
  config.min_area_px = 1;
  config.max_detections_per_class = 1000;
  auto detector = MakeDetector(config);
  cv::RNG rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat rgb = Background();
    for (int i = 0; i < 25; ++i) {
      const cv::Point a(rng.uniform(0, rgb.cols), rng.uniform(0, rgb.rows));
      const cv::Point b = a + cv::Point(rng.uniform(-40, 40), rng.uniform(-40, 40));
      if (i % 3 == 0)
        cv::line(rgb, a, b, cv::Scalar(200, 30, 30), 1, cv::LINE_8);
      else if (i % 3 == 1)
        cv::circle(rgb, a, rng.uniform(1, 20), cv::Scalar(200, 30, 30), 2);
      else
        cv::rectangle(rgb, a, b, cv::Scalar(200, 30, 30), cv::FILLED);
    }
    const auto detections = DetectAll(detector.get(), rgb);
    cv::Mat labels, stats, centroids;
    const int count =
        cv::connectedComponentsWithStats(detector->mask(0), labels, stats, centroids, 8, CV_32S);
    std::vector<const Detection*> bottles;
    for (const auto& d : detections)
      if (d.class_name == "bottle") bottles.push_back(&d);
    ASSERT_EQ(static_cast<int>(bottles.size()), count - 1) << trial;
    for (int label = 1; label < count; ++label) {
      const int* st = stats.ptr<int>(label);
      const auto match = std::find_if(bottles.begin(), bottles.end(), [&](const Detection* d) {
        return d->x_min == st[cv::CC_STAT_LEFT] && d->y_min == st[cv::CC_STAT_TOP] &&
               d->area_px == st[cv::CC_STAT_AREA];
      });
      ASSERT_NE(match, bottles.end()) << trial << " label " << label;
      EXPECT_EQ((*match)->x_max, st[cv::CC_STAT_LEFT] + st[cv::CC_STAT_WIDTH] - 1);
      EXPECT_EQ((*match)->y_max, st[cv::CC_STAT_TOP] + st[cv::CC_STAT_HEIGHT] - 1);
      EXPECT_NEAR((*match)->center_u, centroids.at<double>(label, 0), 1e-9);
      EXPECT_NEAR((*match)->center_v, centroids.at<double>(label, 1), 1e-9);
    }
  }
}

TEST(ColorDetectorTest, UShapeIsOneObject) {
  auto detector = MakeDetector(testing::ProjectConfig().color);
  cv::Mat rgb = Background();
  DrawRect(&rgb, 100, 50, 110, 150, testing::kRed);   // left arm
  DrawRect(&rgb, 150, 50, 160, 150, testing::kRed);   // right arm
  DrawRect(&rgb, 100, 140, 160, 150, testing::kRed);  // joined at the bottom only
  const auto detections = DetectAll(detector.get(), rgb);
  ASSERT_EQ(detections.size(), 1u);
  ExpectBox(detections[0], 100, 50, 160, 150);
}

TEST(HueDistanceTest, WrapsAtOneEighty) {
  EXPECT_DOUBLE_EQ(HueDistance(175, 5), 10);
  EXPECT_DOUBLE_EQ(HueDistance(5, 175), 10);
  EXPECT_DOUBLE_EQ(HueDistance(60, 90), 30);
}

}  // namespace
}  // namespace quadsag::perception
