#include "quadsag/config/yaml_reader.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace quadsag::config {
namespace {

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void YamlReader::Fail(const std::string& path, const std::string& what,
                      const YAML::Node& where) const {
  std::string msg = file_ + ": " + (path.empty() ? std::string("<root>") : path) + ": " + what;
  if (where.IsDefined() && where.Mark().line >= 0)
    msg += " (line " + std::to_string(where.Mark().line + 1) + ")";
  throw ConfigError(msg);
}

void YamlReader::CheckNoUnknownKeys() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (visited_.count(key)) continue;
    std::string known;
    for (const auto& k : visited_) known += (known.empty() ? "" : ", ") + k;
    Fail(Join(key), "unknown key (known keys: " + known + ")", kv.first);
  }
}

void YamlReader::VisitEnum(const char* key, std::string* value,
                           const std::vector<std::string>& allowed, bool required) {
  visited_.insert(key);
  const YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) {
    if (required) Fail(Join(key), "missing required key", node_);
    return;
  }
  const std::string v = ReadString(child, Join(key));
  for (const auto& a : allowed) {
    if (a == v) {
      *value = v;
      return;
    }
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  Fail(Join(key), "'" + v + "' is not one of: " + list, child);
}

double YamlReader::ReadNumber(const YAML::Node& n, const std::string& path,
                              std::optional<Bounds> b) const {
  if (!n.IsScalar()) Fail(path, "expected a number, got " + Describe(n), n);
  const std::string& s = n.Scalar();
  double v = 0;
  // yaml-cpp accepts ".nan"/".inf"; we accept plain decimal numbers only and reject NaN/Inf.
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) Fail(path, "expected a number, got " + Describe(n), n);
  if (!std::isfinite(v)) Fail(path, "expected a finite number, got " + Describe(n), n);
  if (b && (v < b->lo || v > b->hi))
    Fail(path,
         FormatNumber(v) + " is out of range [" + FormatNumber(b->lo) + ", " + FormatNumber(b->hi) +
             "]",
         n);
  return v;
}

int64_t YamlReader::ReadInteger(const YAML::Node& n, const std::string& path,
                                std::optional<Bounds> b) const {
  if (!n.IsScalar()) Fail(path, "expected an integer, got " + Describe(n), n);
  const std::string& s = n.Scalar();
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size()) Fail(path, "expected an integer, got " + Describe(n), n);
  if (b && (static_cast<double>(v) < b->lo || static_cast<double>(v) > b->hi))
    Fail(path,
         std::to_string(v) + " is out of range [" + FormatNumber(b->lo) + ", " +
             FormatNumber(b->hi) + "]",
         n);
  return v;
}

bool YamlReader::ReadBool(const YAML::Node& n, const std::string& path) const {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  Fail(path, "expected true or false, got " + Describe(n), n);
}

std::string YamlReader::ReadString(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) Fail(path, "expected a string, got " + Describe(n), n);
  return n.Scalar();
}

void YamlReader::ExpectSequence(const YAML::Node& n, const std::string& path, int size,
                                const char* of) const {
  if (!n.IsSequence())
    Fail(path, std::string("expected a sequence of ") + of + ", got " + Describe(n), n);
  if (size >= 0 && static_cast<int>(n.size()) != size)
    Fail(path, "expected " + std::to_string(size) + " elements, got " + std::to_string(n.size()),
         n);
}

namespace {

std::string TooLarge(const std::string& name, std::uintmax_t bytes) {
  return name + ": " + std::to_string(bytes) + " bytes, over the limit of " +
         std::to_string(kMaxYamlFileBytes) + " bytes (16 MB) for a YAML file";
}

// The first duplicate key of any mapping in the tree, depth first. `budget` bounds the nodes
// visited: aliases are shared in the tree, but a walk expands them (a "billion laughs" file).
bool FindDuplicateKey(const YAML::Node& n, const std::string& name, int depth, int64_t* budget,
                      std::string* error) {
  if (depth > 256 || --*budget < 0) {
    if (error)
      *error = name + ": " +
               (depth > 256 ? "nested more than 256 levels deep"
                            : "more than 4194304 nodes once its aliases are expanded");
    return true;
  }
  if (!n.IsMap() && !n.IsSequence()) return false;
  if (n.IsSequence()) {
    for (const auto& child : n)
      if (FindDuplicateKey(child, name, depth + 1, budget, error)) return true;
    return false;
  }
  std::map<std::string, int> first_line;
  for (const auto& kv : n) {
    // A key is a plain word: `? [a, b]` (a sequence or mapping key) or `~` (a null key) names
    // nothing a config reads, and the readers compare keys as text.
    if (!kv.first.IsScalar()) {
      if (error)
        *error = name + ":" + std::to_string(kv.first.Mark().line + 1) + ":" +
                 std::to_string(kv.first.Mark().column + 1) +
                 ": a mapping key must be a plain word, got " + Describe(kv.first);
      return true;
    }
    {
      const auto [it, inserted] = first_line.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
      if (!inserted) {
        if (error)
          *error = name + ":" + std::to_string(kv.first.Mark().line + 1) + ":" +
                   std::to_string(kv.first.Mark().column + 1) + ": duplicate key '" +
                   kv.first.Scalar() + "' (first at line " + std::to_string(it->second) + ")";
        return true;
      }
    }
    if (FindDuplicateKey(kv.second, name, depth + 1, budget, error)) return true;
  }
  return false;
}

}  // namespace

bool ParseYamlString(const std::string& text, const std::string& name, YAML::Node* node,
                     std::string* error) {
  if (text.size() > kMaxYamlFileBytes) {
    if (error) *error = TooLarge(name, text.size());
    return false;
  }
  try {
    *node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    if (error)
      *error = name + ":" + std::to_string(e.mark.line + 1) + ":" +
               std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg;
    return false;
  }
  if (!node->IsMap()) {
    if (error) *error = name + ": expected a mapping at the top level";
    return false;
  }
  int64_t budget = int64_t{1} << 22;
  if (FindDuplicateKey(*node, name, 0, &budget, error)) return false;
  return true;
}

bool ParseYamlFile(const std::string& file, YAML::Node* node, std::string* error) {
  std::ifstream in(file);
  if (!in) {
    if (error) *error = file + ": cannot open file";
    return false;
  }
  // Refused before reading: the size from the file system (a regular file), else while reading.
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxYamlFileBytes) {
    if (error) *error = TooLarge(file, size);
    return false;
  }
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxYamlFileBytes) {
      if (error) *error = TooLarge(file, text.size()) + " (read so far)";
      return false;
    }
  }
  return ParseYamlString(text, file, node, error);
}

}  // namespace quadsag::config
