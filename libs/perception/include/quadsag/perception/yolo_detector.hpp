#pragma once
// Learned backend: a YOLOv5 or YOLOv8 ONNX export run through OpenCV's dnn module.
// Preprocessing letterboxes the image into the network input (aspect kept, grey padding);
// decoding turns the raw output tensor into boxes in the original image. Decoding is a pure
// function so it is tested on fabricated tensors; no weights ship with QuadSAG.
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "quadsag/perception/config.hpp"
#include "quadsag/perception/types.hpp"

namespace quadsag::perception {

// Image -> network input: x_net = scale * x_image + pad_x (same for y).
struct Letterbox {
  double scale = 1;
  double pad_x = 0;
  double pad_y = 0;
  int input_width = 0;
  int input_height = 0;

  static Letterbox Compute(int image_width, int image_height, int input_width, int input_height);
  double ToImageX(double x_net) const { return (x_net - pad_x) / scale; }
  double ToImageY(double y_net) const { return (y_net - pad_y) / scale; }
};

enum class YoloLayout {
  kAuto,
  kV5,  // [1, N, 5 + C]: cx, cy, w, h, objectness, class scores
  kV8,  // [1, 4 + C, N]: cx, cy, w, h, class scores (no objectness), one column per box
};

struct YoloDecodeOptions {
  YoloLayout layout = YoloLayout::kAuto;
  double confidence_threshold = 0.25;
  double nms_iou_threshold = 0.45;
  int max_detections = 100;
};

// Decodes `output` (CV_32F, [1, N, K] or [N, K]; boxes in network-input pixels) into
// *detections in image pixels, clipped to the image, after class-wise NMS, most confident
// first. `class_names` fixes C. Returns false with *error when the shape fits neither layout
// (or fits both under kAuto).
bool DecodeYoloOutput(const cv::Mat& output, const std::vector<std::string>& class_names,
                      const YoloDecodeOptions& options, const Letterbox& letterbox, int image_width,
                      int image_height, std::vector<Detection>* detections, std::string* error);

// Resizes `image` (3-channel 8-bit) into `letterbox`'s input size with grey (114) padding.
void ApplyLetterbox(const cv::Mat& image, const Letterbox& letterbox, cv::Mat* resized,
                    cv::Mat* out);

// Reads one class name per line (blank lines and trailing spaces ignored).
bool LoadClassNames(const std::string& path, std::vector<std::string>* names, std::string* error);

YoloLayout ParseYoloLayout(const std::string& name);

class YoloDetector {
 public:
  // Loads the model and class names; nullptr with *error if a file is missing or unreadable.
  static std::unique_ptr<YoloDetector> Load(const YoloConfig& config, std::string* error);

  bool Detect(const ColorImageView& image, std::vector<Detection>* detections, std::string* error);

  const std::vector<std::string>& class_names() const { return class_names_; }

 private:
  YoloDetector() = default;

  YoloConfig config_;
  YoloDecodeOptions options_;
  std::vector<std::string> class_names_;
  cv::dnn::Net net_;
  cv::Mat rgb_;
  cv::Mat resized_;
  cv::Mat input_;
  cv::Mat blob_;
  std::vector<cv::Mat> outputs_;
};

}  // namespace quadsag::perception
