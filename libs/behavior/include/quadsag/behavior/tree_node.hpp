#pragma once
// Node base classes. A tree is ticked with the robot clock; nodes never read the wall clock.
//
//   ConditionNode      Check() returns SUCCESS or FAILURE; RUNNING is reported as an error and
//                      turned into FAILURE.
//   ActionNode         Tick() may return RUNNING; override Halt() to stop it.
//   StatefulActionNode OnStart() / OnRunning() / OnHalted() (OnHalted only if RUNNING).
//   ControlNode        children; DecoratorNode: one child.
//
// Halting is depth first: a control node halts its running children (first to last) before
// its own state is reset; each halted RUNNING node sees exactly one Halt.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "quadsag/behavior/basic_types.hpp"

namespace quadsag::behavior {

enum class NodeKind { kAction, kCondition, kControl, kDecorator, kSubTree };
const char* ToString(NodeKind k);

struct Transition {
  uint16_t uid;
  NodeStatus previous;
  NodeStatus current;
};

// State shared by all nodes of a tree during a tick. Preallocated; no allocation per tick.
class TickContext {
 public:
  explicit TickContext(std::size_t transition_capacity) {
    transitions_.resize(transition_capacity);
  }
  int64_t now_us() const { return now_us_; }
  void BeginTick(int64_t now_us) {
    now_us_ = now_us;
    num_transitions_ = 0;
    dropped_transitions_ = 0;
  }
  void Record(uint16_t uid, NodeStatus previous, NodeStatus current) {
    if (num_transitions_ < transitions_.size()) {
      transitions_[num_transitions_++] = Transition{uid, previous, current};
    } else {
      ++dropped_transitions_;
    }
  }
  // Logic errors found while ticking (e.g. a condition returning RUNNING). Counted; the last
  // message is kept in fixed storage.
  void ReportError(const char* format, ...) __attribute__((format(printf, 2, 3)));

  const Transition* transitions() const { return transitions_.data(); }
  std::size_t num_transitions() const { return num_transitions_; }
  int dropped_transitions() const { return dropped_transitions_; }
  int64_t errors() const { return errors_; }
  const char* last_error() const { return last_error_.data(); }

 private:
  int64_t now_us_ = 0;
  std::vector<Transition> transitions_;
  std::size_t num_transitions_ = 0;
  int dropped_transitions_ = 0;
  int64_t errors_ = 0;
  std::array<char, 256> last_error_{};
};

// One bound port of a node instance: either a constant or a blackboard entry.
struct PortBinding {
  PortInfo info;
  EntryBase* entry = nullptr;           // null: unbound output (or unbound any-type port)
  std::unique_ptr<EntryBase> constant;  // owns the entry for a literal value
  bool from_blackboard = false;
  std::string blackboard_key;
};

// What a node gets at construction.
struct NodeConfig {
  std::string name;             // instance name (XML name attribute, or the ID)
  std::string registration_id;  // ID it was registered under
};

class TreeNode {
 public:
  explicit TreeNode(const NodeConfig& config) : config_(config) {}
  virtual ~TreeNode() = default;
  TreeNode(const TreeNode&) = delete;
  TreeNode& operator=(const TreeNode&) = delete;

  virtual NodeKind kind() const = 0;

  // Ticks the node and records the status transition.
  NodeStatus ExecuteTick();
  // Halts the node if it is not idle (children first) and sets it IDLE.
  void HaltNode();

  NodeStatus status() const { return status_; }
  const std::string& name() const { return config_.name; }
  const std::string& registration_id() const { return config_.registration_id; }
  const std::string& path() const { return path_; }
  uint16_t uid() const { return uid_; }
  int line() const { return line_; }
  const std::vector<PortBinding>& ports() const { return ports_; }
  virtual std::size_t num_children() const { return 0; }
  virtual const TreeNode* child_at(std::size_t) const { return nullptr; }
  // Called by the loader once the children are attached: size per-child state here.
  virtual void Finalize() {}

  // Called once by the loader.
  void Attach(TickContext* context, uint16_t uid, std::string path, int line,
              std::vector<PortBinding> ports);
  void SetContext(TickContext* context) { context_ = context; }
  std::vector<PortBinding>& mutable_ports() { return ports_; }

 protected:
  virtual NodeStatus Tick() = 0;
  // Stops whatever the node is doing; called by HaltNode while the status is still the old one.
  virtual void Halt() {}

  void SetStatus(NodeStatus s) {
    if (s != status_) {
      context_->Record(uid_, status_, s);
      status_ = s;
    }
  }
  int64_t NowUs() const { return context_->now_us(); }
  TickContext* context() const { return context_; }

