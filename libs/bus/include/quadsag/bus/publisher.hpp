#pragma once
// Typed publisher with a preallocated encode buffer: a fixed-size message is encoded, given its
// trailer (sender, sequence and, on a keyed bus, a MAC: quadsag/bus/auth.hpp) and sent without
// touching the heap after the first publish.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/counters.hpp"
#include "quadsag/bus/validate.hpp"

namespace quadsag::bus {

template <class Msg>
class Publisher final : public CountedChannel {
 public:
  // `reserve_bytes`: encode buffer size to allocate up front (messages with variable arrays).
  // Outgoing messages are validated too, so NaN or inconsistent sizes never leave the process.
  Publisher(Bus& bus, std::string channel, std::size_t reserve_bytes = 0, bool validate = true)
      : bus_(bus), channel_(std::move(channel)), validate_(validate) {
    Msg empty{};
    buffer_.resize(std::max<std::size_t>(reserve_bytes, empty.getEncodedSize()) +
                   kSignedTrailerBytes);
    if (bus_.auth().keyed()) mac_ = std::make_unique<Mac>(*bus_.auth().key());
  }

  // Returns false (and counts why) if the message is invalid or could not be sent.
  bool Publish(const Msg& msg) {
    if (validate_ && !Validate(msg, &last_error_)) {
      ++counters_.rejected;
      return false;
    }
    const int size = msg.getEncodedSize();
    if (size < 0) {
      ++counters_.decode_errors;
      last_error_ = "cannot compute the encoded size";
      return false;
    }
    const std::size_t needed = static_cast<std::size_t>(size) + kSignedTrailerBytes;
    if (needed > buffer_.size()) buffer_.resize(needed);
    if (msg.encode(buffer_.data(), 0, size) != size) {
      ++counters_.decode_errors;
      last_error_ = "encode failed";
      return false;
    }
    const std::size_t datagram = Seal(bus_.auth(), mac_.get(), channel_, buffer_.data(),
                                      static_cast<std::size_t>(size), &last_error_);
    if (datagram == 0) {
      ++counters_.send_errors;
      return false;
    }
    if (bus_.lcm().publish(channel_, buffer_.data(), static_cast<unsigned>(datagram)) != 0) {
      ++counters_.send_errors;
      last_error_ = "lcm publish failed";
      return false;
    }
    ++counters_.messages;
    return true;
  }

  const std::string& channel() const override { return channel_; }
  const ChannelCounters& counters() const override { return counters_; }
  const std::string& last_error() const override { return last_error_; }
  std::size_t buffer_capacity() const { return buffer_.size(); }

 private:
  Bus& bus_;
  std::string channel_;
  bool validate_;
  std::vector<uint8_t> buffer_;
  std::unique_ptr<Mac> mac_;  // keyed bus only
  ChannelCounters counters_;
  std::string last_error_;
};

}  // namespace quadsag::bus
