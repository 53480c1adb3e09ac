#pragma once
// Plain config structs loaded from YAML with a precise error for every bad field.
//
// A config struct lists its fields once, in a Serialize() member:
//
//   struct Gains {
//     double kp = 400.0;
//     std::array<double, 3> axis{0, 0, 1};
//     std::optional<double> kd;        // optional: may be absent
//     template <class Archive> void Serialize(Archive* a) {
//       a->Visit("kp", &kp, config::Bounds{0.0, 1e4});
//       a->Visit("axis", &axis);
//       a->Visit("kd", &kd);
//     }
//     bool IsValid(std::string* error) const;   // optional cross-field checks
//   };
//
// Every key is required unless the field is a std::optional or is visited with VisitOptional
// (which keeps the default). Unknown keys are errors. Errors read
//   "<file>: <key.path>: <what was expected>" (the line number is appended when known).
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace quadsag::config {

// Inclusive numeric bounds checked after a number is read.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

// Thrown inside the reader; LoadYaml* turn it into the error string.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
concept HasIsValid = requires(const T t, std::string* e) {
  { t.IsValid(e) } -> std::same_as<bool>;
};

class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // Required field (or optional when T is std::optional).
  template <class T>
  void Visit(const char* key, T* value, std::optional<Bounds> bounds = std::nullopt) {
    visited_.insert(key);
    const YAML::Node child = node_[key];
    if (!child.IsDefined() || child.IsNull()) {
      if constexpr (IsOptional<T>::value) {
        value->reset();
        return;
      } else {
        Fail(Join(key), "missing required key", node_);
      }
    }
    Read(child, Join(key), value, bounds);
  }

  // Field that keeps its default value when the key is absent.
  template <class T>
  void VisitOptional(const char* key, T* value, std::optional<Bounds> bounds = std::nullopt) {
    visited_.insert(key);
    const YAML::Node child = node_[key];
    if (!child.IsDefined() || child.IsNull()) return;
    Read(child, Join(key), value, bounds);
  }

  // String field restricted to a set of names.
  void VisitEnum(const char* key, std::string* value, const std::vector<std::string>& allowed,
                 bool required = true);

  // Raises an error for every key of this mapping that no Visit named.
  void CheckNoUnknownKeys() const;

  [[noreturn]] void Fail(const std::string& path, const std::string& what,
                         const YAML::Node& where) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  // Reads any supported type at a given node (public so custom readers can reuse it).
  template <class T>
  void Read(const YAML::Node& n, const std::string& path, T* value,
            std::optional<Bounds> bounds = std::nullopt) const;

 private:
  template <class T>
  struct IsOptional : std::false_type {};
  template <class T>
  struct IsOptional<std::optional<T>> : std::true_type {};

  std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  double ReadNumber(const YAML::Node& n, const std::string& path, std::optional<Bounds> b) const;
  int64_t ReadInteger(const YAML::Node& n, const std::string& path, std::optional<Bounds> b) const;
  bool ReadBool(const YAML::Node& n, const std::string& path) const;
  std::string ReadString(const YAML::Node& n, const std::string& path) const;
  void ExpectSequence(const YAML::Node& n, const std::string& path, int size, const char* of) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> visited_;
};

template <class T>
concept Serializable = requires(T t, YamlReader* a) {
  t.Serialize(a);
};

namespace internal {
template <class T>
struct IsStdVector : std::false_type {};
template <class T, class A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsStdMap : std::false_type {};
template <class V>
struct IsStdMap<std::map<std::string, V>> : std::true_type {};
template <class T>
struct IsStdOptional : std::false_type {};
template <class T>
struct IsStdOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsFixedEigen : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct IsFixedEigen<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};
template <class T>
const char* NameOf() {
  if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else
    return "a mapping";
}
}  // namespace internal

