#pragma once
// The whole process graph in one test process: the real simulator logic (SimNode) and the real
// process nodes (trunk controller, arm controller, detector, grasp generator and, optionally,
// the supervisor) on one memq:// bus, each built from the same config files the processes
// load. The simulator steps in lockstep by construction: every message a node publishes while
// handling a state is delivered before the next physics step, so a run is deterministic and
// runs as fast as the computation allows. The network is never touched.
//
// What it is not: it does not test scheduling between processes or the UDP transport; the
// launcher tests and `tools/sag run` do that with the real executables.
#include <memory>
#include <optional>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/model/description.hpp"
#include "quadsag/scenario/scenario.hpp"
#include "quadsag/sim_truth_t.hpp"
#include "quadsag/simnode/sim_node.hpp"

namespace quadsag::testing {

struct GraphOptions {
  bool supervisor = false;   // add the SAG supervisor (else a test drives SAG_COMMAND)
  std::string target_class;  // supervisor and detector target; empty: the scenario's
  bool camera = true;        // render wrist camera frames
  // Config files, relative to the source tree.
  std::string sim_config = "configs/sim/sim.yaml";
  std::string robot = "configs/robot/robot.yaml";
  std::string trunk_config = "configs/controllers/trunk_controller.yaml";
  std::string arm_config = "configs/controllers/arm_controller.yaml";
  std::string detector_config = "configs/perception/detector.yaml";
  std::string grasp_config = "configs/perception/grasp_generator.yaml";
  std::string tree = "configs/trees/sag.xml";
};

class GraphHarness {
 public:
  // Builds the bus, the simulator and the nodes and loads the scenario. Null with *error set on
  // any configuration error.
  static std::unique_ptr<GraphHarness> Create(const scenario::Scenario& scenario,
                                              const GraphOptions& options, std::string* error);
  ~GraphHarness();

  // Runs the graph for `seconds` of sim time (lockstep steps of 1 ms).
  void Run(double seconds);
  // Steps until pred() holds (checked every `check_every_ms`) or `timeout_s` of sim time pass;
  // true when pred() held.
  template <class Pred>
  bool RunUntil(Pred pred, double timeout_s, int check_every_ms = 20) {
    const double end = time() + timeout_s;
    while (time() < end) {
      Run(check_every_ms * 1e-3);
      if (pred()) return true;
    }
    return false;
  }

  double time() const;  // s of sim time
  bus::Bus& bus() { return *bus_; }
  simnode::SimNode& sim() { return *sim_; }
  const model::RobotDescription& robot() const { return robot_; }
  sim_truth_t Truth() const;
  // The supervisor's state (null without one).
  bool supervisor_finished() const;

 private:
  GraphHarness() = default;
  struct Nodes;
  std::unique_ptr<bus::Bus> bus_;
  model::RobotDescription robot_;
  std::unique_ptr<simnode::SimNode> sim_;
  std::unique_ptr<Nodes> nodes_;
};

// The path of a source-tree file (configs, scenarios); under $QUADSAG_REPO when set.
std::string SourcePath(const std::string& relative);

}  // namespace quadsag::testing
