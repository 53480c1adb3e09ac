#pragma once
// A loaded behavior tree: owns its nodes and blackboards; ticked with the robot clock.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "quadsag/behavior/blackboard.hpp"
#include "quadsag/behavior/tree_node.hpp"

namespace quadsag::behavior {

class Tree {
 public:
  Tree() = default;
  Tree(Tree&&) = default;
  Tree& operator=(Tree&&) = default;

  bool loaded() const { return root_ != nullptr; }

  // One tick at robot time now_us (microseconds). Performs no allocation and no system call.
  NodeStatus Tick(int64_t now_us);
  // Halts every running node (children first) and returns the tree to IDLE.
  void Halt(int64_t now_us);

  NodeStatus root_status() const { return root_->status(); }
  const std::string& id() const { return id_; }
  int64_t tick_count() const { return ticks_; }

  // Status transitions of the latest Tick/Halt, in the order they happened.
  std::span<const Transition> transitions() const {
    return {context_->transitions(), context_->num_transitions()};
  }
  int dropped_transitions() const { return context_->dropped_transitions(); }
  // Logic errors seen while ticking (total since load) and the latest message.
  int64_t tick_errors() const { return context_->errors(); }
  const char* last_tick_error() const { return context_->last_error(); }

  std::size_t num_nodes() const { return nodes_.size(); }
  const TreeNode& node(std::size_t uid) const { return *nodes_[uid]; }
  const TreeNode& root() const { return *root_; }
  // The first node whose path ends with suffix (e.g. "/Approach"), or null. Not for ticks.
  const TreeNode* FindNode(const std::string& path_suffix) const;

  Blackboard& blackboard() { return *blackboards_.front(); }
  const Blackboard& blackboard() const { return *blackboards_.front(); }

  // Indented text of the tree with each node's current status; then the root blackboard.
  std::string Dump() const;

 private:
  friend class TreeBuilder;
  std::string id_;
  std::unique_ptr<TickContext> context_;
  std::vector<std::unique_ptr<Blackboard>> blackboards_;  // [0] is the root blackboard
  std::vector<std::unique_ptr<TreeNode>> nodes_;          // index == uid
  TreeNode* root_ = nullptr;
  int64_t ticks_ = 0;
};

}  // namespace quadsag::behavior
