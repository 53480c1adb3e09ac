#pragma once
// Every datagram is checked against the message schema (lcmtypes/*.lcm, built into the library)
// BEFORE lcm-gen's decoder sees it. That decoder resizes arrays to the count the bytes claim
// and throws on a negative string length: one hostile datagram could abort a process or make it
// allocate gigabytes. The check bounds every array count and string length by the type's limits
// (WireLimitsForQuadsag below) and by the bytes left in the datagram, without allocating; the
// decode itself is guarded too. A bad datagram is a decode error with a clear reason.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>

namespace quadsag::bus {

// Index of a generated message type (by its getHash()) in the built-in schema; -1 if unknown.
int WireTypeIndex(int64_t hash);
// True when `data` is a well-formed `type` within the limits; never allocates for a good one.
// On failure sets *why, e.g. "quadsag.detections_t.detections: count 20000000 exceeds the limit
// 1024".
bool CheckWire(int type_index, const void* data, std::size_t size, std::string* why);

// The decode every subscriber of this project uses: schema check, then the generated decoder
// inside a try. False with *why = "cannot decode <n> bytes as <type>: <reason>" (if why is not
// null) for anything malformed; `out` is then unspecified (but valid).
template <class Msg>
bool SafeDecode(const void* data, std::size_t size, Msg* out, std::string* why) {
  static const int type = WireTypeIndex(Msg::getHash());
  const auto fail = [&](const std::string& reason) {
    if (why != nullptr)
      *why = "cannot decode " + std::to_string(size) + " bytes as " + Msg::getTypeName() + ": " +
             reason;
    return false;
  };
  if (type < 0) return fail("the built-in schema has no such type");
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return fail("larger than 2 GB");
  if (why == nullptr) {
    if (!CheckWire(type, data, size, nullptr)) return false;
  } else if (!CheckWire(type, data, size, why)) {
    return fail(std::string(*why));
  }
  try {
    if (out->decode(data, 0, static_cast<int>(size)) < 0)
      return fail("the generated decoder failed after the schema check passed");
  } catch (const std::exception& e) {
    return fail(std::string("the generated decoder threw: ") + e.what());
  } catch (...) {
    return fail("the generated decoder threw");
  }
  return true;
}

}  // namespace quadsag::bus
