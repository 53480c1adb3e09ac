#include "quadsag/perception/yolo_detector.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

namespace quadsag::perception {
namespace {

bool Fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

std::string ShapeString(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? ", " : "") + std::to_string(m.size[i]);
  return s + "]";
}

}  // namespace

Letterbox Letterbox::Compute(int image_width, int image_height, int input_width, int input_height) {
  Letterbox l;
  l.input_width = input_width;
  l.input_height = input_height;
  if (image_width <= 0 || image_height <= 0) return l;
  l.scale = std::min(static_cast<double>(input_width) / image_width,
                     static_cast<double>(input_height) / image_height);
  const int scaled_w = static_cast<int>(std::lround(image_width * l.scale));
  const int scaled_h = static_cast<int>(std::lround(image_height * l.scale));
  l.pad_x = (input_width - scaled_w) / 2;
  l.pad_y = (input_height - scaled_h) / 2;
  return l;
}

void ApplyLetterbox(const cv::Mat& image, const Letterbox& letterbox, cv::Mat* resized,
                    cv::Mat* out) {
  const int scaled_w = static_cast<int>(std::lround(image.cols * letterbox.scale));
  const int scaled_h = static_cast<int>(std::lround(image.rows * letterbox.scale));
  cv::resize(image, *resized, cv::Size(scaled_w, scaled_h), 0, 0, cv::INTER_LINEAR);
  out->create(letterbox.input_height, letterbox.input_width, CV_8UC3);
  out->setTo(cv::Scalar(114, 114, 114));
  resized->copyTo((*out)(cv::Rect(static_cast<int>(letterbox.pad_x),
                                  static_cast<int>(letterbox.pad_y), scaled_w, scaled_h)));
}

YoloLayout ParseYoloLayout(const std::string& name) {
  if (name == "v5") return YoloLayout::kV5;
  if (name == "v8") return YoloLayout::kV8;
  return YoloLayout::kAuto;
}

