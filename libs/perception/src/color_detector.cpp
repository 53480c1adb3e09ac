#include "quadsag/perception/color_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace quadsag::perception {
namespace {

constexpr double kHuePeriod = 180.0;  // OpenCV's 8-bit hue

cv::Mat SquareKernel(int size) {
  return cv::getStructuringElement(cv::MORPH_RECT, cv::Size(size, size));
}

// Centre and half width of a class hue range, on the hue circle.
void HueCentre(const ColorClassConfig& c, double* centre, double* half_width) {
  const double width = c.HueWraps() ? c.hue[1] + kHuePeriod - c.hue[0] : c.hue[1] - c.hue[0];
  *half_width = std::max(0.5, width / 2);
  *centre = std::fmod(c.hue[0] + width / 2, kHuePeriod);
}

}  // namespace

double HueDistance(double a, double b) {
  const double d = std::fabs(std::fmod(a - b, kHuePeriod));
  return std::min(d, kHuePeriod - d);
}

std::unique_ptr<ColorDetector> ColorDetector::Create(const ColorDetectorConfig& config,
                                                     std::string* error) {
  std::string why;
  if (!config.IsValid(&why)) {
    if (error) *error = "colour detector config: " + why;
    return nullptr;
  }
  return std::unique_ptr<ColorDetector>(new ColorDetector(config));
}

ColorDetector::ColorDetector(ColorDetectorConfig config) : config_(std::move(config)) {
  open_kernel_ = SquareKernel(config_.morphology.open_kernel);
  close_kernel_ = SquareKernel(config_.morphology.close_kernel);
  masks_.resize(config_.classes.size());
}

bool ColorDetector::Detect(const ColorImageView& image, std::vector<Detection>* detections,
                           std::string* error) {
  detections->clear();
  if (image.data == nullptr || image.width <= 0 || image.height <= 0) {
    if (error) *error = "colour detector: empty image";
    return false;
  }
  // The caller's buffer is only read.
  const cv::Mat color(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.data));
  cv::cvtColor(color, hsv_,
               image.encoding == ColorEncoding::kRgb8 ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
  for (int k = 0; k < static_cast<int>(config_.classes.size()); ++k) {
    Segment(k);
    ExtractBlobs(k, detections);
  }
  return true;
}

void ColorDetector::Segment(int k) {
  const ColorClassConfig& c = config_.classes[k];
  cv::Mat& mask = masks_[k];
  const cv::Scalar s_v_lo(0, c.saturation[0], c.value[0]);
  const cv::Scalar s_v_hi(0, c.saturation[1], c.value[1]);
  if (!c.HueWraps()) {
    cv::inRange(hsv_, cv::Scalar(c.hue[0], s_v_lo[1], s_v_lo[2]),
                cv::Scalar(c.hue[1], s_v_hi[1], s_v_hi[2]), mask);
  } else {
    // Red: [lo, 180) and [0, hi].
    cv::inRange(hsv_, cv::Scalar(c.hue[0], s_v_lo[1], s_v_lo[2]),
                cv::Scalar(kHuePeriod, s_v_hi[1], s_v_hi[2]), mask);
    cv::inRange(hsv_, cv::Scalar(0, s_v_lo[1], s_v_lo[2]),
                cv::Scalar(c.hue[1], s_v_hi[1], s_v_hi[2]), scratch_mask_);
    cv::bitwise_or(mask, scratch_mask_, mask);
  }
  // Opening removes specks, closing fills the holes that highlights and dark edges leave.
  if (config_.morphology.open_kernel > 1) {
    cv::erode(mask, morph_tmp_, open_kernel_);
    cv::dilate(morph_tmp_, mask, open_kernel_);
  }
  if (config_.morphology.close_kernel > 1) {
    cv::dilate(mask, morph_tmp_, close_kernel_);
    cv::erode(morph_tmp_, mask, close_kernel_);
  }
}

double ColorDetector::HueFit(int k, const cv::Rect& box, int label) const {
  double centre = 0, half_width = 1;
  HueCentre(config_.classes[k], &centre, &half_width);
  double deviation_sum = 0;
  int count = 0;
  for (int v = box.y; v < box.y + box.height; ++v) {
    const int32_t* labels = labels_.ptr<int32_t>(v);
    const cv::Vec3b* hsv = hsv_.ptr<cv::Vec3b>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (labels[u] != label) continue;
      deviation_sum += std::min(1.0, HueDistance(hsv[u][0], centre) / half_width);
      ++count;
    }
  }
  // 1 at the profile centre, 0.5 at its edge.
  return count == 0 ? 0.0 : 1.0 - 0.5 * deviation_sum / count;
}

void ColorDetector::ExtractBlobs(int k, std::vector<Detection>* detections) {
  const int count =
      cv::connectedComponentsWithStats(masks_[k], labels_, stats_, centroids_, 8, CV_32S);
  const std::size_t first = detections->size();
  for (int label = 1; label < count; ++label) {
    const int* s = stats_.ptr<int>(label);
    const int area = s[cv::CC_STAT_AREA];
    if (area < config_.min_area_px) continue;
    const cv::Rect box(s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH],
                       s[cv::CC_STAT_HEIGHT]);
    const double area_term = 1.0 - std::exp(-area / config_.full_confidence_area_px);
    const double confidence = std::clamp(area_term * HueFit(k, box, label), 0.0, 1.0);
    Detection d;
    d.class_name = config_.classes[k].name;
    d.class_id = k;
    d.confidence = static_cast<float>(confidence);
    d.x_min = box.x;
    d.y_min = box.y;
    d.x_max = box.x + box.width - 1;
    d.y_max = box.y + box.height - 1;
    d.center_u = centroids_.at<double>(label, 0);
    d.center_v = centroids_.at<double>(label, 1);
    d.area_px = area;
    detections->push_back(std::move(d));
  }
  const auto begin = detections->begin() + static_cast<std::ptrdiff_t>(first);
  std::stable_sort(begin, detections->end(), [](const Detection& a, const Detection& b) {
    return a.confidence > b.confidence;
  });
  const std::size_t keep = first + config_.max_detections_per_class;
  if (detections->size() > keep) detections->resize(keep);
}

}  // namespace quadsag::perception
