#include "quadsag/lcmreflect/decoder.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <utility>

namespace quadsag::lcmreflect {

const char* DecodeErrorReasonName(DecodeError::Reason reason) {
  switch (reason) {
    case DecodeError::Reason::kUnknownFingerprint:
      return "unknown fingerprint";
    case DecodeError::Reason::kWrongType:
      return "wrong type";
    case DecodeError::Reason::kTruncated:
      return "truncated";
    case DecodeError::Reason::kArraySize:
      return "array size out of range";
    case DecodeError::Reason::kBadString:
      return "bad string";
    case DecodeError::Reason::kTooDeep:
      return "nested too deep";
  }
  return "?";
}

namespace {

std::string Hex64(uint64_t value) {
  char buffer[19] = "0x";
  const auto result = std::to_chars(buffer + 2, buffer + sizeof(buffer), value, 16);
  return std::string(buffer, result.ptr);
}

uint64_t ReadBigEndian(const uint8_t* p, int bytes) {
  uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

class MessageDecoder {
 public:
  MessageDecoder(const TypeRegistry& registry, const DecodeOptions& options, const uint8_t* data,
                 size_t size)
      : registry_(registry), options_(options), data_(data), size_(size) {}

  void DecodeStruct(const StructDef& def, const std::string& prefix, int depth) {
    if (depth > options_.max_depth) {
      throw DecodeError(DecodeError::Reason::kTooDeep, "'" + prefix + "' is nested more than " +
                                                           std::to_string(options_.max_depth) +
                                                           " levels deep");
    }
    // Scalar integer members seen so far in this instance: they size later variable arrays.
    std::vector<std::pair<const std::string*, int64_t>> sizes;
    for (const Member& member : def.members) {
      const std::string name = prefix + member.name;
      if (member.dimensions.empty()) {
        const int64_t value = DecodeScalar(member.type, name, depth);
        if (IsIntegerKind(member.type.kind)) sizes.emplace_back(&member.name, value);
        continue;
      }
      std::vector<int64_t> extents;
      int64_t total = 1;
      for (const Dimension& dim : member.dimensions) {
        int64_t extent = dim.fixed_size;
        if (dim.is_variable) {
          extent = -1;
          for (const auto& [sizer, value] : sizes) {
            if (*sizer == dim.size_text) extent = value;
          }
          if (extent < 0 || extent > options_.max_array_elements) {
            throw DecodeError(DecodeError::Reason::kArraySize,
                              "array '" + name + "' sized by '" + prefix + dim.size_text +
                                  "' = " + std::to_string(extent) + " is out of range [0, " +
                                  std::to_string(options_.max_array_elements) + "]");
          }
        }
        extents.push_back(extent);
        total = extent == 0 ? 0 : total * extent;
        if (total > options_.max_array_elements) {
          throw DecodeError(DecodeError::Reason::kArraySize,
                            "array '" + name + "' has more than " +
                                std::to_string(options_.max_array_elements) + " elements");
        }
      }
      if (member.type.kind == ScalarKind::kByte) {
        DecodeBytes(name, total);
      } else {
        Need(static_cast<size_t>(total) * MinimumSize(member.type), name);
        DecodeArray(member, extents, 0, name, depth);
      }
    }
  }

  size_t position() const { return pos_; }
  std::vector<Field>& fields() { return fields_; }

 private:
  static size_t MinimumSize(const TypeRef& type) {
    // A string is at least its length and the terminating NUL; a struct is checked member by
    // member.
    if (type.kind == ScalarKind::kString) return 5;
    return PrimitiveWireBytes(type.kind);
  }

  void Need(size_t bytes, const std::string& name) const {
    if (bytes > size_ - pos_) {
      throw DecodeError(DecodeError::Reason::kTruncated,
                        "message truncated: '" + name + "' needs " + std::to_string(bytes) +
                            " bytes at offset " + std::to_string(pos_) + ", only " +
                            std::to_string(size_ - pos_) + " left");
    }
  }

  uint64_t Take(int bytes, const std::string& name) {
    Need(static_cast<size_t>(bytes), name);
    const uint64_t value = ReadBigEndian(data_ + pos_, bytes);
    pos_ += static_cast<size_t>(bytes);
    return value;
  }

  void DecodeArray(const Member& member, const std::vector<int64_t>& extents, size_t level,
                   const std::string& name, int depth) {
    if (level == extents.size()) {
      DecodeScalar(member.type, name, depth);
      return;
    }
    for (int64_t i = 0; i < extents[level]; ++i) {
      DecodeArray(member, extents, level + 1, name + "[" + std::to_string(i) + "]", depth);
    }
  }

  void DecodeBytes(const std::string& name, int64_t count) {
    Need(static_cast<size_t>(count), name);
    Field field;
    field.name = name;
    field.kind = FieldKind::kBytes;
    field.integer = count;
    if (options_.include_all_bytes || count <= options_.max_inline_bytes) {
      field.bytes_included = true;
      field.text.assign(reinterpret_cast<const char*>(data_ + pos_), static_cast<size_t>(count));
    }
    pos_ += static_cast<size_t>(count);
    fields_.push_back(std::move(field));
  }

  // Decodes one element; returns its integer value (0 for non-integers).
  int64_t DecodeScalar(const TypeRef& type, const std::string& name, int depth) {
    Field field;
    field.name = name;
    switch (type.kind) {
      case ScalarKind::kInt8:
        field.integer = static_cast<int8_t>(Take(1, name));
        break;
      case ScalarKind::kInt16:
        field.integer = static_cast<int16_t>(Take(2, name));
        break;
      case ScalarKind::kInt32:
        field.integer = static_cast<int32_t>(Take(4, name));
        break;
      case ScalarKind::kInt64:
        field.integer = static_cast<int64_t>(Take(8, name));
        break;
      case ScalarKind::kByte:
        field.integer = static_cast<uint8_t>(Take(1, name));
        break;
      case ScalarKind::kBoolean:
        field.kind = FieldKind::kBoolean;
        field.integer = Take(1, name) != 0 ? 1 : 0;
        break;
      case ScalarKind::kFloat:
        field.kind = FieldKind::kFloat;
        field.real = std::bit_cast<float>(static_cast<uint32_t>(Take(4, name)));
        break;
      case ScalarKind::kDouble:
        field.kind = FieldKind::kDouble;
        field.real = std::bit_cast<double>(Take(8, name));
        break;
      case ScalarKind::kString: {
        field.kind = FieldKind::kString;
        const int32_t length = static_cast<int32_t>(Take(4, name));
        if (length <= 0) {
          throw DecodeError(DecodeError::Reason::kBadString,
                            "string '" + name + "' has length " + std::to_string(length) +
                                " (it must count the terminating NUL)");
        }
        Need(static_cast<size_t>(length), name);
        field.text.assign(reinterpret_cast<const char*>(data_ + pos_),
                          static_cast<size_t>(length - 1));
        pos_ += static_cast<size_t>(length);
        break;
      }
      case ScalarKind::kStruct:
        DecodeStruct(*registry_.FindByName(type.struct_name), name + ".", depth + 1);
        return 0;
    }
    const int64_t value = field.integer;
    fields_.push_back(std::move(field));
    return value;
  }

  const TypeRegistry& registry_;
  const DecodeOptions& options_;
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 8;  // after the fingerprint
  std::vector<Field> fields_;
};

}  // namespace

bool PeekFingerprint(const void* data, size_t size, uint64_t* fingerprint) {
  if (size < 8 || data == nullptr) return false;
  *fingerprint = ReadBigEndian(static_cast<const uint8_t*>(data), 8);
  return true;
}

DecodedMessage Decode(const TypeRegistry& registry, const void* data, size_t size,
                      const DecodeOptions& options) {
  uint64_t fingerprint = 0;
  if (!PeekFingerprint(data, size, &fingerprint)) {
    throw DecodeError(DecodeError::Reason::kTruncated,
                      "message truncated: " + std::to_string(size) +
                          " bytes, shorter than the 8-byte fingerprint");
  }
  const StructDef* type = registry.FindByFingerprint(fingerprint);
  if (type == nullptr) {
    throw DecodeError(DecodeError::Reason::kUnknownFingerprint,
                      "unknown fingerprint " + Hex64(fingerprint) + " (no .lcm type matches)");
  }
  return DecodeAs(registry, *type, data, size, options);
}

DecodedMessage DecodeAs(const TypeRegistry& registry, const StructDef& type, const void* data,
                        size_t size, const DecodeOptions& options) {
  uint64_t fingerprint = 0;
  if (!PeekFingerprint(data, size, &fingerprint)) {
    throw DecodeError(DecodeError::Reason::kTruncated,
                      "message truncated: " + std::to_string(size) +
                          " bytes, shorter than the 8-byte fingerprint");
  }
  const uint64_t expected = registry.Fingerprint(type);
  if (fingerprint != expected) {
    throw DecodeError(DecodeError::Reason::kWrongType, "fingerprint " + Hex64(fingerprint) +
                                                           " is not that of " + type.full_name +
                                                           " (" + Hex64(expected) + ")");
  }
  MessageDecoder decoder(registry, options, static_cast<const uint8_t*>(data), size);
  decoder.DecodeStruct(type, "", 0);
  DecodedMessage message;
  message.type = &type;
  message.fingerprint = fingerprint;
  message.fields = std::move(decoder.fields());
  message.bytes_used = decoder.position();
  return message;
}

std::string FieldValueText(const Field& field) {
  char buffer[64];
  switch (field.kind) {
    case FieldKind::kInteger:
      return std::to_string(field.integer);
    case FieldKind::kBoolean:
      return field.integer != 0 ? "1" : "0";
    case FieldKind::kFloat:
    case FieldKind::kDouble: {
      if (std::isnan(field.real)) return "nan";
      if (std::isinf(field.real)) return field.real > 0 ? "inf" : "-inf";
      const auto result =
          field.kind == FieldKind::kFloat
              ? std::to_chars(buffer, buffer + sizeof(buffer), static_cast<float>(field.real))
              : std::to_chars(buffer, buffer + sizeof(buffer), field.real);
      return std::string(buffer, result.ptr);
    }
    case FieldKind::kString:
      return field.text;
    case FieldKind::kBytes: {
      static constexpr char kDigits[] = "0123456789abcdef";
      std::string hex;
      hex.reserve(field.text.size() * 2);
      for (char c : field.text) {
        const auto byte = static_cast<unsigned char>(c);
        hex += kDigits[byte >> 4];
        hex += kDigits[byte & 15];
      }
      return hex;
    }
  }
  return "";
}

}  // namespace quadsag::lcmreflect
