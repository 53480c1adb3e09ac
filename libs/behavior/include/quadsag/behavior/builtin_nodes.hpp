#pragma once
// The standard nodes, with BehaviorTree.CPP v4 semantics (see each class). Registered in every
// NodeFactory under their class names.
#include <cstdint>
#include <vector>

#include "quadsag/behavior/tree_node.hpp"

namespace quadsag::behavior {

// --- Controls -----------------------------------------------------------------------------------

// Ticks children in order; RUNNING returns (next tick resumes at that child), FAILURE resets
// and restarts from the first child next time, all SUCCESS returns SUCCESS.
class Sequence : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
  void Halt() override;
  std::size_t index_ = 0;
};

// Like Sequence, but on FAILURE (and on halt) it keeps its place: the next tick re-ticks the
// child that failed instead of restarting, so succeeded children are not repeated.
class SequenceWithMemory : public Sequence {
 public:
  using Sequence::Sequence;

 protected:
  NodeStatus Tick() override;
  void Halt() override;
};

// Ticks every child from the first each tick; a child returning RUNNING halts the others
// (a running later child is preempted when an earlier one becomes RUNNING again), FAILURE
// halts all and fails.
class ReactiveSequence : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

// Tries children in order until one succeeds; resumes a RUNNING child.
class Fallback : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
  void Halt() override;
  std::size_t index_ = 0;
};

// Re-ticks from the first child every tick; SUCCESS of an earlier child halts a running later.
class ReactiveFallback : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

// Ticks all children not yet completed; SUCCESS when success_count children succeeded,
// FAILURE when failure_count failed or success became impossible. Negative thresholds count
// from the number of children (-1 = all).
class Parallel : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList ProvidedPorts();
  void Finalize() override { completed_.assign(children_.size(), 0); }

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  void Clear();
  std::vector<uint8_t> completed_;
  int successes_ = 0;
  int failures_ = 0;
};

// Evaluates the first child once; SUCCESS ticks the second, FAILURE the third (or fails).
class IfThenElse : public ControlNode {
 public:
  static constexpr int kMinChildren = 2;
  static constexpr int kMaxChildren = 3;
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  std::size_t index_ = 0;
};

// Reactive IfThenElse: the first child is re-evaluated every tick and switching branch halts
// the other one.
class WhileDoElse : public ControlNode {
 public:
  static constexpr int kMinChildren = 2;
  static constexpr int kMaxChildren = 3;
  using ControlNode::ControlNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

// --- Decorators ---------------------------------------------------------------------------------

class Inverter : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

class ForceSuccess : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

class ForceFailure : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

// Repeats a succeeding child num_cycles times (within one tick while the child completes
// synchronously); FAILURE fails at once. num_cycles = -1 repeats forever, returning RUNNING
// after each cycle so a tick always ends.
class Repeat : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  int count_ = 0;
};

// Retries a failing child up to num_attempts times; SUCCESS succeeds at once. -1 = forever
// (RUNNING after each failed attempt).
class RetryUntilSuccessful : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  int attempts_ = 0;
};

// SUCCESS of the child becomes RUNNING (the child restarts next tick); FAILURE fails.
class KeepRunningUntilFailure : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override;
};

// Halts the child and fails once msec have passed on the robot clock since the first tick.
class Timeout : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  bool started_ = false;
  int64_t deadline_us_ = 0;
};

// Returns RUNNING for delay_msec of robot time after the first tick, then ticks the child.
class Delay : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;
  void Halt() override;

 private:
  bool started_ = false;
  bool delay_done_ = false;
  int64_t start_us_ = 0;
};

// Ticks the child until it completes once; afterwards returns SKIPPED (then_skip=true) or the
// stored result.
class RunOnce : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;

 private:
  bool done_ = false;
  NodeStatus result_ = NodeStatus::kIdle;
};

// A <SubTree> instance: ticks the subtree's root, which uses its own blackboard.
class SubTreeNode : public DecoratorNode {
 public:
  static constexpr NodeKind kKind = NodeKind::kSubTree;
  using DecoratorNode::DecoratorNode;
  NodeKind kind() const override { return kKind; }

 protected:
  NodeStatus Tick() override;
};

// --- Leaves -------------------------------------------------------------------------------------

class AlwaysSuccess : public ActionNode {
 public:
  using ActionNode::ActionNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override { return NodeStatus::kSuccess; }
};

class AlwaysFailure : public ActionNode {
 public:
  using ActionNode::ActionNode;
  static PortList ProvidedPorts() { return {}; }

 protected:
  NodeStatus Tick() override { return NodeStatus::kFailure; }
};

// Copies value (a literal converted to the entry's type, or another entry) into output_key.
class SetBlackboard : public ActionNode {
 public:
  using ActionNode::ActionNode;
  static PortList ProvidedPorts();

 protected:
  NodeStatus Tick() override;
};

}  // namespace quadsag::behavior
