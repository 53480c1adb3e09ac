#pragma once
// Scriptable nodes for the engine tests: each instance looks up its behaviour by name.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "quadsag/behavior/factory.hpp"

namespace quadsag::behavior::testing {

struct Probe {
  NodeStatus on_start = NodeStatus::kRunning;    // action: OnStart result; condition: result
  NodeStatus on_running = NodeStatus::kRunning;  // action: OnRunning result
  int starts = 0;
  int runnings = 0;
  int halts = 0;
  int ticks() const { return starts + runnings; }
};

struct ProbeBoard {
  std::map<std::string, Probe> probes;
  std::vector<std::string> halt_order;
  Probe& operator[](const std::string& name) { return probes[name]; }
};

class ProbeAction : public StatefulActionNode {
 public:
  ProbeAction(const NodeConfig& c, ProbeBoard* board)
      : StatefulActionNode(c), board_(board), probe_(&(*board)[c.name]) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus OnStart() override {
    ++probe_->starts;
    return probe_->on_start;
  }
  NodeStatus OnRunning() override {
    ++probe_->runnings;
    return probe_->on_running;
  }
  void OnHalted() override {
    ++probe_->halts;
    board_->halt_order.push_back(name());
  }

 private:
  ProbeBoard* board_;
  Probe* probe_;
};

class ProbeCondition : public ConditionNode {
 public:
  ProbeCondition(const NodeConfig& c, ProbeBoard* board)
      : ConditionNode(c), probe_(&(*board)[c.name]) {}
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Check() override {
    ++probe_->starts;
    return probe_->on_start;
  }

 private:
  Probe* probe_;
};

// Writes its input to its output (both int).
class CopyInt : public ActionNode {
 public:
  using ActionNode::ActionNode;
  static PortList ProvidedPorts() { return {InputPort<int>("value"), OutputPort<int>("out")}; }

 protected:
  NodeStatus Tick() override {
    int v = 0;
    if (!GetInput("value", &v)) return NodeStatus::kFailure;
    SetOutput("out", v);
    return NodeStatus::kSuccess;
  }
};

// SUCCESS when value == expected.
class CheckInt : public ConditionNode {
 public:
  using ConditionNode::ConditionNode;
  static PortList ProvidedPorts() {
    return {InputPort<int>("value"), InputPort<int>("expected", 0, "")};
  }

 protected:
  NodeStatus Check() override {
    int v = 0;
    int e = 0;
    if (!GetInput("value", &v) || !GetInput("expected", &e)) return NodeStatus::kFailure;
    return v == e ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }
};

inline std::string WrapTree(const std::string& body, const std::string& extra = "") {
  return "<root BTCPP_format=\"4\" main_tree_to_execute=\"T\">\n<BehaviorTree ID=\"T\">\n" + body +
         "\n</BehaviorTree>\n" + extra + "</root>\n";
}

class BtTest : public ::testing::Test {
 protected:
  BtTest() {
    factory.Register<ProbeAction>("Act", &board);
    factory.Register<ProbeCondition>("Cond", &board);
    factory.Register<CopyInt>("CopyInt");
    factory.Register<CheckInt>("CheckInt");
  }
  // Loads a one-tree document from its body; fails the test on a load error.
  Tree Load(const std::string& body, const std::string& extra = "") {
    Tree tree;
    std::string error;
    EXPECT_TRUE(factory.LoadFromText(WrapTree(body, extra), "t.xml", &tree, &error)) << error;
    return tree;
  }
  std::string LoadError(const std::string& document) {
    Tree tree;
    std::string error;
    EXPECT_FALSE(factory.LoadFromText(document, "t.xml", &tree, &error));
    return error;
  }
  // Position of the first transition of the node at path_suffix to `to`, or -1.
  static int IndexOf(const Tree& tree, const std::string& path_suffix, NodeStatus to) {
    const TreeNode* n = tree.FindNode(path_suffix);
    if (n == nullptr) return -1;
    const auto t = tree.transitions();
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i].uid == n->uid() && t[i].current == to) return static_cast<int>(i);
    return -1;
  }

  ProbeBoard board;
  NodeFactory factory;
};

constexpr NodeStatus S = NodeStatus::kSuccess;
constexpr NodeStatus F = NodeStatus::kFailure;
constexpr NodeStatus R = NodeStatus::kRunning;
constexpr NodeStatus I = NodeStatus::kIdle;

}  // namespace quadsag::behavior::testing
