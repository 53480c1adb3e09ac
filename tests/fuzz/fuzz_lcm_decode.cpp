// lcmreflect's reflective decoder (what `sag log export`, replay and the log tools use on every
// event) and WireChecker::Check (what every subscriber runs before lcm-gen's decoder), on
// arbitrary bytes against the project's own types. The first byte picks the type the checker
// judges; the decoder finds the type from the fingerprint as for a log event.
#include <cstdint>
#include <memory>
#include <string>

#include "quadsag/lcmreflect/decoder.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/wire_check.hpp"

namespace lr = quadsag::lcmreflect;

namespace {

struct Types {
  lr::TypeRegistry registry;
  std::unique_ptr<lr::WireChecker> checker;
  Types() {
    registry.AddDirectory(QUADSAG_LCMTYPES_DIR);  // the build passes the source folder
    registry.Finalize();
    checker = std::make_unique<lr::WireChecker>(registry);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Types types;
  if (size < 1) return 0;
  const int type = data[0] % types.checker->type_count();
  ++data, --size;
  std::string why;
  const bool accepted = types.checker->Check(type, data, size, &why);
  if (!accepted && why.empty()) __builtin_trap();
  uint64_t fingerprint = 0;
  const bool has_fingerprint = lr::PeekFingerprint(data, size, &fingerprint);
  try {
    lr::DecodeOptions options;
    options.include_all_bytes = (size % 2) == 0;
    const lr::DecodedMessage m = lr::Decode(types.registry, data, size, options);
    if (m.bytes_used > size) __builtin_trap();
    for (const lr::Field& f : m.fields) (void)lr::FieldValueText(f);
  } catch (const lr::DecodeError&) {
    // What the checker accepts, the reflective decoder of the same type decodes too.
    if (accepted && has_fingerprint &&
        types.registry.Fingerprint(types.checker->type(type)) == fingerprint)
      __builtin_trap();
  }
  return 0;
}
