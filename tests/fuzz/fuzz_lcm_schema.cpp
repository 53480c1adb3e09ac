// lcmreflect's .lcm parser and type registry on arbitrary text, then what the log tools and the
// bus build from a registry that finalizes: the wire checker, and a decode of a zero-filled
// message of every type (the smallest message: every variable array empty).
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "quadsag/lcmreflect/decoder.hpp"
#include "quadsag/lcmreflect/parser.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/wire_check.hpp"

namespace lr = quadsag::lcmreflect;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lr::TypeRegistry registry;
  try {
    registry.AddText(text, "fuzz.lcm");
    registry.Finalize();
  } catch (const lr::ParseError&) {
    return 0;  // the documented error
  }
  lr::WireChecker checker(registry);
  std::vector<uint8_t> message(64, 0);
  for (int i = 0; i < checker.type_count(); ++i) {
    const uint64_t fp = registry.Fingerprint(checker.type(i));
    if (checker.FindType(fp) < 0) __builtin_trap();
    for (int b = 0; b < 8; ++b) message[b] = static_cast<uint8_t>(fp >> (56 - 8 * b));
    std::string why;
    if (!checker.Check(i, message.data(), message.size(), &why) && why.empty()) __builtin_trap();
    try {
      lr::DecodeAs(registry, checker.type(i), message.data(), message.size());
    } catch (const lr::DecodeError&) {
      // Zeros are no valid message of a type with a string (length 0): an error, not a crash.
    }
  }
  return 0;
}
