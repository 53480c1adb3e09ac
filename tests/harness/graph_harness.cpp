#include "graph_harness.hpp"

#include <cstdlib>

#include "arm_controller_node.hpp"
#include "detector_node.hpp"
#include "grasp_generator_node.hpp"
#include "grasp_reach_filter.hpp"
#include "quadsag/arm_control/config.hpp"
#include "quadsag/behavior/sag/sag_supervisor.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/grasping/params.hpp"
#include "quadsag/locomotion/config.hpp"
#include "quadsag/perception/pipeline.hpp"
#include "supervisor_node.hpp"
#include "trunk_controller_node.hpp"

namespace quadsag::testing {

std::string SourcePath(const std::string& relative) {
  if (!relative.empty() && relative.front() == '/') return relative;
  // QUADSAG_REPO points at another checkout's configs (as for tools/sag): a snapshot keeps a
  // long in-process batch on the configs it started with while the tree changes.
  const char* repo = std::getenv("QUADSAG_REPO");
  return std::string(repo && repo[0] ? repo : QUADSAG_SOURCE_DIR) + "/" + relative;
}

struct GraphHarness::Nodes {
  std::unique_ptr<model::ArmModel> arm;
  std::unique_ptr<trunk_controller::TrunkControllerNode> trunk;
  std::unique_ptr<arm_controller::ArmControllerNode> arm_node;
  std::unique_ptr<detector::DetectorNode> detector;
  std::unique_ptr<grasp_generator::GraspGeneratorNode> grasp;
  std::unique_ptr<supervisor::SupervisorNode> supervisor;
};

GraphHarness::~GraphHarness() {
  nodes_.reset();  // the nodes unsubscribe from the bus before it goes
  sim_.reset();
}

std::unique_ptr<GraphHarness> GraphHarness::Create(const scenario::Scenario& scenario,
                                                   const GraphOptions& o, std::string* error) {
  std::unique_ptr<GraphHarness> h(new GraphHarness());
  h->bus_ = bus::Bus::Open("memq://", error);
  if (!h->bus_) return nullptr;
  if (!model::LoadRobotDescription(SourcePath(o.robot), &h->robot_, error)) return nullptr;

  simnode::SimNodeOptions sim_options;
  if (!simnode::LoadSimNodeOptions(SourcePath(o.sim_config), &sim_options, error)) return nullptr;
  sim_options.participants.clear();  // memq delivers every answer before the next step
  sim_options.camera.enabled = o.camera;
  h->sim_ = simnode::SimNode::Create(*h->bus_, h->robot_, sim_options, error);
  if (!h->sim_) return nullptr;

  auto n = std::make_unique<Nodes>();
  locomotion::TrunkControllerConfig trunk_config;
  if (!locomotion::LoadTrunkControllerConfig(SourcePath(o.trunk_config), &trunk_config, error))
    return nullptr;
  n->trunk =
      std::make_unique<trunk_controller::TrunkControllerNode>(*h->bus_, h->robot_, trunk_config);
  arm_control::ArmControlConfig arm_config;
  if (!arm_control::LoadArmControlConfig(SourcePath(o.arm_config), &arm_config, error))
    return nullptr;
  n->arm = std::make_unique<model::ArmModel>(h->robot_);
  n->arm_node = std::make_unique<arm_controller::ArmControllerNode>(
      *h->bus_, *n->arm, arm_config, arm_controller::ArmControllerNodeOptions{});
  const std::string target = o.target_class.empty() ? scenario.target.object_class : o.target_class;
  perception::DetectorConfig detector_config;
  if (!perception::LoadDetectorConfig(SourcePath(o.detector_config), &detector_config, error))
    return nullptr;
  auto pipeline = perception::DetectionPipeline::Create(detector_config, error);
  if (!pipeline) return nullptr;
  detector::DetectorNodeOptions detector_options;
  detector_options.target_class = target;
  detector_options.min_image_side = detector_config.min_image_side;
  n->detector =
      std::make_unique<detector::DetectorNode>(*h->bus_, std::move(pipeline), detector_options);
  grasping::GraspGeneratorConfig grasp_config;
  grasping::HandGeometry hand;
  if (!grasping::LoadGraspGeneratorConfig(SourcePath(o.grasp_config), &grasp_config, &hand, error))
    return nullptr;
  auto generator = grasping::GraspGenerator::Create(hand, error);
  if (!generator) return nullptr;
  n->grasp = std::make_unique<grasp_generator::GraspGeneratorNode>(*h->bus_, std::move(generator),
                                                                   grasp_config);
  if (o.supervisor) {
    behavior::sag::SagOptions sag_options;
    sag_options.target_class = target;
    auto sag = behavior::sag::SagSupervisor::CreateFromFile(sag_options, SourcePath(o.tree), error);
    if (!sag) return nullptr;
    n->supervisor = std::make_unique<supervisor::SupervisorNode>(*h->bus_, std::move(sag));
    // As the process does: candidates the arm cannot reach from the grasp stance are dropped.
    supervisor::GraspFilter reach;
    if (!supervisor::LoadGraspReachFilter(SourcePath(o.robot), SourcePath(o.arm_config),
                                          sag_options.lift_height, &reach, error))
      return nullptr;
    n->supervisor->SetGraspFilter(std::move(reach));
    n->supervisor->SetRestartFactory([sag_options, tree = SourcePath(o.tree)] {
      std::string why;
      return behavior::sag::SagSupervisor::CreateFromFile(sag_options, tree, &why);
    });
  }
  h->nodes_ = std::move(n);
  if (!h->sim_->LoadScenario(scenario, error)) return nullptr;
  return h;
}

void GraphHarness::Run(double seconds) {
  const int steps = static_cast<int>(seconds * 1000.0 + 0.5);
  for (int i = 0; i < steps; ++i) sim_->StepLockstep();
}

double GraphHarness::time() const {
  return static_cast<double>(sim_->world().time_us()) * 1e-6;
}

sim_truth_t GraphHarness::Truth() const {
  sim_truth_t t;
  sim_->world().GetTruth(&t);
  return t;
}

bool GraphHarness::supervisor_finished() const {
  return nodes_->supervisor && nodes_->supervisor->finished();
}

}  // namespace quadsag::testing
