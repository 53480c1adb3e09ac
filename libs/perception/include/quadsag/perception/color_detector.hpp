#pragma once
// The thesis' conventional detector: HSV segmentation per class, morphological clean-up,
// 8-connected components, and for each blob above a minimum area its box, centroid and a
// confidence from its area and how well its colour fits the class profile.
// All working images are members, allocated on the first frame and reused while the size holds.
#include <cstdint>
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
  // A horizontal run of mask pixels, columns begin..end inclusive.
  struct Run {
    int row;
    int begin;
    int end;
    int parent;  // union-find over runs
  };
  struct Blob {
    int64_t area = 0;
    int x_min = 0, y_min = 0, x_max = 0, y_max = 0;
    double sum_u = 0, sum_v = 0;
    double hue_deviation_sum = 0;
  };

  void Segment(int class_index);
  // 8-connected components of the mask from its runs: one pass over the pixels, then work in
  // the number of runs. Faster than cv::connectedComponentsWithStats on sparse masks.
  void LabelRuns(const cv::Mat& mask);
  int Root(int run);
  void ExtractBlobs(int class_index, std::vector<Detection>* detections);

  ColorDetectorConfig config_;
  cv::Mat open_kernel_;
  cv::Mat close_kernel_;
  // Reused buffers.
  cv::Mat hsv_;
  cv::Mat scratch_mask_;
  cv::Mat morph_tmp_;
  std::vector<cv::Mat> masks_;
  std::vector<Run> runs_;
  std::vector<int> blob_of_root_;
  std::vector<Blob> blobs_;
};

// Hue distance in OpenCV units on the 180-periodic circle.
double HueDistance(double a, double b);

}  // namespace quadsag::perception
