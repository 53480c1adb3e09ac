#pragma once
// HEARTBEAT publisher: process name, state, loop statistics and every tracked drop counter, at a
// low wall-clock rate. The message is built once; updates only change values, so calling
// Update() from a control loop does not allocate once the counter set is fixed.
#include <cstdint>
#include <string>
#include <vector>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/counters.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/heartbeat_t.hpp"

namespace quadsag::bus {

inline constexpr const char* kHeartbeatChannel = "HEARTBEAT";

class HeartbeatPublisher {
 public:
  HeartbeatPublisher(Bus& bus, std::string process, double rate_hz = 2.0);

  // Reports the counters of a publisher or subscriber as "<CHANNEL>.<counter>".
  void Track(const CountedChannel& channel);
  // Reports an integer the process owns, e.g. "lockstep_timeouts".
  void TrackCounter(const std::string& name, const int64_t* value);
  void TrackLoop(const LoopStats* stats) { loop_ = stats; }

  void SetState(int8_t state, const std::string& detail = "");
  int8_t state() const { return msg_.state; }

  // Publishes when the heartbeat period has passed on the wall clock (or `force`).
  // `robot_utime` is the latest robot time the process saw. Returns true if it published.
  bool Update(int64_t robot_utime, bool force = false);

  const heartbeat_t& message() const { return msg_; }

 private:
  struct ChannelEntry {
    const CountedChannel* channel;
    int first_index;
  };
  void Fill(int64_t robot_utime);

  Publisher<heartbeat_t> publisher_;
  int64_t period_us_;
  int64_t last_publish_us_ = 0;
  heartbeat_t msg_{};
  const LoopStats* loop_ = nullptr;
  std::vector<ChannelEntry> channels_;
  std::vector<std::pair<int, const int64_t*>> counters_;
  // This process's sender id on the bus (quadsag/bus/auth.hpp), first among the counters as
  // "bus.source_id": a warning about a second publisher names ids, heartbeats say whose.
  int64_t source_id_ = 0;
};

}  // namespace quadsag::bus
