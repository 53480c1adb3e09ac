#pragma once
// Statuses, port declarations and string conversion for the behavior-tree engine.
//
// Port types are plain C++ types. bool, int, int64_t, double and std::string convert from XML
// attribute text out of the box; an enum or user type T becomes a port type by specialising
//
//   template <> struct quadsag::behavior::Convert<T> {
//     static constexpr const char* kName = "Side";
//     static bool FromString(std::string_view text, T* out, std::string* error);
//     static std::string ToString(const T& value);
//   };
//
// (EnumConvert below does it from a name table.)
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace quadsag::behavior {

// Values equal the bt_transition_t constants so they go onto BT_STATUS unchanged.
enum class NodeStatus : int8_t {
  kIdle = 0,
  kRunning = 1,
  kSuccess = 2,
  kFailure = 3,
  kSkipped = 4,
};

const char* ToString(NodeStatus status);
inline bool IsCompleted(NodeStatus s) {
  return s == NodeStatus::kSuccess || s == NodeStatus::kFailure;
}

// Cheap type identity (one address per type), compared at every port access.
using TypeId = const void*;
template <class T>
TypeId TypeIdOf() {
  static const char tag = 0;
  return &tag;
}

// Capacity reserved for every std::string on a blackboard; longer writes are refused so that
// a tick never allocates.
inline constexpr std::size_t kBlackboardStringCapacity = 127;

template <class T>
struct Convert;  // specialise for user types (see top of file)

template <>
struct Convert<bool> {
  static constexpr const char* kName = "bool";
  static bool FromString(std::string_view text, bool* out, std::string* error);
  static std::string ToString(bool v) { return v ? "true" : "false"; }
};
template <>
struct Convert<int> {
  static constexpr const char* kName = "int";
  static bool FromString(std::string_view text, int* out, std::string* error);
  static std::string ToString(int v) { return std::to_string(v); }
};
template <>
struct Convert<int64_t> {
  static constexpr const char* kName = "int64";
  static bool FromString(std::string_view text, int64_t* out, std::string* error);
  static std::string ToString(int64_t v) { return std::to_string(v); }
};
template <>
struct Convert<double> {
  static constexpr const char* kName = "double";
  static bool FromString(std::string_view text, double* out, std::string* error);
  static std::string ToString(double v);
};
template <>
struct Convert<std::string> {
  static constexpr const char* kName = "string";
  static bool FromString(std::string_view text, std::string* out, std::string* error);
  static std::string ToString(const std::string& v) { return v; }
};

// Conversion for an enum from a table of {name, value}; use inside a Convert specialisation.
template <class E>
struct EnumName {
  const char* name;
  E value;
};
template <class E, std::size_t N>
bool EnumFromString(const EnumName<E> (&table)[N], const char* type_name, std::string_view text,
                    E* out, std::string* error) {
  for (const auto& entry : table) {
    if (text == entry.name) {
      *out = entry.value;
      return true;
    }
  }
  if (error) {
    *error = std::string("'") + std::string(text) + "' is not a " + type_name + " (one of";
    for (const auto& entry : table) *error += std::string(" ") + entry.name;
    *error += ")";
  }
  return false;
}
template <class E, std::size_t N>
std::string EnumToString(const EnumName<E> (&table)[N], E value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

// --- Blackboard entries (typed storage) --------------------------------------------------------

class EntryBase {
 public:
  virtual ~EntryBase() = default;
  TypeId type() const { return type_; }
  bool written() const { return written_; }
  // Copies a value of the same type; false (and nothing written) on a type mismatch or when a
  // string exceeds the reserved capacity.
  virtual bool CopyFrom(const EntryBase& other) = 0;
  virtual std::string Format() const = 0;

 protected:
  explicit EntryBase(TypeId type) : type_(type) {}
  TypeId type_;
  bool written_ = false;
};

template <class T>
class Entry final : public EntryBase {
 public:
  Entry() : EntryBase(TypeIdOf<T>()) {
    if constexpr (std::is_same_v<T, std::string>) value_.reserve(kBlackboardStringCapacity);
  }
  const T& value() const { return value_; }
  bool Set(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (v.size() > kBlackboardStringCapacity) return false;
      value_.assign(v.data(), v.size());  // within capacity: no allocation
    } else {
      value_ = v;
    }
    written_ = true;
    return true;
  }
  bool SetString(std::string_view v) requires std::is_same_v<T, std::string> {
    if (v.size() > kBlackboardStringCapacity) return false;
    value_.assign(v.data(), v.size());
    written_ = true;
    return true;
  }
  bool CopyFrom(const EntryBase& other) override {
    if (other.type() != type_) return false;
    const auto& o = static_cast<const Entry<T>&>(other);
    if (!o.written()) return false;
    return Set(o.value_);
  }
  std::string Format() const override {
    return written_ ? Convert<T>::ToString(value_) : std::string("<unset>");
  }

 private:
  T value_{};
};

// What the loader needs to know about a port type.
struct TypeInfo {
  TypeId id = nullptr;
  std::string name;
  std::function<std::unique_ptr<EntryBase>()> make_entry;
  // Parses text into a freshly made entry of this type.
  std::function<bool(std::string_view, EntryBase*, std::string*)> parse;
};

template <class T>
TypeInfo MakeTypeInfo() {
  TypeInfo info;
  info.id = TypeIdOf<T>();
  info.name = Convert<T>::kName;
  info.make_entry = [] { return std::make_unique<Entry<T>>(); };
  info.parse = [](std::string_view text, EntryBase* entry, std::string* error) {
    T value{};
    if (!Convert<T>::FromString(text, &value, error)) return false;
    if (!static_cast<Entry<T>*>(entry)->Set(value)) {
      if (error) *error = "value longer than the blackboard string capacity";
      return false;
    }
    return true;
  };
  return info;
}

// --- Ports --------------------------------------------------------------------------------------

enum class PortDirection { kInput, kOutput, kInOut };
const char* ToString(PortDirection d);

struct PortInfo {
  std::string name;
  PortDirection direction = PortDirection::kInput;
  std::shared_ptr<const TypeInfo> type;  // null: any type (the type of the blackboard entry)
  std::optional<std::string> default_text;
  std::string description;
};
using PortList = std::vector<PortInfo>;

template <class T>
PortInfo MakePort(PortDirection dir, std::string name, std::string description) {
  PortInfo p;
  p.name = std::move(name);
  p.direction = dir;
  p.type = std::make_shared<const TypeInfo>(MakeTypeInfo<T>());
  p.description = std::move(description);
  return p;
}

// Required input port (no default).
template <class T>
PortInfo InputPort(std::string name, std::string description = "") {
  return MakePort<T>(PortDirection::kInput, std::move(name), std::move(description));
}
// Input port with a default value, used when the XML omits it.
template <class T>
PortInfo InputPort(std::string name, const T& default_value, std::string description) {
  PortInfo p = MakePort<T>(PortDirection::kInput, std::move(name), std::move(description));
  p.default_text = Convert<T>::ToString(default_value);
  return p;
}
// Output ports are optional: an unbound output is not written.
template <class T>
PortInfo OutputPort(std::string name, std::string description = "") {
  return MakePort<T>(PortDirection::kOutput, std::move(name), std::move(description));
}
template <class T>
PortInfo BidirectionalPort(std::string name, std::string description = "") {
  return MakePort<T>(PortDirection::kInOut, std::move(name), std::move(description));
}
// A port whose type is taken from the blackboard entry it is bound to (SetBlackboard).
PortInfo AnyTypePort(PortDirection dir, std::string name, std::string description = "");

}  // namespace quadsag::behavior
