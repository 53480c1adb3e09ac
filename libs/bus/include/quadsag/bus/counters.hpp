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
