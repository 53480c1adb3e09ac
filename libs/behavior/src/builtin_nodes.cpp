#include "quadsag/behavior/builtin_nodes.hpp"

#include <algorithm>

namespace quadsag::behavior {

// --- Sequence and Fallback families -------------------------------------------------------------

NodeStatus ControlNode::TickInOrder(std::size_t* index, NodeStatus decisive, bool keep_place) {
  const NodeStatus exhausted =
      decisive == NodeStatus::kFailure ? NodeStatus::kSuccess : NodeStatus::kFailure;
  bool all_skipped = true;
  while (*index < children_.size()) {
    const NodeStatus s = children_[*index]->ExecuteTick();
    if (s == NodeStatus::kRunning) return s;
    if (s == decisive) {
      if (keep_place) {
        // Keep the place: only the decisive child and those after it are reset.
        for (std::size_t j = *index; j < children_.size(); ++j) HaltChild(j);
      } else {
        ResetChildren();
        *index = 0;
      }
      return s;
    }
    if (s == exhausted) all_skipped = false;
    ++*index;
  }
  ResetChildren();
  *index = 0;
  return all_skipped ? NodeStatus::kSkipped : exhausted;
}

NodeStatus ControlNode::TickReactive(NodeStatus decisive) {
  const NodeStatus exhausted =
      decisive == NodeStatus::kFailure ? NodeStatus::kSuccess : NodeStatus::kFailure;
  bool all_skipped = true;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    const NodeStatus s = children_[i]->ExecuteTick();
    if (s == NodeStatus::kRunning) {
      for (std::size_t j = 0; j < children_.size(); ++j)
        if (j != i) HaltChild(j);
      return s;
    }
    if (s == decisive) {
      ResetChildren();
      return s;
    }
    if (s == exhausted) all_skipped = false;
  }
  ResetChildren();
  return all_skipped ? NodeStatus::kSkipped : exhausted;
}

NodeStatus Sequence::Tick() {
  return TickInOrder(&index_, NodeStatus::kFailure, false);
}

void Sequence::Halt() {
  ResetChildren();
  index_ = 0;
}

NodeStatus SequenceWithMemory::Tick() {
  return TickInOrder(&index_, NodeStatus::kFailure, true);
}

void SequenceWithMemory::Halt() {
  ResetChildren();  // the index is kept on purpose (memory survives a halt)
}

NodeStatus ReactiveSequence::Tick() {
  return TickReactive(NodeStatus::kFailure);
}

NodeStatus Fallback::Tick() {
  return TickInOrder(&index_, NodeStatus::kSuccess, false);
}

void Fallback::Halt() {
  ResetChildren();
  index_ = 0;
}

NodeStatus ReactiveFallback::Tick() {
  return TickReactive(NodeStatus::kSuccess);
}

// --- Parallel -----------------------------------------------------------------------------------

PortList Parallel::ProvidedPorts() {
  return {InputPort<int>("success_count", -1, "children that must succeed (-1: all)"),
          InputPort<int>("failure_count", 1, "children whose failure fails the node (-1: all)")};
}

void Parallel::Clear() {
  for (auto& c : completed_) c = 0;
  successes_ = 0;
  failures_ = 0;
}

void Parallel::Halt() {
  Clear();
  ResetChildren();
}

NodeStatus Parallel::Tick() {
  const int n = static_cast<int>(children_.size());
  int success_threshold = -1;
  int failure_threshold = 1;
  if (!GetInput("success_count", &success_threshold) ||
      !GetInput("failure_count", &failure_threshold)) {
    return NodeStatus::kFailure;
  }
  if (success_threshold < 0) success_threshold = std::max(n + success_threshold + 1, 0);
  if (failure_threshold < 0) failure_threshold = std::max(n + failure_threshold + 1, 0);
  if (success_threshold > n || failure_threshold > n) {
    context()->ReportError(
        "Parallel '%s': thresholds success_count=%d failure_count=%d exceed "
        "its %d children",
        path().c_str(), success_threshold, failure_threshold, n);
    ResetChildren();
    Clear();
    return NodeStatus::kFailure;
  }
  for (int i = 0; i < n; ++i) {
    if (completed_[static_cast<std::size_t>(i)]) continue;
    const NodeStatus s = children_[static_cast<std::size_t>(i)]->ExecuteTick();
    if (s == NodeStatus::kSuccess || s == NodeStatus::kSkipped) {
      completed_[static_cast<std::size_t>(i)] = 1;
      ++successes_;
    } else if (s == NodeStatus::kFailure) {
      completed_[static_cast<std::size_t>(i)] = 1;
      ++failures_;
    }
  }
  if (successes_ >= success_threshold) {
    Clear();
    ResetChildren();
    return NodeStatus::kSuccess;
  }
  if (n - failures_ < success_threshold || failures_ >= failure_threshold) {
    Clear();
    ResetChildren();
    return NodeStatus::kFailure;
  }
  return NodeStatus::kRunning;
}

