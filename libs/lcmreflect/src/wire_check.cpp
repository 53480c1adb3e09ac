#include "quadsag/lcmreflect/wire_check.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <set>
#include <stdexcept>

namespace quadsag::lcmreflect {
namespace {

// Sizing members of one struct instance kept on the stack while walking it.
constexpr int kMaxSlots = 16;

bool IsPrimitive(ScalarKind kind) {
  return kind != ScalarKind::kString && kind != ScalarKind::kStruct;
}

std::string Hex64(uint64_t value) {
  char buffer[19] = "0x";
  const auto result = std::to_chars(buffer + 2, buffer + sizeof(buffer), value, 16);
  return std::string(buffer, result.ptr);
}

uint64_t ReadBigEndian(const uint8_t* p, size_t bytes) {
  uint64_t value = 0;
  for (size_t i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

int64_t ReadSigned(const uint8_t* p, ScalarKind kind) {
  switch (kind) {
    case ScalarKind::kInt8:
      return static_cast<int8_t>(p[0]);
    case ScalarKind::kInt16:
      return static_cast<int16_t>(ReadBigEndian(p, 2));
    case ScalarKind::kInt32:
      return static_cast<int32_t>(ReadBigEndian(p, 4));
    case ScalarKind::kInt64:
      return static_cast<int64_t>(ReadBigEndian(p, 8));
    default:
      return 0;
  }
}

}  // namespace

// The state of one Check(): no allocation unless it fails.
struct WireChecker::Walk {
  const WireChecker& checker;
  const uint8_t* data;
  size_t size;
  size_t pos;
  Failure failure = Failure::kNone;
  const Op* op = nullptr;  // the member that failed
  int64_t value = 0;       // the count or length read
  size_t needed = 0;       // bytes needed at `pos`

  Walk(const WireChecker& c, const uint8_t* d, size_t n) : checker(c), data(d), size(n), pos(8) {}

  size_t left() const { return size - pos; }

  bool Fail(Failure f, const Op& o, int64_t v, size_t need = 0) {
    failure = f;
    op = &o;
    value = v;
    needed = need;
    return false;
  }

  bool Need(const Op& o, size_t bytes) {
    if (bytes > left()) return Fail(Failure::kTruncated, o, 0, bytes);
    return true;
  }

  // One element of `o` (a scalar or one array cell); stores an integer into `slots`.
  bool Element(const Op& o, int depth, int64_t* slots) {
    switch (o.kind) {
      case ScalarKind::kString: {
        if (!Need(o, 4)) return false;
        const int64_t length = static_cast<int32_t>(ReadBigEndian(data + pos, 4));
        pos += 4;
        if (length < 1 || length > o.max_string) return Fail(Failure::kBadString, o, length);
        if (!Need(o, static_cast<size_t>(length))) return false;
        // LCM's encoder writes strlen() bytes and a NUL: a string with a NUL inside, or none at
        // its end, decodes but cannot be encoded again (a relaying Publisher would fail).
        const auto* text = data + pos;
        if (text[length - 1] != 0 || std::memchr(text, 0, static_cast<size_t>(length - 1)))
          return Fail(Failure::kStringNul, o, length);
        pos += static_cast<size_t>(length);
        return true;
      }
      case ScalarKind::kStruct:
        return Struct(o.nested, depth + 1, o);
      default: {
        const size_t bytes = PrimitiveWireBytes(o.kind);
        if (!Need(o, bytes)) return false;
        if (o.store_slot >= 0) slots[o.store_slot] = ReadSigned(data + pos, o.kind);
        pos += bytes;
        return true;
      }
    }
  }

  bool AnyMember(const Op& o, int depth, int64_t* slots) {
    if (o.dim_count == 0) return Element(o, depth, slots);
    int64_t total = 1;
    bool variable = false;
    for (int d = 0; d < o.dim_count; ++d) {
      const Dim& dim = checker.dims_[static_cast<size_t>(o.dim_begin + d)];
      const int64_t extent = dim.variable ? slots[dim.slot] : dim.fixed;
      variable = variable || dim.variable;
      if (extent < 0) return Fail(Failure::kNegativeCount, o, extent);
      if (extent > 0 && total > INT64_MAX / extent)
        total = INT64_MAX;  // saturate
      else
        total *= extent;
      // Every prefix: the generated decoder allocates the outer vectors before the inner ones
      // (m[rows][cols] with cols = 0 still makes `rows` empty vectors).
      if (variable && total > o.max_elements) return Fail(Failure::kCountOverLimit, o, total);
    }
    if (o.element_min_bytes > 0 && static_cast<uint64_t>(total) > left() / o.element_min_bytes)
      return Fail(Failure::kCountOverBytes, o, total);
    if (IsPrimitive(o.kind)) {  // contiguous: no per-element work
      pos += static_cast<size_t>(total) * o.element_min_bytes;
      return true;
    }
    for (int64_t i = 0; i < total; ++i)
      if (!Element(o, depth, slots)) return false;
    return true;
  }

  bool Struct(int index, int depth, const Op& via) {
    if (depth > checker.max_depth_) return Fail(Failure::kTooDeep, via, depth);
    const Compiled& c = checker.structs_[static_cast<size_t>(index)];
    int64_t slots[kMaxSlots] = {};
    for (int i = 0; i < c.op_count; ++i)
      if (!AnyMember(checker.ops_[static_cast<size_t>(c.op_begin + i)], depth, slots)) return false;
    return true;
  }
};

WireChecker::WireChecker(const TypeRegistry& registry, WireLimits limits)
    : max_depth_(limits.max_depth) {
  if (limits.max_array_elements < 0 || limits.max_string_bytes < 1 || limits.max_depth < 1)
    throw std::invalid_argument("wire limits must be positive");
  const std::vector<const StructDef*> types = registry.Types();
  for (const StructDef* def : types) {
    by_name_.emplace(def->full_name, static_cast<int>(structs_.size()));
    Compiled c;
    c.def = def;
    c.fingerprint = registry.Fingerprint(*def);
    by_fingerprint_.emplace(c.fingerprint, static_cast<int>(structs_.size()));
    structs_.push_back(c);
  }
  std::set<std::string> used_array_keys, used_string_keys;
  for (Compiled& c : structs_) {
    const StructDef& def = *c.def;
    // The members that size a variable array get a slot.
    std::map<std::string, int, std::less<>> slot_of;
    for (const lcmreflect::Member& m : def.members)
      for (const Dimension& dim : m.dimensions)
        if (dim.is_variable && !slot_of.count(dim.size_text)) {
          const int slot = static_cast<int>(slot_of.size());
          if (slot >= kMaxSlots)
            throw std::invalid_argument(def.full_name + " has more than " +
                                        std::to_string(kMaxSlots) + " array-sizing members");
          slot_of.emplace(dim.size_text, slot);
        }
    c.slot_count = static_cast<int>(slot_of.size());
    c.op_begin = static_cast<int>(ops_.size());
    for (const lcmreflect::Member& m : def.members) {
      Op op;
      op.member = &m;
      op.owner = &def;
      op.kind = m.type.kind;
      if (m.type.kind == ScalarKind::kStruct) op.nested = by_name_.at(m.type.struct_name);
      if (m.dimensions.empty()) {
        const auto found = slot_of.find(m.name);
        if (found != slot_of.end()) op.store_slot = found->second;
      }
      op.dim_begin = static_cast<int>(dims_.size());
      op.dim_count = static_cast<int>(m.dimensions.size());
      for (const Dimension& dim : m.dimensions) {
        Dim d;
        d.variable = dim.is_variable;
        d.fixed = dim.fixed_size;
        if (dim.is_variable) d.slot = slot_of.at(dim.size_text);
        dims_.push_back(d);
      }
      const std::string key = def.full_name + "." + m.name;
      op.max_elements = limits.max_array_elements;
      if (const auto it = limits.array_elements.find(key); it != limits.array_elements.end()) {
        if (m.dimensions.empty() || it->second < 0)
          throw std::invalid_argument("wire limit for '" + key + "': not an array member");
        op.max_elements = it->second;
        used_array_keys.insert(key);
      }
      op.max_string = limits.max_string_bytes;
      if (const auto it = limits.string_bytes.find(key); it != limits.string_bytes.end()) {
        if (m.type.kind != ScalarKind::kString || it->second < 1)
          throw std::invalid_argument("wire limit for '" + key + "': not a string member");
        op.max_string = it->second;
        used_string_keys.insert(key);
      }
      ops_.push_back(op);
    }
    c.op_count = static_cast<int>(ops_.size()) - c.op_begin;
  }
  for (const auto& [key, value] : limits.array_elements)
    if (!used_array_keys.count(key))
      throw std::invalid_argument("wire limit for '" + key + "': no such array member");
  for (const auto& [key, value] : limits.string_bytes)
    if (!used_string_keys.count(key))
      throw std::invalid_argument("wire limit for '" + key + "': no such string member");
  // Smallest encoding of every struct, then of every element.
  std::vector<int> state(structs_.size(), 0);  // 0 unknown, 1 in progress, 2 done
  for (size_t i = 0; i < structs_.size(); ++i) MinBytes(static_cast<int>(i), state);
  for (Op& op : ops_) {
    if (op.kind == ScalarKind::kString)
      op.element_min_bytes = 5;  // length + NUL
    else if (op.kind == ScalarKind::kStruct)
      op.element_min_bytes = structs_[static_cast<size_t>(op.nested)].min_bytes;
    else
      op.element_min_bytes = PrimitiveWireBytes(op.kind);
  }
}

size_t WireChecker::MinBytes(int index, std::vector<int>& state) {
  Compiled& c = structs_[static_cast<size_t>(index)];
  if (state[static_cast<size_t>(index)] == 2) return c.min_bytes;
  // A type can only contain itself through a variable array, whose smallest size is zero.
  if (state[static_cast<size_t>(index)] == 1) return 0;
  state[static_cast<size_t>(index)] = 1;
  size_t total = 0;
  for (int i = 0; i < c.op_count; ++i) {
    const Op& op = ops_[static_cast<size_t>(c.op_begin + i)];
    size_t count = 1;
    for (int d = 0; d < op.dim_count; ++d) {
      const Dim& dim = dims_[static_cast<size_t>(op.dim_begin + d)];
      count = dim.variable ? 0 : count * static_cast<size_t>(dim.fixed);
    }
    if (count == 0) continue;
    size_t element = PrimitiveWireBytes(op.kind);
    if (op.kind == ScalarKind::kString) element = 5;
    if (op.kind == ScalarKind::kStruct) element = MinBytes(op.nested, state);
    total += count * element;
  }
  c.min_bytes = total;
  state[static_cast<size_t>(index)] = 2;
  return total;
}

int WireChecker::FindType(uint64_t fingerprint) const {
  const auto it = by_fingerprint_.find(fingerprint);
  return it == by_fingerprint_.end() ? -1 : it->second;
}

int WireChecker::FindType(const std::string& full_name) const {
  const auto it = by_name_.find(full_name);
  return it == by_name_.end() ? -1 : it->second;
}

bool WireChecker::Check(int index, const void* data, size_t size, std::string* why) const {
  if (index < 0 || index >= type_count()) {
    if (why) *why = "no such type";
    return false;
  }
  const Compiled& c = structs_[static_cast<size_t>(index)];
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (bytes == nullptr || size < 8) {
    if (why)
      *why = std::to_string(size) + " bytes, shorter than the 8-byte fingerprint of " +
             c.def->full_name;
    return false;
  }
  const uint64_t fingerprint = ReadBigEndian(bytes, 8);
  if (fingerprint != c.fingerprint) {
    if (why) {
      *why = "fingerprint " + Hex64(fingerprint) + " is not that of " + c.def->full_name + " (" +
             Hex64(c.fingerprint) + ")";
      const int other = FindType(fingerprint);
      if (other >= 0) *why += ": a " + structs_[static_cast<size_t>(other)].def->full_name;
    }
    return false;
  }
  Walk walk(*this, bytes, size);
  Op top;
  top.owner = c.def;
  if (walk.Struct(index, 0, top)) return true;
  if (why == nullptr) return false;
  const Op& op = *walk.op;
  const std::string name =
      op.member != nullptr ? op.owner->full_name + "." + op.member->name : c.def->full_name;
  const std::string value = std::to_string(walk.value);
  switch (walk.failure) {
    case Failure::kTruncated:
      *why = "truncated: " + name + " needs " + std::to_string(walk.needed) + " bytes at offset " +
             std::to_string(walk.pos) + ", " + std::to_string(walk.left()) + " left";
      break;
    case Failure::kNegativeCount:
      *why = name + ": count " + value + " is negative";
      break;
    case Failure::kCountOverLimit:
      *why = name + ": count " + value + " exceeds the limit " + std::to_string(op.max_elements);
      break;
    case Failure::kCountOverBytes:
      *why = name + ": count " + value + " needs at least " + std::to_string(op.element_min_bytes) +
             " bytes each, only " + std::to_string(walk.left()) + " bytes left";
      break;
    case Failure::kBadString:
      *why = name + ": string length " + value + " is outside 1.." + std::to_string(op.max_string) +
             " (it counts the terminating NUL)";
      break;
    case Failure::kStringNul:
      *why = name + ": string of length " + value +
             " does not end with its only NUL (LCM strings hold no NUL byte)";
      break;
    case Failure::kTooDeep:
      *why = name + ": nested more than " + std::to_string(max_depth_) + " levels deep";
      break;
    case Failure::kNone:
      *why = "malformed";
      break;
  }
  return false;
}

}  // namespace quadsag::lcmreflect