template <class T>
void YamlReader::Read(const YAML::Node& n, const std::string& path, T* value,
                      std::optional<Bounds> bounds) const {
  using namespace internal;
  if constexpr (std::is_same_v<T, bool>) {
    *value = ReadBool(n, path);
  } else if constexpr (std::is_integral_v<T>) {
    Bounds b = bounds.value_or(Bounds{});
    b.lo = std::max(b.lo, static_cast<double>(std::numeric_limits<T>::lowest()));
    b.hi = std::min(b.hi, static_cast<double>(std::numeric_limits<T>::max()));
    *value = static_cast<T>(ReadInteger(n, path, b));
  } else if constexpr (std::is_floating_point_v<T>) {
    *value = static_cast<T>(ReadNumber(n, path, bounds));
  } else if constexpr (std::is_same_v<T, std::string>) {
    *value = ReadString(n, path);
  } else if constexpr (IsStdOptional<T>::value) {
    typename T::value_type v{};
    if (value->has_value()) v = **value;
    Read(n, path, &v, bounds);
    *value = std::move(v);
  } else if constexpr (IsStdArray<T>::value) {
    ExpectSequence(n, path, static_cast<int>(std::tuple_size_v<T>), "values");
    for (std::size_t i = 0; i < value->size(); ++i)
      Read(n[i], path + "[" + std::to_string(i) + "]", &(*value)[i], bounds);
  } else if constexpr (IsFixedEigen<T>::value) {
    static_assert(T::ColsAtCompileTime == 1 || T::RowsAtCompileTime == 1,
                  "only fixed-size Eigen vectors are read from YAML");
    ExpectSequence(n, path, static_cast<int>(T::SizeAtCompileTime), "numbers");
    for (int i = 0; i < T::SizeAtCompileTime; ++i)
      (*value)(i) = ReadNumber(n[i], path + "[" + std::to_string(i) + "]", bounds);
  } else if constexpr (IsStdVector<T>::value) {
    ExpectSequence(n, path, -1, "values");
    value->clear();
    value->resize(n.size());
    for (std::size_t i = 0; i < n.size(); ++i)
      Read(n[i], path + "[" + std::to_string(i) + "]", &(*value)[i], bounds);
  } else if constexpr (IsStdMap<T>::value) {
    if (!n.IsMap()) Fail(path, "expected a mapping", n);
    value->clear();
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      typename T::mapped_type v{};
      Read(kv.second, path.empty() ? k : path + "." + k, &v, bounds);
      value->emplace(k, std::move(v));
    }
  } else {
    static_assert(Serializable<T>, "config type needs a Serialize(Archive*) member");
    if (!n.IsMap()) Fail(path, "expected a mapping", n);
    YamlReader sub(n, file_, path);
    value->Serialize(&sub);
    sub.CheckNoUnknownKeys();
    if constexpr (HasIsValid<T>) {
      std::string why;
      if (!value->IsValid(&why)) Fail(path, why, n);
    }
  }
}

// Loads a whole file into *out. On failure returns false and sets *error; *out may be partial.
template <class T>
bool LoadYamlFile(const std::string& file, T* out, std::string* error);

// Same, from text; `name` stands for the file name in messages.
template <class T>
bool LoadYamlString(const std::string& text, const std::string& name, T* out, std::string* error);

// YAML files (configs, scenarios, graphs, robot descriptions) larger than this are refused at
// once, before they are read: a 100 MB file cost about 16 GB of memory and minutes in yaml-cpp.
inline constexpr std::size_t kMaxYamlFileBytes = std::size_t{16} << 20;

// Parses a file or string into a node, with the file name and line in the error. Refuses text
// over kMaxYamlFileBytes and a mapping with the same key twice (yaml-cpp would keep the first
// silently): "<file>:<line>:<column>: duplicate key 'kp' (first at line N)".
bool ParseYamlFile(const std::string& file, YAML::Node* node, std::string* error);
bool ParseYamlString(const std::string& text, const std::string& name, YAML::Node* node,
                     std::string* error);

template <class T>
bool LoadYamlNode(const YAML::Node& node, const std::string& name, T* out, std::string* error) {
  try {
    YamlReader reader(node, name, "");
    reader.Read(node, "", out);
    return true;
  } catch (const ConfigError& e) {
    if (error) *error = e.what();
    return false;
  } catch (const YAML::Exception& e) {
    // The readers check a node's kind before converting it; this is the net under that rule.
    if (error) *error = name + ": " + e.what();
    return false;
  }
}

template <class T>
bool LoadYamlFile(const std::string& file, T* out, std::string* error) {
  YAML::Node node;
  if (!ParseYamlFile(file, &node, error)) return false;
  return LoadYamlNode(node, file, out, error);
}

template <class T>
bool LoadYamlString(const std::string& text, const std::string& name, T* out, std::string* error) {
  YAML::Node node;
  if (!ParseYamlString(text, name, &node, error)) return false;
  return LoadYamlNode(node, name, out, error);
}

}  // namespace quadsag::config