bool DecodeYoloOutput(const cv::Mat& output, const std::vector<std::string>& class_names,
                      const YoloDecodeOptions& options, const Letterbox& letterbox, int image_width,
                      int image_height, std::vector<Detection>* detections, std::string* error) {
  detections->clear();
  const int num_classes = static_cast<int>(class_names.size());
  if (num_classes == 0) return Fail(error, "YOLO decode: no class names");
  if (output.type() != CV_32F) return Fail(error, "YOLO decode: output is not float32");
  if (letterbox.scale <= 0) return Fail(error, "YOLO decode: invalid letterbox");
  int rows = 0, cols = 0;
  if (output.dims == 3 && output.size[0] == 1) {
    rows = output.size[1], cols = output.size[2];
  } else if (output.dims == 2) {
    rows = output.rows, cols = output.cols;
  } else {
    return Fail(error, "YOLO decode: output shape " + ShapeString(output) +
                           " is neither [1, N, K] nor [N, K]");
  }
  const bool fits_v5 = cols == 5 + num_classes;
  const bool fits_v8 = rows == 4 + num_classes;
  YoloLayout layout = options.layout;
  if (layout == YoloLayout::kAuto) {
    if (fits_v5 && fits_v8)
      return Fail(error, "YOLO decode: output shape " + ShapeString(output) +
                             " fits both v5 and v8 layouts; set yolo.layout");
    layout = fits_v5 ? YoloLayout::kV5 : fits_v8 ? YoloLayout::kV8 : YoloLayout::kAuto;
  }
  if ((layout == YoloLayout::kV5 && !fits_v5) || (layout == YoloLayout::kV8 && !fits_v8) ||
      layout == YoloLayout::kAuto) {
    return Fail(error, "YOLO decode: output shape " + ShapeString(output) + " is not [1, N, " +
                           std::to_string(5 + num_classes) + "] (v5) or [1, " +
                           std::to_string(4 + num_classes) + ", N] (v8) for " +
                           std::to_string(num_classes) + " classes");
  }
  const cv::Mat dense = output.isContinuous() ? output : output.clone();
  cv::Mat table(rows, cols, CV_32F, const_cast<float*>(dense.ptr<float>()));
  // v8 stores one box per column; make it one per row.
  cv::Mat boxes_by_row;
  if (layout == YoloLayout::kV8)
    cv::transpose(table, boxes_by_row);
  else
    boxes_by_row = table;
  const int score_offset = layout == YoloLayout::kV5 ? 5 : 4;

  std::vector<cv::Rect2d> boxes;
  std::vector<cv::Rect2d> offset_boxes;  // shifted per class so NMS never mixes classes
  std::vector<float> scores;
  std::vector<int> class_ids;
  const double class_offset = 2.0 * std::max(image_width, image_height) + 1;
  for (int r = 0; r < boxes_by_row.rows; ++r) {
    const float* row = boxes_by_row.ptr<float>(r);
    const float* class_scores = row + score_offset;
    const int best =
        static_cast<int>(std::max_element(class_scores, class_scores + num_classes) - class_scores);
    double confidence = class_scores[best];
    if (layout == YoloLayout::kV5) confidence *= row[4];
    if (!(confidence >= options.confidence_threshold) || !std::isfinite(confidence)) continue;
    const double cx = row[0], cy = row[1], w = row[2], h = row[3];
    if (!std::isfinite(cx + cy + w + h) || w <= 0 || h <= 0) continue;
    const double x0 = std::clamp(letterbox.ToImageX(cx - w / 2), 0.0, image_width - 1.0);
    const double x1 = std::clamp(letterbox.ToImageX(cx + w / 2), 0.0, image_width - 1.0);
    const double y0 = std::clamp(letterbox.ToImageY(cy - h / 2), 0.0, image_height - 1.0);
    const double y1 = std::clamp(letterbox.ToImageY(cy + h / 2), 0.0, image_height - 1.0);
    if (x1 <= x0 || y1 <= y0) continue;  // entirely in the padding
    boxes.emplace_back(x0, y0, x1 - x0, y1 - y0);
    offset_boxes.emplace_back(x0 + best * class_offset, y0, x1 - x0, y1 - y0);
    scores.push_back(static_cast<float>(std::min(1.0, confidence)));
    class_ids.push_back(best);
  }
  std::vector<int> keep;
  cv::dnn::NMSBoxes(offset_boxes, scores, static_cast<float>(options.confidence_threshold),
                    static_cast<float>(options.nms_iou_threshold), keep, 1.0f,
                    options.max_detections);
  std::stable_sort(keep.begin(), keep.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  for (int i : keep) {
    Detection d;
    d.class_id = class_ids[i];
    d.class_name = class_names[class_ids[i]];
    d.confidence = scores[i];
    d.x_min = boxes[i].x;
    d.y_min = boxes[i].y;
    d.x_max = boxes[i].x + boxes[i].width;
    d.y_max = boxes[i].y + boxes[i].height;
    d.center_u = 0.5 * (d.x_min + d.x_max);
    d.center_v = 0.5 * (d.y_min + d.y_max);
    detections->push_back(std::move(d));
  }
  return true;
}

bool LoadClassNames(const std::string& path, std::vector<std::string>* names, std::string* error) {
  names->clear();
  std::ifstream in(path);
  if (!in) return Fail(error, "cannot open class names file '" + path + "'");
  std::string line;
  while (std::getline(in, line)) {
    const auto end = line.find_last_not_of(" \t\r");
    if (end == std::string::npos) continue;
    const auto begin = line.find_first_not_of(" \t");
    names->push_back(line.substr(begin, end - begin + 1));
  }
  if (names->empty()) return Fail(error, "class names file '" + path + "' has no names");
  return true;
}

std::unique_ptr<YoloDetector> YoloDetector::Load(const YoloConfig& config, std::string* error) {
  std::string why;
  if (!config.IsValid(&why)) {
    Fail(error, "yolo config: " + why);
    return nullptr;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(config.model_path, ec)) {
    Fail(error, "YOLO model file '" + config.model_path + "' does not exist");
    return nullptr;
  }
  std::unique_ptr<YoloDetector> detector(new YoloDetector());
  detector->config_ = config;
  detector->options_.layout = ParseYoloLayout(config.layout);
  detector->options_.confidence_threshold = config.confidence_threshold;
  detector->options_.nms_iou_threshold = config.nms_iou_threshold;
  detector->options_.max_detections = config.max_detections;
  if (!LoadClassNames(config.class_names_path, &detector->class_names_, error)) return nullptr;
  try {
    detector->net_ = cv::dnn::readNetFromONNX(config.model_path);
  } catch (const cv::Exception& e) {
    Fail(error, "cannot load ONNX model '" + config.model_path + "': " + e.what());
    return nullptr;
  }
  if (detector->net_.empty()) {
    Fail(error, "ONNX model '" + config.model_path + "' has no layers");
    return nullptr;
  }
  detector->net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  detector->net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One grey frame checks the input size and the output layout now rather than on the robot.
  const cv::Mat grey(config.input_height, config.input_width, CV_8UC3, cv::Scalar(114, 114, 114));
  std::vector<Detection> ignored;
  if (!detector->Detect({grey.data, grey.cols, grey.rows, ColorEncoding::kRgb8}, &ignored, &why)) {
    Fail(error, "ONNX model '" + config.model_path + "': " + why);
    return nullptr;
  }
  return detector;
}

bool YoloDetector::Detect(const ColorImageView& image, std::vector<Detection>* detections,
                          std::string* error) {
  detections->clear();
  if (image.data == nullptr || image.width <= 0 || image.height <= 0)
    return Fail(error, "YOLO detector: empty image");
  const cv::Mat color(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.data));
  const Letterbox letterbox =
      Letterbox::Compute(image.width, image.height, config_.input_width, config_.input_height);
  ApplyLetterbox(color, letterbox, &resized_, &input_);
  try {
    // The exports expect RGB scaled to 0..1, NCHW.
    cv::dnn::blobFromImage(input_, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(),
                           image.encoding == ColorEncoding::kBgr8, false, CV_32F);
    net_.setInput(blob_);
    net_.forward(outputs_, net_.getUnconnectedOutLayersNames());
  } catch (const cv::Exception& e) {
    return Fail(error, std::string("YOLO inference failed: ") + e.what());
  }
  if (outputs_.empty()) return Fail(error, "YOLO inference produced no output");
  return DecodeYoloOutput(outputs_[0], class_names_, options_, letterbox, image.width, image.height,
                          detections, error);
}

}  // namespace quadsag::perception
