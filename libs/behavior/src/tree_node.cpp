#include "quadsag/behavior/tree_node.hpp"

#include <cstdarg>
#include <cstdio>

namespace quadsag::behavior {

const char* ToString(NodeKind k) {
  switch (k) {
    case NodeKind::kAction:
      return "Action";
    case NodeKind::kCondition:
      return "Condition";
    case NodeKind::kControl:
      return "Control";
    case NodeKind::kDecorator:
      return "Decorator";
    case NodeKind::kSubTree:
      return "SubTree";
  }
  return "?";
}

void TickContext::ReportError(const char* format, ...) {
  ++errors_;
  va_list args;
  va_start(args, format);
  std::vsnprintf(last_error_.data(), last_error_.size(), format, args);
  va_end(args);
}

NodeStatus TreeNode::ExecuteTick() {
  // Composite nodes show RUNNING while their children are ticked, as BehaviorTree.CPP does.
  const NodeKind k = kind();
  if (status_ == NodeStatus::kIdle &&
      (k == NodeKind::kControl || k == NodeKind::kDecorator || k == NodeKind::kSubTree)) {
    SetStatus(NodeStatus::kRunning);
  }
  const NodeStatus s = Tick();
  if (s == NodeStatus::kIdle) {
    context_->ReportError("node '%s' returned IDLE from tick", path_.c_str());
    SetStatus(NodeStatus::kFailure);
    return NodeStatus::kFailure;
  }
  SetStatus(s);
  return s;
}

void TreeNode::HaltNode() {
  if (status_ == NodeStatus::kIdle) return;
  Halt();
  SetStatus(NodeStatus::kIdle);
}

void TreeNode::Attach(TickContext* context, uint16_t uid, std::string path, int line,
                      std::vector<PortBinding> ports) {
  context_ = context;
  uid_ = uid;
  path_ = std::move(path);
  line_ = line;
  ports_ = std::move(ports);
}

void TreeNode::ReportPortError(std::string_view port, const char* what) const {
  const PortBinding* b = FindPort(port);
  context_->ReportError("node '%s': cannot %s port '%.*s' (%s)", path_.c_str(), what,
                        static_cast<int>(port.size()), port.data(),
                        b == nullptr ? "not declared" : "wrong type or unbound");
}

NodeStatus ConditionNode::Tick() {
  const NodeStatus s = Check();
  if (s == NodeStatus::kRunning || s == NodeStatus::kIdle) {
    context()->ReportError("condition '%s' returned %s; conditions must return SUCCESS or FAILURE",
                           path().c_str(), ToString(s));
    return NodeStatus::kFailure;
  }
  return s;
}

NodeStatus StatefulActionNode::Tick() {
  if (status() == NodeStatus::kRunning) return OnRunning();
  return OnStart();
}

void StatefulActionNode::Halt() {
  if (status() == NodeStatus::kRunning) OnHalted();
}

}  // namespace quadsag::behavior
