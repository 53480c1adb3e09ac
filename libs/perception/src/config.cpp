#include "quadsag/perception/config.hpp"

#include <filesystem>
#include <set>

namespace quadsag::perception {
namespace {

bool Fail(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

bool OrderedPair(const std::array<double, 2>& range) {
  return range[0] <= range[1];
}

}  // namespace

bool ColorClassConfig::IsValid(std::string* error) const {
  if (name.empty()) return Fail(error, "class name is empty");
  if (hue[0] == hue[1]) return Fail(error, "hue range of '" + name + "' is empty");
  if (!OrderedPair(saturation)) return Fail(error, "saturation of '" + name + "' has lo > hi");
  if (!OrderedPair(value)) return Fail(error, "value of '" + name + "' has lo > hi");
  return true;
}

bool MorphologyConfig::IsValid(std::string* error) const {
  if (open_kernel % 2 == 0) return Fail(error, "open_kernel must be odd");
  if (close_kernel % 2 == 0) return Fail(error, "close_kernel must be odd");
  return true;
}

bool ColorDetectorConfig::IsValid(std::string* error) const {
  if (classes.empty()) return Fail(error, "classes is empty");
  std::set<std::string> names;
  for (const auto& c : classes) {
    if (!c.IsValid(error)) return false;
    if (!names.insert(c.name).second) return Fail(error, "class '" + c.name + "' is repeated");
  }
  return morphology.IsValid(error);
}

bool YoloConfig::IsValid(std::string* error) const {
  if (model_path.empty()) return Fail(error, "model_path is empty");
  if (class_names_path.empty()) return Fail(error, "class_names_path is empty");
  return true;
}

bool DetectorConfig::IsValid(std::string* error) const {
  if (default_target.empty()) return Fail(error, "default_target is empty");
  if (backend == "yolo" && !yolo)
    return Fail(error, "backend is yolo but there is no yolo section");
  if (backend == "color") {
    bool known = false;
    for (const auto& c : color.classes) known = known || c.name == default_target;
    if (!known) return Fail(error, "default_target '" + default_target + "' is not a colour class");
  }
  return true;
}

bool LoadDetectorConfig(const std::string& file, DetectorConfig* config, std::string* error) {
  if (!config::LoadYamlFile(file, config, error)) return false;
  if (config->yolo) {
    // Model files travel with the config.
    const std::filesystem::path folder = std::filesystem::path(file).parent_path();
    for (std::string* path : {&config->yolo->model_path, &config->yolo->class_names_path}) {
      if (std::filesystem::path(*path).is_relative()) *path = (folder / *path).string();
    }
  }
  return true;
}

}  // namespace quadsag::perception