// --- IfThenElse / WhileDoElse -------------------------------------------------------------------

NodeStatus IfThenElse::Tick() {
  if (index_ == 0) {
    const NodeStatus c = children_[0]->ExecuteTick();
    if (c == NodeStatus::kRunning) return c;
    if (c == NodeStatus::kSuccess) {
      index_ = 1;
    } else if (children_.size() == 3) {
      index_ = 2;
    } else {
      ResetChildren();
      return NodeStatus::kFailure;
    }
  }
  const NodeStatus s = children_[index_]->ExecuteTick();
  if (s == NodeStatus::kRunning) return s;
  ResetChildren();
  index_ = 0;
  return s;
}

void IfThenElse::Halt() {
  ResetChildren();
  index_ = 0;
}

NodeStatus WhileDoElse::Tick() {
  const NodeStatus c = children_[0]->ExecuteTick();
  if (c == NodeStatus::kRunning) return c;
  NodeStatus s = NodeStatus::kFailure;
  if (c == NodeStatus::kSuccess) {
    if (children_.size() == 3) HaltChild(2);
    s = children_[1]->ExecuteTick();
  } else {
    HaltChild(1);
    if (children_.size() == 3) s = children_[2]->ExecuteTick();
  }
  if (s != NodeStatus::kRunning) ResetChildren();
  return s;
}

// --- Decorators ---------------------------------------------------------------------------------

NodeStatus Inverter::Tick() {
  const NodeStatus s = child_->ExecuteTick();
  switch (s) {
    case NodeStatus::kSuccess:
      child_->HaltNode();
      return NodeStatus::kFailure;
    case NodeStatus::kFailure:
      child_->HaltNode();
      return NodeStatus::kSuccess;
    default:
      return s;
  }
}

NodeStatus ForceSuccess::Tick() {
  const NodeStatus s = child_->ExecuteTick();
  if (s == NodeStatus::kRunning || s == NodeStatus::kSkipped) return s;
  child_->HaltNode();
  return NodeStatus::kSuccess;
}

NodeStatus ForceFailure::Tick() {
  const NodeStatus s = child_->ExecuteTick();
  if (s == NodeStatus::kRunning || s == NodeStatus::kSkipped) return s;
  child_->HaltNode();
  return NodeStatus::kFailure;
}

PortList Repeat::ProvidedPorts() {
  return {InputPort<int>("num_cycles", "repetitions, -1 for ever")};
}

NodeStatus Repeat::Tick() {
  int cycles = 0;
  if (!GetInput("num_cycles", &cycles)) return NodeStatus::kFailure;
  while (cycles < 0 || count_ < cycles) {
    const NodeStatus s = child_->ExecuteTick();
    switch (s) {
      case NodeStatus::kSuccess:
        ++count_;
        child_->HaltNode();
        if (cycles < 0) return NodeStatus::kRunning;  // endless: yield every cycle
        break;
      case NodeStatus::kFailure:
        count_ = 0;
        child_->HaltNode();
        return s;
      case NodeStatus::kSkipped:
        child_->HaltNode();
        return s;
      default:
        return s;
    }
  }
  count_ = 0;
  return NodeStatus::kSuccess;
}

void Repeat::Halt() {
  count_ = 0;
  child_->HaltNode();
}

PortList RetryUntilSuccessful::ProvidedPorts() {
  return {InputPort<int>("num_attempts", "attempts, -1 for ever")};
}

