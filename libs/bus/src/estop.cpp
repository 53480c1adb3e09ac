#include "quadsag/bus/estop.hpp"

#include <chrono>

#include "quadsag/bus/channels.hpp"

namespace quadsag::bus {

EstopEvent EstopLatch::Apply(const estop_t& m) {
  switch (m.command) {
    case estop_t::ENGAGE:
      if (engaged_) return EstopEvent::kNone;  // repeats (the driver's at 10 Hz) change nothing
      engaged_ = true;
      engaged_by_ = m.source;
      reason_ = m.reason;
      ++engages_;
      return EstopEvent::kEngaged;
    case estop_t::RESET:
      if (role_ != EstopRole::kDriver) return EstopEvent::kNone;  // a request to the driver
      ++reset_requests_;
      break;
    case estop_t::RELEASED:
      // The driver's own answer, looped back to it, is no news; a node lets go on it only.
      if (role_ != EstopRole::kNode) return EstopEvent::kNone;
      break;
    default:
      return EstopEvent::kNone;
  }
  if (!engaged_) return EstopEvent::kNone;
  engaged_ = false;
  ++releases_;
  return EstopEvent::kReleased;
}

std::string EstopLatch::Describe() const {
  if (!engaged_) return "";
  std::string s = "E-stop engaged by '" + engaged_by_ + "'";
  if (!reason_.empty()) s += " (" + reason_ + ")";
  return s;
}

Estop::Estop(Bus& bus, EstopRole role, std::string process_name)
    : name_(std::move(process_name)),
      latch_(role),
      publisher_(bus, channels::kEstop),
      subscriber_(bus, channels::kEstop, 64, [this](const estop_t& m) { OnMessage(m); }) {}

void Estop::OnMessage(const estop_t& m) {
  // The driver hears its own 10 Hz ENGAGE repeats looped back. One sent just before a RESET and
  // handled just after it latched the driver again, silently, while it answered RELEASED: the
  // nodes and a soak started a mission on a stopped robot (a search timed out).
  if (latch_.role() == EstopRole::kDriver && m.command == estop_t::ENGAGE && m.source == name_)
    return;
  latch_.Apply(m);
}

bool Estop::TakeEngaged() {
  const bool fresh = latch_.engages() != taken_engages_;
  taken_engages_ = latch_.engages();
  return fresh;
}

bool Estop::TakeReleased() {
  const bool fresh = latch_.releases() != taken_releases_;
  taken_releases_ = latch_.releases();
  return fresh;
}

bool Estop::TakeResetRequest() {
  const bool fresh = latch_.reset_requests() != taken_resets_;
  taken_resets_ = latch_.reset_requests();
  return fresh;
}

bool Estop::Send(int8_t command, const std::string& reason) {
  estop_t m{};
  m.utime = std::chrono::duration_cast<std::chrono::microseconds>(
                std::chrono::system_clock::now().time_since_epoch())
                .count();
  m.command = command;
  m.source = name_;
  m.reason = reason;
  return publisher_.Publish(m);
}

void Estop::Track(HeartbeatPublisher* heartbeat) const {
  heartbeat->Track(subscriber_);
  heartbeat->TrackCounter("estop_engages", &latch_.engages());
  heartbeat->TrackCounter("estop_releases", &latch_.releases());
}

}  // namespace quadsag::bus
