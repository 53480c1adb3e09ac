#pragma once
// Detector configuration, loaded with quadsag::config (configs/perception/detector.yaml).
// Hue is in OpenCV units (0..180, i.e. degrees / 2); saturation and value are 0..255.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "quadsag/config/yaml_reader.hpp"

namespace quadsag::perception {

// One class of the colour detector. A hue range with lo > hi wraps through 0 (red: [170, 10]).
struct ColorClassConfig {
  std::string name;
  std::array<double, 2> hue{0, 180};
  std::array<double, 2> saturation{0, 255};
  std::array<double, 2> value{0, 255};

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name);
    a->Visit("hue", &hue, config::Bounds{0, 180});
    a->Visit("saturation", &saturation, config::Bounds{0, 255});
    a->Visit("value", &value, config::Bounds{0, 255});
  }
  bool IsValid(std::string* error) const;
  bool HueWraps() const { return hue[0] > hue[1]; }
};

struct MorphologyConfig {
  int open_kernel = 3;   // px, odd; 1 disables (removes specks and thin bridges)
  int close_kernel = 5;  // px, odd; 1 disables (fills holes from highlights and shading)

  template <class A>
  void Serialize(A* a) {
    a->Visit("open_kernel", &open_kernel, config::Bounds{1, 31});
    a->Visit("close_kernel", &close_kernel, config::Bounds{1, 31});
  }
  bool IsValid(std::string* error) const;
};

struct ColorDetectorConfig {
  std::vector<ColorClassConfig> classes;
  MorphologyConfig morphology;
  int min_area_px = 40;                  // smaller blobs are noise
  double full_confidence_area_px = 400;  // area at which the area term reaches 1 - 1/e
  int max_detections_per_class = 5;

  template <class A>
  void Serialize(A* a) {
    a->Visit("classes", &classes);
    a->Visit("morphology", &morphology);
    a->Visit("min_area_px", &min_area_px, config::Bounds{1, 1e7});
    a->Visit("full_confidence_area_px", &full_confidence_area_px, config::Bounds{1, 1e7});
    a->Visit("max_detections_per_class", &max_detections_per_class, config::Bounds{1, 1000});
  }
  bool IsValid(std::string* error) const;
};

struct YoloConfig {
  std::string model_path;        // ONNX, YOLOv5 or YOLOv8 export; relative to the config file
  std::string class_names_path;  // one class name per line
  std::string layout = "auto";   // auto | v5 | v8
  int input_width = 640;
  int input_height = 640;
  double confidence_threshold = 0.25;
  double nms_iou_threshold = 0.45;
  int max_detections = 100;

  template <class A>
  void Serialize(A* a) {
    a->Visit("model_path", &model_path);
    a->Visit("class_names_path", &class_names_path);
    a->VisitEnum("layout", &layout, {"auto", "v5", "v8"}, false);
    a->VisitOptional("input_width", &input_width, config::Bounds{16, 4096});
    a->VisitOptional("input_height", &input_height, config::Bounds{16, 4096});
    a->VisitOptional("confidence_threshold", &confidence_threshold, config::Bounds{0, 1});
    a->VisitOptional("nms_iou_threshold", &nms_iou_threshold, config::Bounds{0, 1});
    a->VisitOptional("max_detections", &max_detections, config::Bounds{1, 10000});
  }
  bool IsValid(std::string* error) const;
};

struct TrackerConfig {
  double gate_px = 60;  // a detection farther than this from the track is another object
  // ... unless its world position (from depth) is within this of the track's last one: the
  // camera may turn faster than gate_px per frame. 0 disables.
  double gate_m = 0.15;
  int lost_after_frames = 10;  // frames without a detection in the gate before the track is lost
  // Without depth for either: another detection of the class with a box this many times larger
  // (and as confident) is a nearer object, and the track moves to it. 0 disables the switch.
  double nearer_area_ratio = 3.0;
  // With depth (the range from the robot): another detection of the class nearer than the track
  // by more than this takes the track; a farther one never does.
  double nearer_margin = 0.15;  // m

  template <class A>
  void Serialize(A* a) {
    a->Visit("gate_px", &gate_px, config::Bounds{1, 1e4});
    a->VisitOptional("gate_m", &gate_m, config::Bounds{0.0, 10.0});
    a->Visit("lost_after_frames", &lost_after_frames, config::Bounds{1, 10000});
    a->VisitOptional("nearer_area_ratio", &nearer_area_ratio, config::Bounds{0.0, 1e3});
    a->VisitOptional("nearer_margin", &nearer_margin, config::Bounds{0.0, 10.0});
  }
};

struct DepthConfig {
  double core_fraction = 0.5;       // side fraction of the box (centred) used for the depth
  double min_valid_fraction = 0.1;  // of core pixels with a measurement, else no 3D
  // Per class: distance from the seen surface to the object's centre along the viewing ray
  // (about the radius of a bottle or ball), so p_C_target/p_W_target are centres. Absent: 0.
  std::map<std::string, double> surface_to_centre;

  template <class A>
  void Serialize(A* a) {
    a->Visit("core_fraction", &core_fraction, config::Bounds{0.05, 1});
    a->Visit("min_valid_fraction", &min_valid_fraction, config::Bounds{0, 1});
    a->VisitOptional("surface_to_centre", &surface_to_centre, config::Bounds{0, 1});
  }
};

struct DetectorConfig {
  std::string backend = "color";  // color | yolo
  std::string default_target = "bottle";
  ColorDetectorConfig color;
  std::optional<YoloConfig> yolo;  // required when backend is yolo
  TrackerConfig tracker;
  DepthConfig depth;
  int min_image_side = 16;  // frames smaller than this are rejected

  template <class A>
  void Serialize(A* a) {
    a->VisitEnum("backend", &backend, {"color", "yolo"});
    a->Visit("default_target", &default_target);
    a->Visit("color", &color);
    a->Visit("yolo", &yolo);
    a->Visit("tracker", &tracker);
    a->Visit("depth", &depth);
    a->VisitOptional("min_image_side", &min_image_side, config::Bounds{1, 4096});
  }
  bool IsValid(std::string* error) const;
};

// Loads and validates a detector config; relative model paths are resolved against the folder
// of `file`. Returns false with a message naming the file and field.
bool LoadDetectorConfig(const std::string& file, DetectorConfig* config, std::string* error);

}  // namespace quadsag::perception
