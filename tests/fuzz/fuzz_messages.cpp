// Every message type through the decode path of every subscriber: bus::SafeDecode (schema
// check, then the generated decoder) and bus::Validate. The first byte picks the type, the rest
// is the datagram. A decoded message must encode, and its encoding decode and encode to the same
// bytes (not to the input's: a boolean byte 2 reads as true and is written as 1).
#include <cstdint>
#include <string>
#include <vector>

#include "message_types.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/wire.hpp"

namespace {

template <class Msg>
void DecodeAndValidate(const uint8_t* data, size_t size) {
  Msg msg{};
  std::string why;
  if (!quadsag::bus::SafeDecode(data, size, &msg, &why)) {
    if (why.empty()) __builtin_trap();  // a refusal always says why
    return;
  }
  const bool valid = quadsag::bus::Validate(msg, &why);
  if constexpr (std::is_same_v<Msg, quadsag::robot_state_t>) {
    // The continuity check the subscribers of ROBOT_STATE run after Validate.
    if (valid) quadsag::bus::StateContinues(quadsag::bus::samples::RobotState(), msg, &why);
  }
  const int n = msg.getEncodedSize();
  if (n < 0 || static_cast<size_t>(n) > size) __builtin_trap();
  std::vector<uint8_t> again(static_cast<size_t>(n));
  if (msg.encode(again.data(), 0, n) != n) __builtin_trap();
  Msg twice{};
  if (!quadsag::bus::SafeDecode(again.data(), again.size(), &twice, &why)) __builtin_trap();
  if (twice.getEncodedSize() != n) __builtin_trap();
  std::vector<uint8_t> third(static_cast<size_t>(n));
  if (twice.encode(third.data(), 0, n) != n || third != again) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int type = data[0] % quadsag::fuzz::kMessageTypeCount;
  quadsag::fuzz::WithMessageType(
      type, [&](auto tag) { DecodeAndValidate<decltype(tag)>(data + 1, size - 1); });
  return 0;
}
