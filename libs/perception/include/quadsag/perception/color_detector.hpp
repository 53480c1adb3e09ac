#pragma once
// The thesis' conventional detector: HSV segmentation per class, morphological clean-up,
// connected components, and for each blob above a minimum area its box, centroid and a
// confidence from its area and how well its colour fits the class profile.
// All working images are members, allocated on the first frame and reused while the size holds.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "quadsag/perception/config.hpp"
#include "quadsag/perception/types.hpp"

namespace quadsag::perception {

class ColorDetector {
 public:
  // Returns nullptr with *error when `config` is not valid.
  static std::unique_ptr<ColorDetector> Create(const ColorDetectorConfig& config,
                                               std::string* error);

  // Appends the detections of every class to *detections (cleared first), most confident first
  // within a class. Returns false with *error for an unusable image (null data, bad size).
  bool Detect(const ColorImageView& image, std::vector<Detection>* detections, std::string* error);

  const ColorDetectorConfig& config() const { return config_; }
  // The last cleaned mask of class `index` (for debugging and tests).
  const cv::Mat& mask(int index) const { return masks_[index]; }

 private:
  explicit ColorDetector(ColorDetectorConfig config);
  void Segment(int class_index);
  void ExtractBlobs(int class_index, std::vector<Detection>* detections);
  double HueFit(int class_index, const cv::Rect& box, int label) const;

  ColorDetectorConfig config_;
  cv::Mat open_kernel_;
  cv::Mat close_kernel_;
  // Reused buffers.
  cv::Mat hsv_;
  cv::Mat scratch_mask_;
  cv::Mat morph_tmp_;
  std::vector<cv::Mat> masks_;
  cv::Mat labels_;
  cv::Mat stats_;
  cv::Mat centroids_;
};

// Hue distance in OpenCV units on the 180-periodic circle.
double HueDistance(double a, double b);

}  // namespace quadsag::perception