NodeStatus RetryUntilSuccessful::Tick() {
  int max_attempts = 0;
  if (!GetInput("num_attempts", &max_attempts)) return NodeStatus::kFailure;
  while (max_attempts < 0 || attempts_ < max_attempts) {
    const NodeStatus s = child_->ExecuteTick();
    switch (s) {
      case NodeStatus::kFailure:
        ++attempts_;
        child_->HaltNode();
        if (max_attempts < 0) return NodeStatus::kRunning;
        break;
      case NodeStatus::kSuccess:
        attempts_ = 0;
        child_->HaltNode();
        return s;
      case NodeStatus::kSkipped:
        child_->HaltNode();
        return s;
      default:
        return s;
    }
  }
  attempts_ = 0;
  return NodeStatus::kFailure;
}

void RetryUntilSuccessful::Halt() {
  attempts_ = 0;
  child_->HaltNode();
}

NodeStatus KeepRunningUntilFailure::Tick() {
  const NodeStatus s = child_->ExecuteTick();
  if (s == NodeStatus::kSuccess) {
    child_->HaltNode();
    return NodeStatus::kRunning;
  }
  if (s == NodeStatus::kFailure) child_->HaltNode();
  return s;
}

PortList Timeout::ProvidedPorts() {
  return {InputPort<int>("msec", "robot-clock time after which the child is halted")};
}

NodeStatus Timeout::Tick() {
  if (!started_) {
    int msec = 0;
    if (!GetInput("msec", &msec)) return NodeStatus::kFailure;
    deadline_us_ = NowUs() + int64_t{msec} * 1000;
    started_ = true;
  }
  if (NowUs() >= deadline_us_) {
    child_->HaltNode();
    started_ = false;
    return NodeStatus::kFailure;
  }
  const NodeStatus s = child_->ExecuteTick();
  if (s != NodeStatus::kRunning) {
    child_->HaltNode();
    started_ = false;
  }
  return s;
}

void Timeout::Halt() {
  started_ = false;
  child_->HaltNode();
}

PortList Delay::ProvidedPorts() {
  return {InputPort<int>("delay_msec", "robot-clock delay before the child is ticked")};
}

NodeStatus Delay::Tick() {
  if (!started_) {
    started_ = true;
    delay_done_ = false;
    start_us_ = NowUs();
  }
  if (!delay_done_) {
    int msec = 0;
    if (!GetInput("delay_msec", &msec)) {
      started_ = false;
      return NodeStatus::kFailure;
    }
    if (NowUs() - start_us_ < int64_t{msec} * 1000) return NodeStatus::kRunning;
    delay_done_ = true;
  }
  const NodeStatus s = child_->ExecuteTick();
  if (s != NodeStatus::kRunning) {
    child_->HaltNode();
    started_ = false;
  }
  return s;
}

void Delay::Halt() {
  started_ = false;
  child_->HaltNode();
}

PortList RunOnce::ProvidedPorts() {
  return {InputPort<bool>("then_skip", true, "after the first run: SKIPPED, or the stored result")};
}

NodeStatus RunOnce::Tick() {
  bool then_skip = true;
  if (!GetInput("then_skip", &then_skip)) return NodeStatus::kFailure;
  if (done_) return then_skip ? NodeStatus::kSkipped : result_;
  const NodeStatus s = child_->ExecuteTick();
  if (IsCompleted(s)) {
    done_ = true;
    result_ = s;
    child_->HaltNode();
  }
  return s;
}

NodeStatus SubTreeNode::Tick() {
  const NodeStatus s = child_->ExecuteTick();
  if (s != NodeStatus::kRunning) child_->HaltNode();
  return s;
}

PortList SetBlackboard::ProvidedPorts() {
  return {AnyTypePort(PortDirection::kInput, "value", "literal or {key} of the same type"),
          AnyTypePort(PortDirection::kOutput, "output_key", "{key} to write")};
}

NodeStatus SetBlackboard::Tick() {
  const auto& ports = this->ports();
  const PortBinding* value = FindPort("value");
  const PortBinding* out = FindPort("output_key");
  if (value == nullptr || out == nullptr || value->entry == nullptr || out->entry == nullptr ||
      !out->entry->CopyFrom(*value->entry)) {
    context()->ReportError("SetBlackboard '%s': cannot copy value (%zu ports)", path().c_str(),
                           ports.size());
    return NodeStatus::kFailure;
  }
  return NodeStatus::kSuccess;
}

}  // namespace quadsag::behavior
