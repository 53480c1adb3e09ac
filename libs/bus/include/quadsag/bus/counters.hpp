#pragma once
// Counters a Publisher or Subscriber keeps, so drops and rejects are never silent.
#include <cstdint>
#include <string>

namespace quadsag::bus {

struct ChannelCounters {
  uint64_t messages = 0;       // delivered (subscriber) or sent (publisher)
  uint64_t rejected = 0;       // failed validation (not delivered / not sent)
  uint64_t decode_errors = 0;  // malformed bytes or wrong fingerprint
  uint64_t send_errors = 0;    // publish failed
  // Subscribers only (quadsag/bus/auth.hpp): dropped on a keyed bus for a missing or bad MAC,
  // and for a sequence that is not after its sender's latest or not fresh; senders heard on the
  // channel within the last second (more than one: a warning).
  uint64_t unauthenticated = 0;
  uint64_t replayed = 0;
  uint64_t publishers = 0;
  // Subscribers only: refused for a stamp a clock restart explains (the simulator's RESET):
  // stamped before the restart and still in flight, or after one this process's clock has not
  // taken yet (quadsag/bus/subscriber.hpp). Dropped like a reject, but not an error.
  uint64_t restart_drops = 0;
};

// Anything whose counters a heartbeat can report.
class CountedChannel {
 public:
  virtual ~CountedChannel() = default;
  virtual const std::string& channel() const = 0;
  virtual const ChannelCounters& counters() const = 0;
  virtual const std::string& last_error() const = 0;
};

}  // namespace quadsag::bus
