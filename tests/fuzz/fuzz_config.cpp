// The YAML config loader (libs/config) and the config structs the processes load with it:
// the input is parsed once (ParseYamlString: size limit, duplicate keys) and read as each
// struct, so a seed of any config file reaches its own reader. Errors only, never a crash.
#include <cstdint>
#include <string>

#include "quadsag/arm_control/config.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/grasping/params.hpp"
#include "quadsag/locomotion/config.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/perception/config.hpp"

namespace {

template <class T>
void Load(const YAML::Node& node) {
  T value{};
  std::string error;
  if (!quadsag::config::LoadYamlNode(node, "fuzz.yaml", &value, &error) && error.empty())
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node node;
  std::string error;
  if (!quadsag::config::ParseYamlString(text, "fuzz.yaml", &node, &error)) {
    if (error.empty()) __builtin_trap();
    return 0;
  }
  Load<quadsag::arm_control::ArmControlConfig>(node);
  Load<quadsag::locomotion::TrunkControllerConfig>(node);
  Load<quadsag::perception::DetectorConfig>(node);
  Load<quadsag::grasping::GraspGeneratorConfig>(node);
  Load<quadsag::model::LegsDescription>(node);
  quadsag::model::ArmDescription arm;
  if (!quadsag::model::LoadArmDescriptionString(text, "fuzz.yaml", &arm, &error) && error.empty())
    __builtin_trap();
  return 0;
}
