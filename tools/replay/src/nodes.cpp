#include "nodes.hpp"

#include "arm_controller_node.hpp"
#include "grasp_reach_filter.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/model/description.hpp"
#include "supervisor_node.hpp"
#include "trunk_controller_node.hpp"

namespace quadsag::replay {

namespace {

namespace ch = bus::channels;

std::string Or(const std::string& value, const char* fallback) {
  return value.empty() ? std::string(QUADSAG_SOURCE_DIR "/") + fallback : value;
}

const std::vector<NodeSpec>& Specs() {
  static const std::vector<NodeSpec> specs = {
      {"trunk_controller",
       {ch::kRobotState, ch::kBaseCommand},
       {ch::kLegCommand},
       ch::kLegCommand,
       {}},
      {"arm_controller",
       {ch::kRobotState, ch::kDetections, ch::kSagCommand},
       {ch::kArmCommand, ch::kBaseCommand, ch::kArmStatus},
       ch::kArmCommand,
       {ch::kArmCommand, ch::kBaseCommand}},
      {"supervisor",
       {ch::kRobotState, ch::kArmStatus, ch::kDetections, ch::kGraspCandidates},
       {ch::kSagCommand, ch::kGraspRequest, ch::kDetectorTarget, ch::kBtStatus},
       ch::kSagCommand,
       {}},
  };
  return specs;
}

class SupervisorHolder final : public NodeInstance {
 public:
  SupervisorHolder(bus::Bus& bus, std::unique_ptr<behavior::sag::SagSupervisor> sag)
      : node_(bus, std::move(sag)) {}
  supervisor::SupervisorNode& node() { return node_; }

 private:
  supervisor::SupervisorNode node_;
};

// Controllers may refer to the description: keep it alive with the node.
class TrunkHolder final : public NodeInstance {
 public:
  TrunkHolder(bus::Bus& bus, const model::RobotDescription& desc,
              const locomotion::TrunkControllerConfig& config)
      : desc_(desc), node_(bus, desc_, config) {}

 private:
  model::RobotDescription desc_;
  trunk_controller::TrunkControllerNode node_;
};

class ArmHolder final : public NodeInstance {
 public:
  ArmHolder(bus::Bus& bus, const model::RobotDescription& desc,
            const arm_control::ArmControlConfig& config)
      : desc_(desc), arm_(desc_), node_(bus, arm_, config, {}) {}

 private:
  model::RobotDescription desc_;
  model::ArmModel arm_;
  arm_controller::ArmControllerNode node_;
};

}  // namespace

const NodeSpec* FindNode(const std::string& name) {
  for (const NodeSpec& s : Specs()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string NodeNames() {
  std::string names;
  for (const NodeSpec& s : Specs()) names += (names.empty() ? "" : "|") + s.name;
  return names;
}

std::unique_ptr<NodeInstance> CreateNode(const NodeSpec& spec, bus::Bus& bus,
                                         const NodeSettings& settings, std::string* error) {
  if (spec.name == "supervisor") {
    behavior::sag::SagOptions options;
    if (!settings.config_path.empty() &&
        !config::LoadYamlFile(settings.config_path, &options, error)) {
      return nullptr;
    }
    if (!settings.target_class.empty()) options.target_class = settings.target_class;
    if (!settings.grasp_class.empty()) options.grasp_class = settings.grasp_class;
    auto sag = behavior::sag::SagSupervisor::CreateFromFile(
        options, Or(settings.tree_path, "configs/trees/sag.xml"), error);
    if (!sag) return nullptr;
    // The process' grasp reach filter, from the same robot description and arm config.
    supervisor::GraspFilter reach;
    if (!supervisor::LoadGraspReachFilter(Or(settings.robot_path, "configs/robot/robot.yaml"),
                                          Or("", "configs/controllers/arm_controller.yaml"),
                                          options.lift_height, &reach, error))
      return nullptr;
    auto holder = std::make_unique<SupervisorHolder>(bus, std::move(sag));
    holder->node().SetGraspFilter(std::move(reach));
    return holder;
  }
  model::RobotDescription robot;
  if (!model::LoadRobotDescription(Or(settings.robot_path, "configs/robot/robot.yaml"), &robot,
                                   error)) {
    return nullptr;
  }
  if (spec.name == "trunk_controller") {
    locomotion::TrunkControllerConfig config;
    if (!locomotion::LoadTrunkControllerConfig(
            Or(settings.config_path, "configs/controllers/trunk_controller.yaml"), &config,
            error)) {
      return nullptr;
    }
    return std::make_unique<TrunkHolder>(bus, robot, config);
  }
  if (spec.name == "arm_controller") {
    arm_control::ArmControlConfig config;
    if (!arm_control::LoadArmControlConfig(
            Or(settings.config_path, "configs/controllers/arm_controller.yaml"), &config, error)) {
      return nullptr;
    }
    return std::make_unique<ArmHolder>(bus, robot, config);
  }
  *error = "no node '" + spec.name + "'";
  return nullptr;
}

}  // namespace quadsag::replay
