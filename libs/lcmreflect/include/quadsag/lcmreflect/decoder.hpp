// Decodes raw LCM message bytes into a flat list of named fields, from the type definitions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/types.hpp"

namespace quadsag::lcmreflect {

enum class FieldKind { kInteger, kFloat, kDouble, kBoolean, kString, kBytes };

// One leaf value. Names flatten nesting and arrays in row-major order:
// "detections[2].box[3]", "m[1][0]". A byte array is one kBytes field for the whole member.
struct Field {
  std::string name;
  FieldKind kind = FieldKind::kInteger;
  int64_t integer = 0;          // kInteger, kBoolean (0/1); for kBytes, the byte count
  double real = 0.0;            // kFloat, kDouble
  std::string text;             // kString; for kBytes, the raw bytes when included
  bool bytes_included = false;  // kBytes only
};

struct DecodeOptions {
  // Byte arrays longer than this are reported by length only (images), unless include_all_bytes.
  int64_t max_inline_bytes = 256;
  bool include_all_bytes = false;
  // A variable array longer than this is "out of range" rather than an attempt to allocate it.
  int64_t max_array_elements = int64_t{1} << 26;
  // Nesting limit, so that a recursive type cannot exhaust the stack.
  int max_depth = 64;
};

struct DecodedMessage {
  const StructDef* type = nullptr;
  uint64_t fingerprint = 0;
  std::vector<Field> fields;
  size_t bytes_used = 0;  // LCM tolerates trailing bytes; they are reported, not an error
};

class DecodeError : public std::runtime_error {
 public:
  enum class Reason {
    kUnknownFingerprint,
    kWrongType,
    kTruncated,
    kArraySize,
    kBadString,
    kTooDeep,  // recursive types nested deeper than DecodeOptions::max_depth
  };
  DecodeError(Reason reason, const std::string& message)
      : std::runtime_error(message), reason_(reason) {}
  Reason reason() const { return reason_; }

 private:
  Reason reason_;
};

const char* DecodeErrorReasonName(DecodeError::Reason reason);

// Reads the fingerprint (the first 8 bytes, big-endian); false when shorter than 8 bytes.
bool PeekFingerprint(const void* data, size_t size, uint64_t* fingerprint);

// Decodes a message whose type is found from its fingerprint. Throws DecodeError.
DecodedMessage Decode(const TypeRegistry& registry, const void* data, size_t size,
                      const DecodeOptions& options = {});

// Decodes a message that must be of `type` (kWrongType otherwise). Throws DecodeError.
DecodedMessage DecodeAs(const TypeRegistry& registry, const StructDef& type, const void* data,
                        size_t size, const DecodeOptions& options = {});

// Text of a value for CSV/JSON: integers in decimal, floating point in the shortest form that
// reads back to the same value ("nan", "inf", "-inf" for non-finite values), booleans "1"/"0",
// strings as they are, bytes as lowercase hex ("" when not included).
std::string FieldValueText(const Field& field);

}  // namespace quadsag::lcmreflect
