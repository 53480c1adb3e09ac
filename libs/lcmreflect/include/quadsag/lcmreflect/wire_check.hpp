// Structural check of encoded LCM messages against their .lcm schema, before any decoder runs.
//
// The decoders lcm-gen writes resize every variable array to the count the message claims and
// build every string from the length it claims, before they know whether the bytes are there: a
// negative string length throws, a count of 20,000,000 allocates gigabytes. WireChecker walks
// the bytes with the schema instead, without allocating: the fingerprint, every string length
// (1..limit, counting the NUL, and inside the buffer) and that the NUL is the string's last and
// only zero byte, every array count (0..limit, and no more elements than the bytes left can hold
// at the smallest size of one element) and the nesting depth. A message it accepts decodes with
// the generated decoder without an exception and with allocations bounded by the limits and the
// size of the message, and encodes again to the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/types.hpp"

namespace quadsag::lcmreflect {

struct WireLimits {
  // Elements of one variable-size array member in one instance (all dimensions together).
  int64_t max_array_elements = int64_t{1} << 16;
  // Bytes of one string, counting the terminating NUL.
  int64_t max_string_bytes = int64_t{1} << 16;
  // Nesting of struct members (a recursive type must not exhaust the stack).
  int max_depth = 32;
  // Tighter or looser limits for named members, keyed "package.type_t.member":
  // elements for an array member, bytes (with the NUL) for a string or each string of an array.
  std::map<std::string, int64_t> array_elements;
  std::map<std::string, int64_t> string_bytes;
};

class WireChecker {
 public:
  // Compiles every type of a finalized registry. Throws std::invalid_argument when a key of
  // `limits` names no member of the right kind, or a limit is negative.
  explicit WireChecker(const TypeRegistry& registry, WireLimits limits = {});

  // Index of the type whose encoded messages start with `fingerprint`; -1 if none.
  int FindType(uint64_t fingerprint) const;
  int FindType(const std::string& full_name) const;
  const StructDef& type(int index) const { return *structs_.at(index).def; }
  int type_count() const { return static_cast<int>(structs_.size()); }

  // True when `data` is a well-formed message of type `index` within the limits. Never
  // allocates when the message is good; on failure sets *why (if not null), e.g.
  //   "quadsag.detections_t.detections: count 20000000 exceeds the limit 1024".
  bool Check(int index, const void* data, size_t size, std::string* why) const;

 private:
  struct Dim {
    bool variable = false;
    int64_t fixed = 0;
    int slot = -1;  // where the sizing member's value is kept while walking one instance
  };
  struct Op {
    const Member* member = nullptr;
    const StructDef* owner = nullptr;
    ScalarKind kind = ScalarKind::kInt32;
    int nested = -1;    // struct index for kStruct
    int dim_begin = 0;  // into dims_
    int dim_count = 0;
    int store_slot = -1;  // a scalar integer that sizes later arrays of this struct
    int64_t max_elements = 0;
    int64_t max_string = 0;
    size_t element_min_bytes = 0;
  };
  struct Compiled {
    const StructDef* def = nullptr;
    uint64_t fingerprint = 0;
    int op_begin = 0;
    int op_count = 0;
    int slot_count = 0;
    size_t min_bytes = 0;  // smallest encoding of one instance (without the fingerprint)
  };
  enum class Failure {
    kNone,
    kTruncated,
    kNegativeCount,
    kCountOverLimit,
    kCountOverBytes,
    kBadString,
    kStringNul,  // a NUL inside the string, or none at its end
    kTooDeep
  };
  struct Walk;

  size_t MinBytes(int index, std::vector<int>& state);

  std::vector<Compiled> structs_;
  std::vector<Op> ops_;
  std::vector<Dim> dims_;
  std::map<uint64_t, int> by_fingerprint_;
  std::map<std::string, int, std::less<>> by_name_;
  int max_depth_ = 32;
};

}  // namespace quadsag::lcmreflect
