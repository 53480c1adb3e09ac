// The nodes a log can be replayed through: each is the process' own node class
// (procs/<name>/<name>_node.hpp) on an in-process memq:// bus, so the replay runs exactly the
// input selection, scheduling and step calls of the process.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "quadsag/bus/bus.hpp"

namespace quadsag::replay {

struct NodeSpec {
  std::string name;
  std::vector<std::string> inputs;   // channels the node subscribes to (fed from the log)
  std::vector<std::string> outputs;  // channels it publishes (compared), HEARTBEAT excluded
  // Published once per tick: its first message is the first ROBOT_STATE the node saw, and the
  // states it answers are the only ones the node acts on (golden logs keep just those).
  std::string tick_output;
  std::set<std::string> repeats_allowed;  // see ComparisonOptions
};

// Paths empty = the process' defaults (the project's configs).
struct NodeSettings {
  std::string config_path;  // controller config, or the supervisor's SagOptions YAML
  std::string robot_path;
  std::string tree_path;     // supervisor only
  std::string target_class;  // supervisor only (the graph passes --target)
  std::string grasp_class;   // supervisor only
};

const NodeSpec* FindNode(const std::string& name);
std::string NodeNames();  // "trunk_controller|arm_controller|supervisor"

// Keeps a node alive; it reacts to messages handled on the bus it was created on.
class NodeInstance {
 public:
  virtual ~NodeInstance() = default;
};

// Loads the configs as the process' main() does and creates the node on `bus`. Null with
// *error on a bad config.
std::unique_ptr<NodeInstance> CreateNode(const NodeSpec& spec, bus::Bus& bus,
                                         const NodeSettings& settings, std::string* error);

}  // namespace quadsag::replay
