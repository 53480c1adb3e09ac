#include "quadsag/behavior/tree.hpp"

namespace quadsag::behavior {

NodeStatus Tree::Tick(int64_t now_us) {
  context_->BeginTick(now_us);
  ++ticks_;
  return root_->ExecuteTick();
}

void Tree::Halt(int64_t now_us) {
  context_->BeginTick(now_us);
  root_->HaltNode();
}

const TreeNode* Tree::FindNode(const std::string& path_suffix) const {
  for (const auto& n : nodes_) {
    const std::string& p = n->path();
    if (p.size() >= path_suffix.size() &&
        p.compare(p.size() - path_suffix.size(), path_suffix.size(), path_suffix) == 0) {
      return n.get();
    }
  }
  return nullptr;
}

namespace {
void DumpNode(const TreeNode& n, int depth, std::string* out) {
  out->append(static_cast<std::size_t>(2 * depth), ' ');
  *out += n.name();
  if (n.name() != n.registration_id()) *out += " (" + n.registration_id() + ")";
  *out += std::string(" [") + ToString(n.status()) + "]";
  for (const PortBinding& b : n.ports()) {
    if (b.entry == nullptr) continue;
    *out += " " + b.info.name + "=";
    if (b.from_blackboard) *out += "{" + b.blackboard_key + "}:";
    *out += b.entry->Format();
  }
  *out += "\n";
  for (std::size_t i = 0; i < n.num_children(); ++i) DumpNode(*n.child_at(i), depth + 1, out);
}
}  // namespace

std::string Tree::Dump() const {
  std::string out = "BehaviorTree " + id_ + " (tick " + std::to_string(ticks_) + ")\n";
  if (root_) DumpNode(*root_, 1, &out);
  if (!blackboards_.empty()) {
    out += "Blackboard:\n";
    for (const std::string& line : blackboards_.front()->DescribeEntries())
      out += "  " + line + "\n";
  }
  return out;
}

}  // namespace quadsag::behavior
