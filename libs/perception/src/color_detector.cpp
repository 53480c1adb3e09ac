#include "quadsag/perception/color_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

int ColorDetector::Root(int run) {
  while (runs_[run].parent != run) {
    runs_[run].parent = runs_[runs_[run].parent].parent;  // path halving
    run = runs_[run].parent;
  }
  return run;
}

void ColorDetector::LabelRuns(const cv::Mat& mask) {
  runs_.clear();
  int previous_begin = 0, previous_end = 0;  // runs of the row above: [begin, end)
  for (int v = 0; v < mask.rows; ++v) {
    const uint8_t* row = mask.ptr<uint8_t>(v);
    const int current_begin = static_cast<int>(runs_.size());
    int u = 0;
    while (u < mask.cols) {
      // Skip background eight bytes at a time: most of a mask is empty.
      while (u + 8 <= mask.cols) {
        uint64_t word;
        std::memcpy(&word, row + u, sizeof(word));
        if (word != 0) break;
        u += 8;
      }
      while (u < mask.cols && row[u] == 0) ++u;
      if (u >= mask.cols) break;
      const int begin = u;
      while (u < mask.cols && row[u] != 0) ++u;
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({v, begin, u - 1, index});
    }
    // Merge with 8-connected runs of the row above (both lists are sorted by column).
    int p = previous_begin;
    for (int c = current_begin; c < static_cast<int>(runs_.size()); ++c) {
      while (p < previous_end && runs_[p].end < runs_[c].begin - 1) ++p;
      for (int q = p; q < previous_end && runs_[q].begin <= runs_[c].end + 1; ++q) {
        const int a = Root(q), b = Root(c);
        if (a != b) runs_[std::max(a, b)].parent = std::min(a, b);
      }
    }
    previous_begin = current_begin;
    previous_end = static_cast<int>(runs_.size());
  }
}

void ColorDetector::ExtractBlobs(int k, std::vector<Detection>* detections) {
  LabelRuns(masks_[k]);
  double hue_centre = 0, hue_half_width = 1;
  HueCentre(config_.classes[k], &hue_centre, &hue_half_width);
  blob_of_root_.assign(runs_.size(), -1);
  blobs_.clear();
  for (int r = 0; r < static_cast<int>(runs_.size()); ++r) {
    const int root = Root(r);
    if (blob_of_root_[root] < 0) {
      blob_of_root_[root] = static_cast<int>(blobs_.size());
      Blob b;
      b.x_min = runs_[r].begin, b.x_max = runs_[r].end;
      b.y_min = b.y_max = runs_[r].row;
      blobs_.push_back(b);
    }
    const Run& run = runs_[r];
    Blob& b = blobs_[blob_of_root_[root]];
    const int length = run.end - run.begin + 1;
    b.area += length;
    b.x_min = std::min(b.x_min, run.begin);
    b.x_max = std::max(b.x_max, run.end);
    b.y_max = std::max(b.y_max, run.row);  // rows arrive in order: y_min is the first
    b.sum_u += 0.5 * (run.begin + run.end) * length;
    b.sum_v += static_cast<double>(run.row) * length;
    const cv::Vec3b* hsv = hsv_.ptr<cv::Vec3b>(run.row);
    for (int u = run.begin; u <= run.end; ++u)
      b.hue_deviation_sum += std::min(1.0, HueDistance(hsv[u][0], hue_centre) / hue_half_width);
  }

  const std::size_t first = detections->size();
  for (const Blob& b : blobs_) {
    if (b.area < config_.min_area_px) continue;
    const double area = static_cast<double>(b.area);
    const double area_term = 1.0 - std::exp(-area / config_.full_confidence_area_px);
    // Colour fit: 1 at the profile's hue centre, 0.5 at its edge.
    const double hue_fit = 1.0 - 0.5 * b.hue_deviation_sum / area;
    Detection d;
    d.class_name = config_.classes[k].name;
    d.class_id = k;
    d.confidence = static_cast<float>(std::clamp(area_term * hue_fit, 0.0, 1.0));
    d.x_min = b.x_min;
    d.y_min = b.y_min;
    d.x_max = b.x_max;
    d.y_max = b.y_max;
    d.center_u = b.sum_u / area;
    d.center_v = b.sum_v / area;
    d.area_px = static_cast<int>(b.area);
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