  // Port access by name (a short linear search, no allocation). False when the port does not
  // exist, has another type, or is bound to a blackboard entry not written yet.
  template <class T>
  bool GetInput(std::string_view port, T* out) const {
    const T* p = GetInputPtr<T>(port);
    if (p == nullptr) return false;
    *out = *p;
    return true;
  }
  template <class T>
  const T* GetInputPtr(std::string_view port) const {
    const PortBinding* b = FindPort(port);
    if (b == nullptr || b->entry == nullptr || b->entry->type() != TypeIdOf<T>()) {
      ReportPortError(port, "read");
      return nullptr;
    }
    if (!b->entry->written()) return nullptr;
    return &static_cast<const Entry<T>*>(b->entry)->value();
  }
  // False when the output is unbound (not an error) or on a type/capacity error (reported).
  template <class T>
  bool SetOutput(std::string_view port, const T& value) {
    const PortBinding* b = FindPort(port);
    if (b == nullptr || (b->entry != nullptr && b->entry->type() != TypeIdOf<T>())) {
      ReportPortError(port, "write");
      return false;
    }
    if (b->entry == nullptr) return false;
    if (!static_cast<Entry<T>*>(b->entry)->Set(value)) {
      ReportPortError(port, "write (too long)");
      return false;
    }
    return true;
  }
  const PortBinding* FindPort(std::string_view port) const {
    for (const auto& b : ports_)
      if (b.info.name == port) return &b;
    return nullptr;
  }
  void ReportPortError(std::string_view port, const char* what) const;

 private:
  NodeConfig config_;
  NodeStatus status_ = NodeStatus::kIdle;
  TickContext* context_ = nullptr;
  uint16_t uid_ = 0;
  int line_ = 0;
  std::string path_;
  std::vector<PortBinding> ports_;
};

class ControlNode : public TreeNode {
 public:
  static constexpr NodeKind kKind = NodeKind::kControl;
  static constexpr int kMinChildren = 1;
  static constexpr int kMaxChildren = -1;  // unbounded
  using TreeNode::TreeNode;
  NodeKind kind() const override { return kKind; }
  void AddChild(TreeNode* child) { children_.push_back(child); }
  std::size_t num_children() const override { return children_.size(); }
  const TreeNode* child_at(std::size_t i) const override { return children_[i]; }

 protected:
  // Halts every child (running ones get Halt, completed ones are reset to IDLE).
  void Halt() override { ResetChildren(); }
  void ResetChildren() {
    for (TreeNode* c : children_) c->HaltNode();
  }
  void HaltChild(std::size_t i) { children_[i]->HaltNode(); }
  // Sequence and Fallback are mirror images; these run both. `decisive` is the child result
  // that ends the node with that result (FAILURE for a sequence, SUCCESS for a fallback); the
  // other result moves on to the next child, and running out of children returns it.
  // Children ticked one after another from *index, which survives between ticks; with
  // `keep_place`, a decisive child leaves *index where it is (SequenceWithMemory).
  NodeStatus TickInOrder(std::size_t* index, NodeStatus decisive, bool keep_place);
  // All children from the first, every tick; a RUNNING child halts the others.
  NodeStatus TickReactive(NodeStatus decisive);
  std::vector<TreeNode*> children_;
};

class DecoratorNode : public TreeNode {
 public:
  static constexpr NodeKind kKind = NodeKind::kDecorator;
  static constexpr int kMinChildren = 1;
  static constexpr int kMaxChildren = 1;
  using TreeNode::TreeNode;
  NodeKind kind() const override { return kKind; }
  void SetChild(TreeNode* child) { child_ = child; }
  std::size_t num_children() const override { return child_ ? 1 : 0; }
  const TreeNode* child_at(std::size_t) const override { return child_; }

 protected:
  void Halt() override { child_->HaltNode(); }
  TreeNode* child_ = nullptr;
};

class ConditionNode : public TreeNode {
 public:
  static constexpr NodeKind kKind = NodeKind::kCondition;
  static constexpr int kMinChildren = 0;
  static constexpr int kMaxChildren = 0;
  using TreeNode::TreeNode;
  NodeKind kind() const override { return kKind; }

 protected:
  virtual NodeStatus Check() = 0;

 private:
  NodeStatus Tick() final;
};

class ActionNode : public TreeNode {
 public:
  static constexpr NodeKind kKind = NodeKind::kAction;
  static constexpr int kMinChildren = 0;
  static constexpr int kMaxChildren = 0;
  using TreeNode::TreeNode;
  NodeKind kind() const override { return kKind; }
};

class StatefulActionNode : public ActionNode {
 public:
  using ActionNode::ActionNode;

 protected:
  virtual NodeStatus OnStart() = 0;
  virtual NodeStatus OnRunning() = 0;
  virtual void OnHalted() = 0;

 private:
  NodeStatus Tick() final;
  void Halt() final;
};

}  // namespace quadsag::behavior
